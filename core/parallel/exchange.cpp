// The decomposed run's rebuild (decomposed.h): the particles to the ranks of
// their slabs with what they hold, the single process's order, the force
// pass's zones, and the ghosts that each rank's pairs reach.
#include "core/parallel/decomposed.h"

#include <sstream>

#include "core/parallel/collectives.h"

namespace caldem::decomposed_detail {

// NeighborList::rebuild, decomposed: the histories to carry, the wrap, the
// grid from the whole bed's extent, the particles to the ranks of their cell
// columns, the single process's order, the ghosts, the pairs.
void Decomposed::rebuild() {
  // check_domain: a particle flung out stops the run on every rank.
  double bad = INFINITY;
  for (size_t k = 0; k < n_own_; ++k) {
    if (!NeighborList::in_domain(p_.position[k], sc_.box_x, sc_.box_y))
      bad = std::min(bad, static_cast<double>(p_.id[k]));
  }
  bad = all_min(bad, comm_);
  if (bad < INFINITY) {
    std::ostringstream s;
    s << "particle " << static_cast<uint64_t>(bad) << " left the domain at step " << step_ << " (t = " << time_
      << " s); the time step may be too large or a velocity too high";
    throw SimulationError(s.str());
  }
  // The contacts held, keyed before the wrap (the key does not change with it).
  std::vector<HeldContact> held;
  for (size_t k = 0; k < pi_.size(); ++k) {
    const Vec3& s = hist_[k].tangential_spring;
    if (!(s.x != 0.0 || s.y != 0.0 || s.z != 0.0 || touching_[k])) continue;
    const uint32_t i = pi_[k], j = pj_[k];
    held.push_back({p_.id[i], p_.id[j], shift_[k][0] + p_.image[i][0] - p_.image[j][0],
                    shift_[k][1] + p_.image[i][1] - p_.image[j][1], hist_[k]});
  }
  measure_bonds();
  // Each owned particle's work for the cuts (cut_columns).
  std::vector<double> weight(n_own_, 1.0);
  for (size_t k = 0; k < pi_.size(); ++k) {
    if (owned(pi_[k])) weight[pi_[k]] += 0.5;
    if (owned(pj_[k])) weight[pj_[k]] += 0.5;
  }
  for (size_t k = 0; k < bonds_.size(); ++k) {
    if (!bonds_[k].intact || rebuilds_ == 0) continue;  // before the first rebuild bi_, bj_ are not set
    if (owned(bi_[k])) weight[bi_[k]] += 0.5;
    if (owned(bj_[k])) weight[bj_[k]] += 0.5;
  }
  // The ghosts go; the owned particles wrap (wrap_and_sort's arithmetic).
  p_.resize(n_own_);
  g_.resize(n_own_);
  double r_min = INFINITY, r_max = 0.0, z_min = INFINITY, z_max = -INFINITY;
  for (size_t k = 0; k < n_own_; ++k) {
    Vec3& x = p_.position[k];
    wrap_into_box(x, p_.image[k], sc_.box_x, sc_.box_y);
    r_min = std::min(r_min, p_.radius[k]);
    r_max = std::max(r_max, p_.radius[k]);
    z_min = std::min(z_min, x.z);
    z_max = std::max(z_max, x.z);
  }
  r_min = all_min(r_min, comm_), r_max = all_max(r_max, comm_);
  z_min = all_min(z_min, comm_), z_max = all_max(z_max, comm_);
  grid_.size_for(r_min, r_max, z_min, z_max, n_total_, skin_, sc_.box_x, sc_.box_y);
  if (grid_.nx < P_) {
    std::ostringstream s;
    s << "the box cannot be cut into " << P_ << " slabs: its neighbour grid has " << grid_.nx
      << " cell columns in x (box " << sc_.box_x << " m, cells of " << grid_.hx << " m); run on at most " << grid_.nx
      << " ranks";
    throw DecompositionRefused(s.str());
  }
  cut_columns(weight);
  std::vector<HeldBond> bonds_in;
  migrate(held, bonds_in);
  order_owned();
  reference_.assign(p_.position.begin(), p_.position.begin() + static_cast<std::ptrdiff_t>(n_own_));
  r_max_ = r_max;
  derive_zones(r_max);
  exchange_ghosts();
  place_bonds(bonds_in);
  // The contacts held before, from this rank and from those its particles
  // came from (copies of one contact are the same bits).
  std::sort(held.begin(), held.end());
  held.erase(std::unique(held.begin(), held.end(),
                         [](const HeldContact& a, const HeldContact& b) { return a.same_key(b); }),
             held.end());
  find_pairs(held);
  ++rebuilds_;
}

// The slabs' cuts. Every rank sums the work of each cell column over the
// ranks; the cuts stay where they are unless the most loaded rank has more
// than kRecutAbove times the mean (and a new cut does better), or the grid
// changed its columns. Then
// each cut goes to the column boundary nearest to s/P of the work (the 1-D
// form of recursive bisection), at least a column per rank. Which rank owns
// a particle changes no sum's order (docs/parallel.md), so the cuts are free
// to follow the work: the roll's nip moves along the bed.
void Decomposed::cut_columns(const std::vector<double>& weight) {
  const int nx = grid_.nx;
  std::vector<double> work(nx, 0.0);
  for (size_t k = 0; k < n_own_; ++k) work[grid_.coords_of(p_.position[k])[0]] += weight[k];
  {
    const Counted counted(static_cast<int64_t>(work.size() * sizeof(double)));
    MPI_Allreduce(MPI_IN_PLACE, work.data(), nx, MPI_DOUBLE, MPI_SUM, comm_);
  }
  double total = 0.0;
  for (const double w : work) total += w;
  const double mean = total / P_;
  auto imbalance_of = [&](const std::vector<int>& first) {
    double most = 0.0;
    for (int s = 0; s < P_; ++s) {
      double slab = 0.0;
      for (int c = first[s]; c < first[s + 1]; ++c) slab += work[c];
      most = std::max(most, slab);
    }
    return mean > 0.0 ? most / mean : 1.0;
  };
  const bool same_grid = column_first_.size() == static_cast<size_t>(P_ + 1) && column_first_[P_] == nx;
  if (same_grid) {
    imbalance_ = imbalance_of(column_first_);
    most_imbalance_ = std::max(most_imbalance_, imbalance_);
    if (imbalance_ <= kRecutAbove) return;
  }
  std::vector<int> first(P_ + 1, 0);
  first[P_] = nx;
  double before = 0.0;  // the work of the columns before c
  int c = 0;
  for (int s = 1; s < P_; ++s) {
    const double target = total * s / P_;
    while (c < nx && before + work[c] <= target) before += work[c++];
    // Between c and c + 1, the boundary nearer the target.
    int cut = (c < nx && target - before > before + work[c] - target) ? c + 1 : c;
    cut = std::clamp(cut, first[s - 1] + 1, nx - (P_ - s));
    first[s] = cut;
  }
  // Whole columns may not allow a better cut: keep the old one unless the
  // new one lowers the most loaded rank's work by kRecutGain of the mean
  // (no cuts that swing to and fro over a column's width).
  if (same_grid && imbalance_of(first) > imbalance_ - kRecutGain) return;
  if (same_grid) ++recuts_;
  column_first_ = first;
  imbalance_ = imbalance_of(column_first_);
  if (!same_grid) most_imbalance_ = std::max(most_imbalance_, imbalance_);
}

// Each owned particle to the rank of its cell column, with its wall contacts
// and the contacts it holds with any particle.
void Decomposed::migrate(std::vector<HeldContact>& held, std::vector<HeldBond>& bonds_in) {
  std::vector<int> dest(n_own_);
  for (size_t k = 0; k < n_own_; ++k) dest[k] = owner_of_column(grid_.coords_of(p_.position[k])[0]);
  std::vector<std::vector<Moving>> out(P_);
  std::vector<std::vector<WallSlot>> slots_out(P_);
  std::vector<std::vector<HeldContact>> held_out(P_);
  std::vector<int> dest_of_id;  // sparse: only for the particles that leave
  std::vector<std::pair<uint32_t, int>> leaving;
  for (size_t k = 0; k < n_own_; ++k) {
    if (dest[k] == me_) continue;
    out[dest[k]].push_back(as_moving(p_, k, g_[k]));
    for (size_t w = 0; w < walls_.size(); ++w)
      if (wall_touch_[w][k])
        slots_out[dest[k]].push_back({p_.id[k], static_cast<uint32_t>(w), wall_h_[w][k], wall_f_[w][k]});
    leaving.push_back({p_.id[k], dest[k]});
  }
  std::sort(leaving.begin(), leaving.end());
  for (const HeldContact& c : held)
    for (const uint32_t id : {c.a, c.b}) {
      const auto it = std::lower_bound(leaving.begin(), leaving.end(), std::pair<uint32_t, int>{id, -1});
      if (it != leaving.end() && it->first == id) held_out[it->second].push_back(c);
    }
  const std::vector<Moving> in = all_to_all(out, comm_);
  if (rebuilds_ > 0) migrated_ += static_cast<int64_t>(in.size());  // not the first share-out
  const std::vector<WallSlot> slots_in = all_to_all(slots_out, comm_);
  const std::vector<HeldContact> held_in = all_to_all(held_out, comm_);
  std::vector<std::vector<HeldBond>> bonds_out(P_);
  for (const HeldBond& bond : bonds_)
    for (const uint32_t id : {bond.a, bond.b}) {
      const auto it = std::lower_bound(leaving.begin(), leaving.end(), std::pair<uint32_t, int>{id, -1});
      if (it != leaving.end() && it->first == id) bonds_out[it->second].push_back(bond);
    }
  bonds_in = all_to_all(bonds_out, comm_);
  held.insert(held.end(), held_in.begin(), held_in.end());
  // The staying particles first (compacted in place), then the arrivals.
  size_t kept = 0;
  for (size_t k = 0; k < n_own_; ++k) {
    if (dest[k] != me_) continue;
    if (kept != k) {
      put(p_, kept, as_moving(p_, k, g_[k]));
      g_[kept] = g_[k];
      for (size_t w = 0; w < walls_.size(); ++w)
        wall_h_[w][kept] = wall_h_[w][k], wall_f_[w][kept] = wall_f_[w][k], wall_touch_[w][kept] = wall_touch_[w][k];
    }
    ++kept;
  }
  const size_t n = kept + in.size();
  p_.resize(n);
  g_.resize(n);
  for (size_t w = 0; w < walls_.size(); ++w) {
    wall_h_[w].resize(kept), wall_f_[w].resize(kept), wall_touch_[w].resize(kept);
    wall_h_[w].resize(n, ContactHistory{}), wall_f_[w].resize(n, Vec3{}), wall_touch_[w].resize(n, 0);
  }
  std::vector<std::pair<uint32_t, uint32_t>> arrived;  // id, index
  for (size_t a = 0; a < in.size(); ++a) {
    const Moving& m = in[a];
    const size_t k = kept + a;
    put(p_, k, m);
    g_[k] = m.g;
    arrived.push_back({m.id, static_cast<uint32_t>(k)});
  }
  std::sort(arrived.begin(), arrived.end());
  for (const WallSlot& s : slots_in) {
    const auto it = std::lower_bound(arrived.begin(), arrived.end(), std::pair<uint32_t, uint32_t>{s.id, 0});
    wall_h_[s.w][it->second] = s.h, wall_f_[s.w][it->second] = s.force, wall_touch_[s.w][it->second] = 1;
  }
  n_own_ = n;
}

// The single process's new order (wrap_and_sort: a stable counting sort by
// cell of the old order): g = the particles of all ranks in the cells
// before, plus those of the same cell before in the old order. A cell column
// is one rank's, so the order within a cell is known here; the counts of the
// other cells come from a sum over the ranks.
void Decomposed::order_owned() {
  const size_t cells = grid_.cells();
  std::vector<uint32_t> cell(n_own_), count(cells + 1, 0);
  for (size_t k = 0; k < n_own_; ++k) {
    const auto [cx, cy, cz] = grid_.coords_of(p_.position[k]);
    cell[k] = static_cast<uint32_t>(grid_.cell_index(cx, cy, cz));
    ++count[cell[k] + 1];
  }
  {
    const Counted counted(static_cast<int64_t>(count.size() * sizeof(uint32_t)));
    MPI_Allreduce(MPI_IN_PLACE, count.data(), static_cast<int>(cells + 1), MPI_UINT32_T, MPI_SUM, comm_);
  }
  for (size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  cell_start_ = count;  // for a saved state's continuation
  std::vector<uint32_t> order(n_own_);
  for (size_t k = 0; k < n_own_; ++k) order[k] = static_cast<uint32_t>(k);
  std::sort(order.begin(), order.end(),
            [&](uint32_t a, uint32_t b) { return cell[a] != cell[b] ? cell[a] < cell[b] : g_[a] < g_[b]; });
  std::vector<uint32_t> new_g(n_own_);
  for (size_t q = 0; q < n_own_; ++q) {
    const uint32_t k = order[q];
    const uint32_t first = (q > 0 && cell[order[q - 1]] == cell[k]) ? new_g[q - 1] + 1 : count[cell[k]];
    new_g[q] = first;
  }
  auto permute = [&](auto& v) {
    auto copy = v;
    for (size_t q = 0; q < n_own_; ++q) v[q] = copy[order[q]];
  };
  permute(p_.id), permute(p_.material), permute(p_.image), permute(p_.radius), permute(p_.inv_mass);
  permute(p_.inv_inertia), permute(p_.position), permute(p_.velocity), permute(p_.angular_velocity);
  permute(p_.start_position);
  for (size_t w = 0; w < walls_.size(); ++w) permute(wall_h_[w]), permute(wall_f_[w]), permute(wall_touch_[w]);
  g_ = new_g;
}

// Engine::derive_zones: even slabs in y at least kZoneReaches pair reaches
// wide (at most kMaxZones, one below kParallelMinimum particles), a block's
// zone by the mean y of its particles in order. The sum needs every
// particle of the block, and a block of the cell order lies across the
// slabs' cuts, so every rank gets every particle's y (8 bytes a particle per
// rebuild; docs/parallel.md, open questions).
void Decomposed::derive_zones(double r_max) {
  using engine_detail::kMaxZones, engine_detail::kZoneReaches;
  const double ly = sc_.box_y;
  zones_ = 1;
  if (n_total_ >= kParallelMinimum) {
    double pairs_of_slabs = std::floor(ly / (2.0 * kZoneReaches * (2.0 * r_max + skin_)));
    if (!(pairs_of_slabs >= 1.0)) pairs_of_slabs = 1.0;
    zones_ = 2 * static_cast<size_t>(std::min(pairs_of_slabs, kMaxZones / 2.0));
  }
  if (zones_ == 1) return;
  std::vector<double> y(n_total_, 0.0);  // one rank's nonzero per entry: the sum over ranks is exact
  for (size_t k = 0; k < n_own_; ++k) y[g_[k]] = reference_[k].y;
  {
    const Counted counted(static_cast<int64_t>(y.size() * sizeof(double)));
    MPI_Allreduce(MPI_IN_PLACE, y.data(), static_cast<int>(n_total_), MPI_DOUBLE, MPI_SUM, comm_);
  }
  const size_t blocks = (n_total_ + kBlock - 1) / kBlock;
  block_zone_.resize(blocks);
  for (size_t b = 0; b < blocks; ++b) {
    const size_t begin = b * kBlock, end = std::min(n_total_, begin + kBlock);
    double sum = 0.0;
    for (size_t k = begin; k < end; ++k) sum += y[k];
    const double slab = std::floor(sum / static_cast<double>(end - begin) / ly * static_cast<double>(zones_));
    block_zone_[b] = slab >= 1.0 ? static_cast<uint32_t>(std::min(slab, zones_ - 1.0)) : 0;
  }
}

// Ghosts: every particle of the cell columns within the widest stencil's
// reach in x of a rank's slab (periodic), whole columns, so that each cell a
// rank searches holds all its particles.
void Decomposed::exchange_ghosts() {
  double r_max = 0.0;
  for (size_t k = 0; k < n_own_; ++k) r_max = std::max(r_max, p_.radius[k]);
  r_max = all_max(r_max, comm_);
  // Bonded partners too: the longest bond now (its far end as of the last
  // step), which grows by less than a skin before the next rebuild.
  const int reach =
      std::max(grid_.reach_of(r_max, skin_)[0], static_cast<int>(std::ceil((longest_bond_ + 2.0 * skin_) / grid_.hx)));
  const int nx = grid_.nx;
  auto ghost_of = [&](int column, int s) {  // column is within reach of rank s's slab, not in it
    const int a = column_first_[s], b = column_first_[s + 1];
    if (column >= a && column < b) return false;
    const int left = ((a - column) % nx + nx) % nx, right = ((column - (b - 1)) % nx + nx) % nx;
    return std::min(left, right) <= reach;
  };
  send_.assign(P_, {});
  std::vector<std::vector<GhostInit>> out(P_);
  for (size_t k = 0; k < n_own_; ++k) {
    const int column = grid_.coords_of(reference_[k])[0];  // where it was at the rebuild
    for (int s = 0; s < P_; ++s) {
      if (s == me_ || !ghost_of(column, s)) continue;
      send_[s].push_back(static_cast<uint32_t>(k));
      out[s].push_back(as_ghost(p_, k, g_[k]));
    }
  }
  // The counts per source, to place each source's ghosts in a run.
  std::vector<int> send_count(P_), recv_count(P_);
  for (int s = 0; s < P_; ++s) send_count[s] = static_cast<int>(out[s].size());
  {
    const Counted counted(P_ * int64_t{sizeof(int)});
    MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, comm_);
  }
  const std::vector<GhostInit> in = all_to_all(out, comm_);
  ghost_from_.assign(P_ + 1, n_own_);
  for (int s = 0; s < P_; ++s) ghost_from_[s + 1] = ghost_from_[s] + recv_count[s];
  const size_t n = n_own_ + in.size();
  most_ghosts_ = std::max(most_ghosts_, static_cast<int64_t>(in.size()));
  p_.resize(n);
  g_.resize(n);
  for (size_t a = 0; a < in.size(); ++a) {
    put(p_, n_own_ + a, in[a]);
    g_[n_own_ + a] = in[a].g;
  }
}

// The ghosts' positions, velocities and spins after the drift (every step
// without a rebuild; the lists are the rebuild's).
void Decomposed::forward_ghosts() {
  if (P_ == 1) return;
  std::vector<std::vector<GhostMotion>>& out = ghost_out_;
  out.resize(P_);
  for (int s = 0; s < P_; ++s) {
    out[s].clear();
    for (const uint32_t k : send_[s]) out[s].push_back({p_.position[k], p_.velocity[k], p_.angular_velocity[k]});
  }
  std::vector<GhostMotion>& in = ghost_in_;
  all_to_all(out, in, scratch_, comm_);
  for (size_t a = 0; a < in.size(); ++a) {
    const size_t k = n_own_ + a;
    p_.position[k] = in[a].position, p_.velocity[k] = in[a].velocity, p_.angular_velocity[k] = in[a].angular_velocity;
  }
}

}  // namespace caldem::decomposed_detail
