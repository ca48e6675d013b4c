#include "core/neighbor/neighbor_list.h"

#include <sstream>

#include "core/io/limits.h"
#include "core/model/simulation_error.h"

#include <omp.h>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <numeric>
#include <type_traits>

#include "core/engine/parallel.h"
#include "core/math/flags.h"

namespace caldem {

// Pair k's key in its i's bucket: j's id and the image shift in unwrapped
// coordinates, which do not change when the particles are re-sorted or wrapped.
NeighborList::ContactKey NeighborList::contact_key(const ParticleArrays& p, const PairArrays& pairs, size_t k) {
  const uint32_t i = pairs.i[k], j = pairs.j[k];
  return {p.id[j], pairs.shift[k][0] + p.image[i][0] - p.image[j][0],
          pairs.shift[k][1] + p.image[i][1] - p.image[j][1]};
}

// The contacts to carry over, bucketed by the id of their i (a counting sort:
// two passes, no comparisons), so that restore_contacts finds a pair's old
// contact among the few of its i instead of by a search over all of them.
// The pairs are in owner order, so the contacts of particle i are its own
// pairs [owned_start_[i], owned_start_[i + 1]) that hold one, in pair order:
// both passes run over the particles in parallel, each writing only its own
// bucket (the serial passes over the pairs took 7 ms of a rebuild's 31 at
// 10^5 particles on 2 threads).
void NeighborList::save_contacts(State& state) {
  PairArrays& pairs = state.pairs;
  const ParticleArrays& p = state.particles;
  const size_t m = pairs.size(), n = p.size();
  auto holds = [&pairs](size_t k) {
    const Vec3& s = pairs.history.spring[k];
    return s.x != 0.0 || s.y != 0.0 || s.z != 0.0 || pairs.touching[k];
  };
  // The owner ranges of the last rebuild or restore; worked out again for a
  // list that has none (the pairs of a state being set up).
  if (owned_start_.size() != n + 1 || owned_start_[n] != m) {
    assert(std::is_sorted(pairs.i.begin(), pairs.i.end()));
    count_starts(pairs.i, n, owned_start_);
  }
  const uint32_t* const owned = owned_start_.data();
  old_start_.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (m >= kParallelMinimum)
  for (size_t i = 0; i < n; ++i) {
    uint32_t held = 0;
    for (uint32_t k = owned[i]; k < owned[i + 1]; ++k) held += holds(k);
    old_start_[p.id[i] + 1] = held;
  }
  for (size_t id = 0; id < n; ++id) old_start_[id + 1] += old_start_[id];
  carried_eepa_ = pairs.history.with_eepa;
  carried_bytes_ = kKeyBytes + kSpringBytes + (carried_eepa_ ? kEepaBytes : 0);
  const size_t need = old_start_[n] * carried_bytes_;
  // The results are plain data, so their storage may hold other bytes until
  // restore_contacts zeroes it.
  static_assert(std::is_trivially_copyable_v<PairArrays::Force>);
  if (need <= pairs.force.size() * sizeof(PairArrays::Force)) {
    carried_ = reinterpret_cast<std::byte*>(pairs.force.data());
  } else {
    resize_discarding(carry_spill_, need);
    carried_ = carry_spill_.data();
  }
#pragma omp parallel for schedule(static) if (m >= kParallelMinimum)
  for (size_t i = 0; i < n; ++i) {
    std::byte* record = carried_ + static_cast<size_t>(old_start_[p.id[i]]) * carried_bytes_;
    for (uint32_t k = owned[i]; k < owned[i + 1]; ++k) {
      if (!holds(k)) continue;
      const ContactKey key = contact_key(p, pairs, k);
      std::memcpy(record, &key, kKeyBytes);
      std::memcpy(record + kKeyBytes, &pairs.history.spring[k], kSpringBytes);
      if (carried_eepa_) std::memcpy(record + kKeyBytes + kSpringBytes, &pairs.history.eepa[k], kEepaBytes);
      record += carried_bytes_;
    }
  }
}

NeighborList::ContactKey NeighborList::carried_key(size_t s) const {
  ContactKey key;
  std::memcpy(&key, carried_ + s * carried_bytes_, kKeyBytes);
  return key;
}

ContactHistory NeighborList::carried_history(size_t s) const {
  const std::byte* const record = carried_ + s * carried_bytes_;
  ContactHistory h;
  std::memcpy(&h.tangential_spring, record + kKeyBytes, kSpringBytes);
  if (carried_eepa_) {
    HistoryArrays::Eepa e;
    std::memcpy(&e, record + kKeyBytes + kSpringBytes, kEepaBytes);
    h.plastic_overlap_n = e.plastic_overlap_n;
    h.adhesive_stiffness = e.adhesive_stiffness;
  }
  return h;
}

void NeighborList::wrap_and_sort(State& state, double box_x, double box_y) {
  ParticleArrays& p = state.particles;
  const size_t n = p.size();
  double r_min = INFINITY, r_max = 0.0, z_min = INFINITY, z_max = -INFINITY;
  for (size_t k = 0; k < n; ++k) {
    Vec3& x = p.position[k];
    wrap_into_box(x, p.image[k], box_x, box_y);
    r_min = std::min(r_min, p.radius[k]);
    r_max = std::max(r_max, p.radius[k]);
    z_min = std::min(z_min, x.z);
    z_max = std::max(z_max, x.z);
  }
  r_max_ = r_max;
  grid_.size_for(r_min, r_max, z_min, z_max, n, skin_, box_x, box_y);
  grid_.sort_by_cell(p.position, cell_of_, cell_start_, order_, fill_);
  state.permute_particles(order_);
  restored_ = false;
}

std::array<size_t, 2> NeighborList::z_range(double z_lo, double z_hi, double reach) const {
  if (cell_start_.empty()) return {0, 0};
  const double margin = reach + skin_;  // radius, displacement and growth since the rebuild
  auto layer = [this](double z) {
    return static_cast<int>(std::clamp(std::floor((z - grid_.z0) / grid_.hz), 0.0, static_cast<double>(grid_.nz - 1)));
  };
  if (z_hi + margin < grid_.z0) return {0, 0};
  // The cells of layers lo to hi (cell_index): from the front half's first
  // cell of layer lo to the back half's last of the layer of lo to hi that
  // comes last in hi's band: hi in the two bottom bands, whose back halves go
  // upwards, the lowest in the band in the others. A floor's window thus takes
  // in at most the front half of one layer above the layers it reaches while
  // it reaches no higher than layer 2, and a top wall's none below them while
  // it reaches no lower than its band's first (beyond those, whole bands).
  if (restored_) return {0, cell_start_.back()};
  const int lo = z_lo == -INFINITY ? 0 : layer(z_lo - margin);
  const int hi = z_hi == INFINITY ? grid_.nz - 1 : layer(z_hi + margin);
  const int last = grid_.band_first[hi] >= CellGrid::kFirstDownwardBand ? std::max(lo, grid_.band_first[hi]) : hi;
  return {cell_start_[grid_.cell_index(0, 0, lo)], cell_start_[grid_.cell_index(grid_.nx - 1, grid_.ny - 1, last) + 1]};
}

// flag[k] = 1 when candidate k of a cell's stencil (Stencil)
// makes a pair with particle i of the cell that is found from i and lies
// closer than r_i + r_j + skin. Each pair is found once, from its larger
// particle, ties by index and image: tested together with the distance
// without a branch of its own, since about half the candidates are the
// larger, in no order a branch predictor could learn. With kReach, only
// the candidates within i's own stencil (cell offsets up to reach[axis])
// count: i is smaller than the cell's largest particle. No branch in the
// loop, so it vectorises.
template <bool kReach>
void NeighborList::flag_candidates(const Stencil& c, size_t count, uint32_t i, const Vec3& xi, double ri, double skin,
                                   const std::array<int, 3>& reach, uint8_t* __restrict flag) {
  const double* __restrict x = c.x.data();
  const double* __restrict y = c.y.data();
  const double* __restrict z = c.z.data();
  const double* __restrict r = c.r.data();
  const uint32_t* __restrict jj = c.j.data();
  const uint8_t* __restrict ahead = c.image_ahead.data();
  const int8_t* __restrict ox = c.offset[0].data();
  const int8_t* __restrict oy = c.offset[1].data();
  const int8_t* __restrict oz = c.offset[2].data();
  for (size_t k = 0; k < count; ++k) {
    bool pass = finds_pair(i, xi, ri, jj[k], x[k], y[k], z[k], r[k], ahead[k] != 0, skin);
    if constexpr (kReach)
      pass = pass & (std::abs(ox[k]) <= reach[0]) & (std::abs(oy[k]) <= reach[1]) & (std::abs(oz[k]) <= reach[2]);
    flag[k] = pass;
  }
}

// Per cell: its stencil's candidates are gathered once into one list in the
// order of the stencil (layers, rows, cells of a row, each cell's particles
// in index order), with their image shift applied, and each particle of the
// cell is tested against the whole list in one vectorised loop. (The scan
// it replaces looped over each row of each particle's stencil, about 7
// candidates at a time, at 10 ns a candidate at 10^5 particles.) A particle
// gets the candidates of its own stencil in the same order, so the list is
// the one a scan of each particle's stencil gives.
void NeighborList::find_pairs(State& state, double box_x, double box_y) {
  const ParticleArrays& p = state.particles;
  const size_t n = p.size();
  const int threads = omp_get_max_threads();
  if (static_cast<int>(thread_pairs_.size()) < threads) thread_pairs_.resize(threads), thread_stencil_.resize(threads);
  for (auto& buffer : thread_pairs_) buffer.clear();
  const size_t cells = grid_.cells();

#pragma omp parallel if (n >= kParallelMinimum)
  {
    // Filled through a header of its own, on this thread's stack: the
    // threads' buffer headers share a cache line, which every push_back
    // would write (the search ran as long on two threads as on one).
    std::vector<Candidate> out;
    out.swap(thread_pairs_[omp_get_thread_num()]);
    Stencil& stencil = thread_stencil_[omp_get_thread_num()];
    auto reach_of = [this](double r) { return grid_.reach_of(r, skin_); };
    // Cells in ascending order per thread: the buffers in thread order list
    // the pairs in particle order, as a loop over the particles would.
#pragma omp for schedule(static)
    for (size_t cell = 0; cell < cells; ++cell) {
      const uint32_t a = cell_start_[cell], b = cell_start_[cell + 1];
      if (a == b) continue;
      const auto [cx, cy, cz] = grid_.cell_coords(cell);
      double r_small = INFINITY, r_large = 0.0;
      for (uint32_t i = a; i < b; ++i)
        r_small = std::min(r_small, p.radius[i]), r_large = std::max(r_large, p.radius[i]);
      const std::array<int, 3> cell_reach = reach_of(r_large);
      // The candidates' cell offsets are needed only when some particle of
      // the cell scans fewer cells than its largest.
      const bool mixed = reach_of(r_small) != cell_reach;
      const auto [rx, ry, rz] = cell_reach;
      stencil.count = 0;
      for (int dz = -rz; dz <= rz; ++dz) {
        const int z = cz + dz;
        if (z < 0 || z >= grid_.nz) continue;
        for (int dy = -ry; dy <= ry; ++dy) {
          int wy;
          const int y = CellGrid::wrap(cy + dy, grid_.ny, wy);
          const size_t row = grid_.cell_index(0, y, z);
          // The cells of a row are contiguous: away from the x boundary the
          // whole stencil row is one range.
          if (!mixed && cx - rx >= 0 && cx + rx < grid_.nx) {
            stencil.append(p, cell_start_[row + cx - rx], cell_start_[row + cx + rx + 1], 0, wy, box_x, box_y);
            continue;
          }
          for (int dx = -rx; dx <= rx; ++dx) {
            int wx;
            const int x = CellGrid::wrap(cx + dx, grid_.nx, wx);
            const size_t from = stencil.count;
            stencil.append(p, cell_start_[row + x], cell_start_[row + x + 1], wx, wy, box_x, box_y);
            if (mixed) stencil.mark(from, {dx, dy, dz});
          }
        }
      }
      const size_t count = stencil.count;
      for (uint32_t i = a; i < b; ++i) {
        // A particle's own stencil, worked out only where it can be smaller.
        const std::array<int, 3> reach = mixed ? reach_of(p.radius[i]) : cell_reach;
        if (reach == cell_reach)
          flag_candidates<false>(stencil, count, i, p.position[i], p.radius[i], skin_, reach, stencil.flag.data());
        else flag_candidates<true>(stencil, count, i, p.position[i], p.radius[i], skin_, reach, stencil.flag.data());
        const size_t hits = compact_flags(stencil.flag.data(), count, 0, stencil.hit.data());
        for (size_t h = 0; h < hits; ++h) {
          const uint32_t k = stencil.hit[h], j = stencil.j[k];
          const int wx = stencil.image[k][0], wy = stencil.image[k][1];
          Candidate c{i, j, static_cast<int8_t>(wx), static_cast<int8_t>(wy)};
          if (p.id[j] < p.id[i]) {
            std::swap(c.i, c.j);
            c.sx = static_cast<int8_t>(-wx);
            c.sy = static_cast<int8_t>(-wy);
          }
          // Grown by an eighth, not doubled (resize_with_headroom).
          if (out.size() == out.capacity()) out.reserve(out.size() + out.size() / 8 + 256);
          out.push_back(c);
        }
      }
    }
    out.swap(thread_pairs_[omp_get_thread_num()]);
  }

  // Into owner order: a counting sort by i of the buffers in thread order,
  // which keeps the order in which each particle's pairs were found.
  owned_start_.assign(n + 1, 0);
  for (const auto& buffer : thread_pairs_)
    for (const Candidate& c : buffer) ++owned_start_[c.i + 1];
  for (size_t k = 0; k < n; ++k) owned_start_[k + 1] += owned_start_[k];
  PairArrays& pairs = state.pairs;
  pairs.resize_discarding(owned_start_[n]);  // every slot is set here and by restore_contacts; not the results
  fill_.assign(owned_start_.begin(), owned_start_.end() - 1);
  for (const auto& buffer : thread_pairs_)
    for (const Candidate& c : buffer) {
      const uint32_t k = fill_[c.i]++;
      pairs.i[k] = c.i;
      pairs.j[k] = c.j;
      pairs.shift[k] = {c.sx, c.sy};
    }
}

void NeighborList::restore_contacts(State& state) {
  PairArrays& pairs = state.pairs;
  const ParticleArrays& p = state.particles;
  const size_t m = pairs.size();
#pragma omp parallel for schedule(static) if (m >= kParallelMinimum)
  for (size_t k = 0; k < m; ++k) {
    pairs.history.clear(k);
    pairs.touching[k] = 0;
    const ContactKey key = contact_key(p, pairs, k);
    const uint32_t a = p.id[pairs.i[k]];
    for (uint32_t s = old_start_[a]; s < old_start_[a + 1]; ++s)
      if (carried_key(s) == key) {
        pairs.history.set(k, carried_history(s));
        pairs.touching[k] = 1;
        break;
      }
  }
  // The carried records are read: the results' storage is theirs again, with
  // no record until a force pass that keeps them (PairArrays::force).
  carried_ = nullptr;
  pairs.drop_results();
}

// With heat conduction, the partner lists (owned_start_ is the counting
// sort's of find_pairs, or restore's): the pairs whose j is particle k, in
// pair order. Without, none (the force pass adds j's end as it goes).
void NeighborList::build_partners(State& state) {
  PairArrays& pairs = state.pairs;
  const size_t n = state.particles.size(), m = pairs.size();
  if (!pairs.with_heat) {
    partner_start_.clear();
    partners_.clear();
    return;
  }
  count_starts(pairs.j, n, partner_start_);
  resize_discarding(partners_, m);
  fill_.assign(partner_start_.begin(), partner_start_.end() - 1);
  for (size_t k = 0; k < m; ++k) partners_[fill_[pairs.j[k]]++] = static_cast<uint32_t>(k);
}

void NeighborList::restore(State& state) {
  const Continuation& from = state.continuation;
  PairArrays& pairs = state.pairs;
  if (!std::is_sorted(pairs.i.begin(), pairs.i.end())) {
    std::vector<uint32_t> order(pairs.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return pairs.i[a] < pairs.i[b]; });
    pairs.permute(order);
  }
  count_starts(pairs.i, state.particles.size(), owned_start_);
  build_partners(state);
  cell_start_ = from.cell_start;
  grid_.nx = from.cells[0], grid_.ny = from.cells[1], grid_.nz = from.cells[2];
  grid_.hx = from.grid[0], grid_.hy = from.grid[1], grid_.hz = from.grid[2], grid_.z0 = from.grid[3];
  r_max_ = from.grid[4];
  rebuilds_ = from.rebuilds;
  restored_ = true;
}

