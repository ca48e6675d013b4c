// The decomposed run's pair search (decomposed.h): the single process's cell
// walk over one rank's particles and ghosts, in the single process's pair order.
#include "core/parallel/decomposed.h"

#include <stdexcept>

#include "core/parallel/collectives.h"

namespace caldem::decomposed_detail {

// NeighborList::find_pairs on this rank's particles (owned and ghosts, whole
// cells): per cell its stencil's candidates in the stencil's order, each
// particle of the cell tested against them by the same rule (found from the
// larger particle, ties by index, here the global index g, and image), the
// pairs with an owned end kept. The single process lists a particle's pairs
// in the order they were found: ordered by (g of i, g of the finder, place in
// the finder's stencil), the pairs here are in its order.
void Decomposed::find_pairs(const std::vector<HeldContact>& held) {
  const size_t n = p_.size();
  const size_t cells = grid_.cells();
  // The particles by cell, a stable counting sort: that is g order, since g
  // is the cell order of these positions (order_owned) and a cell's
  // particles are all of one rank, which has them in g order.
  std::vector<uint32_t>& start = search_start_;
  std::vector<uint32_t>& sorted = search_sorted_;
  std::vector<uint32_t>& fill = search_fill_;
  grid_.sort_by_cell(p_.position, search_cell_, start, sorted, fill);
  for (size_t q = 1; q < n; ++q)
    if (g_[sorted[q - 1]] >= g_[sorted[q]])
      throw std::logic_error("the decomposed pair search: the cells' particles are not in the single process's order");
  std::vector<Found>& found = found_;
  found.clear();
  std::vector<Candidate>& stencil = stencil_;
  const double box_x = sc_.box_x, box_y = sc_.box_y;
  for (size_t c = 0; c < cells; ++c) {
    const uint32_t a = start[c], b = start[c + 1];
    if (a == b) continue;
    // The cell's coordinates, from any of its particles.
    const auto [cx, cy, cz] = grid_.coords_of(p_.position[sorted[a]]);
    double r_small = INFINITY, r_large = 0.0;
    for (uint32_t q = a; q < b; ++q)
      r_small = std::min(r_small, p_.radius[sorted[q]]), r_large = std::max(r_large, p_.radius[sorted[q]]);
    const std::array<int, 3> cell_reach = grid_.reach_of(r_large, skin_);
    const auto [rx, ry, rz] = cell_reach;
    stencil.clear();
    for (int dz = -rz; dz <= rz; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= grid_.nz) continue;
      for (int dy = -ry; dy <= ry; ++dy) {
        int wy;
        const int y = CellGrid::wrap(cy + dy, grid_.ny, wy);
        for (int dx = -rx; dx <= rx; ++dx) {
          int wx;
          const int x = CellGrid::wrap(cx + dx, grid_.nx, wx);
          const size_t other = grid_.cell_index(x, y, z);
          const Vec3 shift{wx * box_x, wy * box_y, 0.0};
          const uint8_t ahead = wx > 0 || (wx == 0 && wy > 0);
          for (uint32_t q = start[other]; q < start[other + 1]; ++q) {
            const uint32_t k = sorted[q];
            stencil.push_back({p_.position[k] + shift,
                               p_.radius[k],
                               k,
                               ahead,
                               {static_cast<int8_t>(wx), static_cast<int8_t>(wy)},
                               {dx, dy, dz}});
          }
        }
      }
    }
    for (uint32_t q = a; q < b; ++q) {
      const uint32_t i = sorted[q];
      const std::array<int, 3> reach = grid_.reach_of(p_.radius[i], skin_);
      const bool own_reach = reach != cell_reach;
      const Vec3& xi = p_.position[i];
      const double ri = p_.radius[i];
      for (size_t s = 0; s < stencil.size(); ++s) {
        const Candidate& cand = stencil[s];
        const uint32_t j = cand.k;
        if (!owned(i) && !owned(j)) continue;
        bool pass = NeighborList::finds_pair(g_[i], xi, ri, g_[j], cand.x.x, cand.x.y, cand.x.z, cand.r,
                                             cand.ahead != 0, skin_);
        if (own_reach)
          pass = pass & (std::abs(cand.offset[0]) <= reach[0]) & (std::abs(cand.offset[1]) <= reach[1]) &
                 (std::abs(cand.offset[2]) <= reach[2]);
        if (!pass) continue;
        Found f{i, j, cand.image[0], cand.image[1]};
        if (p_.id[j] < p_.id[i]) {
          std::swap(f.i, f.j);
          f.sx = static_cast<int8_t>(-f.sx);
          f.sy = static_cast<int8_t>(-f.sy);
        }
        found.push_back(f);
      }
    }
  }
  // found is in (g of the finder, place) order, the finders taken in g
  // order: a stable counting sort by g of i (its place in `sorted`) gives
  // (g of i, g of the finder, place).
  const size_t m = found.size();
  std::vector<uint32_t>& rank = search_cell_;  // the particles' cells are not needed any more
  for (size_t q = 0; q < n; ++q) rank[sorted[q]] = static_cast<uint32_t>(q);
  fill.assign(n + 1, 0);
  for (const Found& f : found) ++fill[rank[f.i] + 1];
  for (size_t q = 0; q < n; ++q) fill[q + 1] += fill[q];
  std::vector<Found>& ordered = found_ordered_;
  ordered.resize(m);
  for (const Found& f : found) ordered[fill[rank[f.i]]++] = f;
  // Grown by an eighth, not to the exact size: the pairs grow a little at
  // most rebuilds of a compaction.
  resize_discarding(pi_, m), resize_discarding(pj_, m), resize_discarding(shift_, m);
  resize_discarding(hist_, m), resize_discarding(touching_, m), resize_discarding(result_, m);
  std::fill(hist_.begin(), hist_.end(), ContactHistory{});
  std::fill(touching_.begin(), touching_.end(), 0);
  std::fill(result_.begin(), result_.end(), PairArrays::Force{});
  for (size_t k = 0; k < m; ++k) {
    const Found& f = ordered[k];
    pi_[k] = f.i, pj_[k] = f.j, shift_[k] = {f.sx, f.sy};
    // restore_contacts: the history of the same contact, if one was held.
    HeldContact key{p_.id[f.i],
                    p_.id[f.j],
                    f.sx + p_.image[f.i][0] - p_.image[f.j][0],
                    f.sy + p_.image[f.i][1] - p_.image[f.j][1],
                    {}};
    const auto it = std::lower_bound(held.begin(), held.end(), key);
    if (it != held.end() && it->same_key(key)) {
      hist_[k] = it->h;
      touching_[k] = 1;
    }
  }
  derive_pair_ends();
}

}  // namespace caldem::decomposed_detail