// Appends the particles [first, last) of cells of the stencil, all in image
// (wx, wy) of the box.
void NeighborList::Stencil::append(const ParticleArrays& p, uint32_t first, uint32_t last, int wx, int wy, double box_x,
                                   double box_y) {
  const size_t need = count + (last - first);
  if (x.size() < need) {
    const size_t room = need + need / 2 + 64;
    for (auto* v : {&x, &y, &z, &r}) v->resize(room);
    j.resize(room), hit.resize(room), image_ahead.resize(room), flag.resize(room), image.resize(room);
    for (auto& o : offset) o.resize(room);
  }
  // As find_pairs has always formed the separation: Vec3 (x_j + offset) - x_i.
  const Vec3 shift{wx * box_x, wy * box_y, 0.0};
  const uint8_t ahead = wx > 0 || (wx == 0 && wy > 0);
  assert(std::abs(wx) <= 127 && std::abs(wy) <= 127);
  const std::array<int8_t, 2> w{static_cast<int8_t>(wx), static_cast<int8_t>(wy)};
  for (uint32_t k = first; k < last; ++k, ++count) {
    const Vec3 xj = p.position[k] + shift;
    x[count] = xj.x, y[count] = xj.y, z[count] = xj.z;
    r[count] = p.radius[k];
    j[count] = k;
    image_ahead[count] = ahead;
    image[count] = w;
  }
}

// The candidates from `from` on lie in the cell at `cell_offset` from the
// stencil's centre.
void NeighborList::Stencil::mark(size_t from, const std::array<int, 3>& cell_offset) {
  assert(std::abs(cell_offset[0]) <= 127 && std::abs(cell_offset[1]) <= 127 && std::abs(cell_offset[2]) <= 127);
  for (int axis = 0; axis < 3; ++axis)
    std::fill(offset[axis].begin() + from, offset[axis].begin() + count, static_cast<int8_t>(cell_offset[axis]));
}

bool NeighborList::in_domain(const Vec3& x, double box_x, double box_y) {
  return std::abs(x.x / box_x) <= limits::kWrapsPerBox && std::abs(x.y / box_y) <= limits::kWrapsPerBox &&
         std::abs(x.z) <= kFarZ;
}

// The run stops with the state as it was, before the rebuild changes anything.
void NeighborList::check_domain(const State& state, double box_x, double box_y) const {
  const ParticleArrays& p = state.particles;
  for (size_t k = 0; k < p.size(); ++k) {
    const Vec3& x = p.position[k];
    if (in_domain(x, box_x, box_y)) continue;
    std::ostringstream s;
    s << "particle " << p.id[k] << " left the domain at step " << state.step << " (t = " << state.time
      << " s): position (" << x.x << ", " << x.y << ", " << x.z << ") m; the time step may be too large or a "
      << "velocity too high";
    throw SimulationError(s.str());
  }
}

void NeighborList::rebuild(State& state, double box_x, double box_y) {
  check_domain(state, box_x, box_y);
  save_contacts(state);
  wrap_and_sort(state, box_x, box_y);
  find_pairs(state, box_x, box_y);
  restore_contacts(state);
  build_partners(state);
  ++rebuilds_;
  Continuation& out = state.continuation;  // assigned in place: no allocation once sized
  out.reference_position = state.particles.position;
  out.reference_radius = state.particles.radius;
  out.cell_start = cell_start_;
  out.cells = {grid_.nx, grid_.ny, grid_.nz};
  out.grid = {grid_.hx, grid_.hy, grid_.hz, grid_.z0, r_max_};
  out.rebuilds = rebuilds_;
}

}  // namespace caldem
