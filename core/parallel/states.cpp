// The decomposed run's whole state (decomposed.h): gathered on rank 0 in the
// single process's order for the outputs and saved states, and a saved state
// shared out among the ranks to resume it.
#include "core/parallel/decomposed.h"

#include "core/parallel/collectives.h"

namespace caldem::decomposed_detail {

// The state in the single process's order on rank 0: particles by g, pairs
// by (g of i, the order of i's pairs), the walls' contacts; what the outputs
// and Engine's diagnostics read of it.
void Decomposed::gathered(State& out, Diagnostics& d, bool whole) const {
  std::vector<Moving> mine(n_own_);
  for (size_t k = 0; k < n_own_; ++k) mine[k] = as_moving(p_, k, g_[k]);
  std::vector<PairRecord> pairs;
  for (size_t k = 0; k < pi_.size(); ++k)
    if (owned(pi_[k]))
      pairs.push_back({hist_[k], result_[k], g_[pi_[k]], g_[pj_[k]], {shift_[k][0], shift_[k][1]}, touching_[k]});
  std::vector<WallSlot> slots;  // by g here
  for (size_t w = 0; w < walls_.size(); ++w)
    for (size_t k = 0; k < n_own_; ++k)
      if (wall_touch_[w][k]) slots.push_back({g_[k], static_cast<uint32_t>(w), wall_h_[w][k], wall_f_[w][k]});
  std::vector<Spent> spent;
  if (whole)
    for (size_t k = 0; k < n_own_; ++k) spent.push_back({p_.force[k], p_.torque[k], reference_[k], g_[k]});
  const std::vector<Spent> all_spent = gather(spent, comm_, 0);
  struct GatheredBond {
    HeldBond bond;
    uint32_t gi, gj;
  };
  std::vector<GatheredBond> bonds;
  for (size_t k = 0; k < bonds_.size(); ++k)
    if (owned(bi_[k])) bonds.push_back({bonds_[k], g_[bi_[k]], g_[bj_[k]]});
  std::vector<GatheredBond> all_bonds = gather(bonds, comm_, 0);
  std::vector<BrokenRecord> all_broken = gather(broken_, comm_, 0);
  const std::vector<Moving> all = gather(mine, comm_, 0);
  std::vector<PairRecord> all_pairs = gather(pairs, comm_, 0);
  const std::vector<WallSlot> all_slots = gather(slots, comm_, 0);
  if (me_ != 0) return;
  const size_t n = all.size();
  ParticleArrays& p = out.particles;
  p.resize(n);
  for (const Moving& m : all) put(p, m.g, m);
  // A particle's pairs all come from its owner, in order: a stable sort by i.
  std::stable_sort(all_pairs.begin(), all_pairs.end(),
                   [](const PairRecord& a, const PairRecord& b) { return a.gi < b.gi; });
  PairArrays& q = out.pairs;
  const size_t m = all_pairs.size();
  q.i.resize(m), q.j.resize(m), q.shift.resize(m), q.touching.resize(m), q.force.resize(m);
  std::vector<ContactHistory> histories(m);
  for (size_t k = 0; k < m; ++k) {
    q.i[k] = all_pairs[k].gi, q.j[k] = all_pairs[k].gj;
    q.shift[k] = {all_pairs[k].shift[0], all_pairs[k].shift[1]};
    q.touching[k] = all_pairs[k].touching;
    q.force[k] = all_pairs[k].result;
    histories[k] = all_pairs[k].h;
  }
  q.history.assign(histories);
  q.results_current = true;
  for (const Spent& x : all_spent) p.force[x.g] = x.force, p.torque[x.g] = x.torque;
  std::sort(all_bonds.begin(), all_bonds.end(), [](const GatheredBond& x, const GatheredBond& y) {
    return std::tie(x.gi, x.bond.id) < std::tie(y.gi, y.bond.id);
  });
  BondArrays& b = out.bonds;
  const size_t mb = all_bonds.size();
  b.i.resize(mb), b.j.resize(mb), b.image_shift.resize(mb), b.shift.resize(mb), b.radius.resize(mb);
  b.rest_length.resize(mb), b.law.resize(mb), b.intact.resize(mb), b.load.resize(mb);
  for (size_t k = 0; k < mb; ++k) {
    const HeldBond& x = all_bonds[k].bond;
    b.i[k] = all_bonds[k].gi, b.j[k] = all_bonds[k].gj, b.image_shift[k] = x.image_shift;
    b.shift[k] = {static_cast<int8_t>(x.image_shift[0] - p.image[b.i[k]][0] + p.image[b.j[k]][0]),
                  static_cast<int8_t>(x.image_shift[1] - p.image[b.i[k]][1] + p.image[b.j[k]][1])};
    b.radius[k] = x.radius, b.rest_length[k] = x.rest_length, b.law[k] = x.law, b.intact[k] = x.intact;
    b.load[k] = x.load;
  }
  std::sort(all_broken.begin(), all_broken.end(), [](const BrokenRecord& x, const BrokenRecord& y) {
    return std::tie(x.rec.step, x.gi, x.id) < std::tie(y.rec.step, y.gi, y.id);
  });
  out.broken_bonds.clear();
  for (const BrokenRecord& r : all_broken) out.broken_bonds.push_back(r.rec);
  out.walls.assign(walls_.begin(), walls_.begin() + static_cast<std::ptrdiff_t>(n_walls_));
  out.tools.assign(walls_.begin() + static_cast<std::ptrdiff_t>(n_walls_), walls_.end());
  for (auto* group : {&out.walls, &out.tools})
    for (WallState& w : *group) {
      w.history.with_eepa = model_.any_plastic_history();
      w.cover_all(n);
    }
  for (const WallSlot& s : all_slots) {
    WallState& surface = s.w < n_walls_ ? out.walls[s.w] : out.tools[s.w - n_walls_];
    surface.force_on_particle[s.id] = s.force;
    surface.history.set(s.id, s.h);
    surface.touching[s.id] = 1;
  }
  out.time = time_;
  out.step = step_;
  d = diagnostics_of(sc_, model_, out, pair_max_fn_);
}

void Decomposed::save(const std::string& path) const {
  State st;
  Diagnostics d;
  gathered(st, d, true);
  struct Reference {
    Vec3 x;
    uint32_t g;
  };
  std::vector<Reference> mine(n_own_);
  for (size_t k = 0; k < n_own_; ++k) mine[k] = {reference_[k], g_[k]};
  const std::vector<Reference> all = gather(mine, comm_, 0);
  if (me_ != 0) return;
  Continuation& c = st.continuation;
  c.reference_position.resize(n_total_);
  for (const Reference& r : all) c.reference_position[r.g] = r.x;
  c.reference_radius = st.particles.radius;  // radii do not change in a decomposed run
  c.cell_start = cell_start_;
  c.cells = {grid_.nx, grid_.ny, grid_.nz};
  c.grid = {grid_.hx, grid_.hy, grid_.hz, grid_.z0, r_max_};
  c.rebuilds = rebuilds_;
  // The walls' loops of a run resumed from it visit every particle's slot
  // at first (the slots cover them all): no range of the last step.
  c.surface_range.assign(walls_.size(), {0, 0});
  c.surface_range_valid.assign(walls_.size(), 0);
  c.rebuild_due = 0;  // the next step's drift decides
  write_state_file(path, st, sc_.box_x, sc_.box_y);
}

// Engine::adopt, decomposed: the saved order is the single process's (g is
// the index in the file), the grid and the owners those of its last rebuild
// (the columns of the reference positions), its pairs and bonds in the
// file's order, the forces of its last step for the next half kick. The
// zones are those of the last rebuild, from the reference positions.
void Decomposed::adopt(const SavedState& from) {
  const State& st = from.state;
  const Continuation& c = st.continuation;
  const size_t n = st.particles.size();
  if (st.bonds.rest_length.size() != st.bonds.size())
    throw DecompositionRefused("the saved state's bonds have no rest lengths (a state file before version 6): "
                               "resume it as a single process (without mpirun)");
  if (n != n_total_ || c.reference_position.size() != n || st.walls.size() != n_walls_ ||
      st.tools.size() != walls_.size() - n_walls_)
    throw DecompositionRefused("the saved state does not belong to this scenario (another number of particles, "
                               "walls or tools)");
  grid_.nx = c.cells[0], grid_.ny = c.cells[1], grid_.nz = c.cells[2];
  grid_.hx = c.grid[0], grid_.hy = c.grid[1], grid_.hz = c.grid[2], grid_.z0 = c.grid[3];
  r_max_ = c.grid[4];
  grid_.derive_bands(n);
  cell_start_ = c.cell_start;
  if (grid_.nx < P_) {
    std::ostringstream s;
    s << "the box cannot be cut into " << P_ << " slabs: the saved state's neighbour grid has " << grid_.nx
      << " cell columns in x; run on at most " << grid_.nx << " ranks";
    throw DecompositionRefused(s.str());
  }
  column_first_.resize(P_ + 1);
  for (int r = 0; r <= P_; ++r) column_first_[r] = static_cast<int>(static_cast<int64_t>(grid_.nx) * r / P_);
  const ParticleArrays& q = st.particles;
  std::vector<uint32_t> mine;
  for (size_t k = 0; k < n; ++k)
    if (owner_of_column(grid_.coords_of(c.reference_position[k])[0]) == me_) mine.push_back(static_cast<uint32_t>(k));
  resize_owned(mine.size());
  reference_.resize(mine.size());
  for (size_t a = 0; a < mine.size(); ++a) {
    const size_t k = mine[a];
    put(p_, a, as_moving(q, k, static_cast<uint32_t>(k)));
    g_[a] = static_cast<uint32_t>(k), p_.force[a] = q.force[k], p_.torque[a] = q.torque[k];
    reference_[a] = c.reference_position[k];
    for (size_t w = 0; w < walls_.size(); ++w) {
      const WallState& surface = w < n_walls_ ? st.walls[w] : st.tools[w - n_walls_];
      if (!surface.in_window(k) || !surface.touching[k - surface.first]) continue;
      wall_h_[w][a] = surface.history_of(k), wall_f_[w][a] = surface.force_on(k), wall_touch_[w][a] = 1;
    }
  }
  for (size_t w = 0; w < walls_.size(); ++w) {
    const WallState& x = w < n_walls_ ? st.walls[w] : st.tools[w - n_walls_];
    WallState& y = walls_[w];
    y.z = x.z, y.velocity = x.velocity, y.stage = x.stage, y.stage_start_step = x.stage_start_step;
    y.stage_start_time = x.stage_start_time, y.force = x.force;
  }
  time_ = st.time, step_ = st.step, rebuilds_ = c.rebuilds;
  derive_zones(r_max_);
  // The longest bond, for the ghosts' reach (every rank has the whole state).
  longest_bond_ = 0.0;
  for (size_t k = 0; k < st.bonds.size(); ++k)
    if (st.bonds.intact[k])
      longest_bond_ = std::max(longest_bond_, norm(separation(q.position[st.bonds.i[k]], q.position[st.bonds.j[k]],
                                                              st.bonds.shift[k], sc_.box_x, sc_.box_y)));
  exchange_ghosts();
  std::vector<int64_t> local(n, -1);  // by g
  for (size_t k = 0; k < p_.size(); ++k) local[g_[k]] = static_cast<int64_t>(k);
  const PairArrays& pairs = st.pairs;
  pi_.clear(), pj_.clear(), shift_.clear(), hist_.clear(), touching_.clear(), result_.clear();
  double max_fn = 0.0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const int64_t i = local[pairs.i[k]], j = local[pairs.j[k]];
    const bool own_i = i >= 0 && owned(static_cast<uint32_t>(i)), own_j = j >= 0 && owned(static_cast<uint32_t>(j));
    if (!own_i && !own_j) continue;
    if (i < 0 || j < 0) throw DecompositionRefused("a pair of the saved state reaches beyond the ranks' ghosts");
    pi_.push_back(static_cast<uint32_t>(i)), pj_.push_back(static_cast<uint32_t>(j)), shift_.push_back(pairs.shift[k]);
    hist_.push_back(pairs.history.get(k)), touching_.push_back(pairs.touching[k]);
    result_.push_back(pairs.result(k));
    if (own_i) max_fn = std::max(max_fn, pair_normal_force(st, k, sc_.box_x, sc_.box_y));
  }
  pair_max_fn_ = all_max(max_fn, comm_);  // as Engine::adopt: from the file's record of the last pass
  derive_pair_ends();
  bonds_.clear();
  const BondArrays& b = st.bonds;
  for (size_t k = 0; k < b.size(); ++k) {
    const int64_t i = local[b.i[k]], j = local[b.j[k]];
    if (!((i >= 0 && owned(static_cast<uint32_t>(i))) || (j >= 0 && owned(static_cast<uint32_t>(j))))) continue;
    HeldBond bond{};
    bond.load = b.load[k], bond.radius = b.radius[k], bond.rest_length = b.rest_length[k];
    bond.id = static_cast<uint32_t>(k);  // the file's order is the bond order; it keeps it from here on
    bond.a = q.id[b.i[k]], bond.b = q.id[b.j[k]];
    bond.image_shift = b.image_shift[k];
    bond.law = b.law[k];
    bond.intact = b.intact[k];
    bonds_.push_back(bond);
  }
  std::vector<HeldBond> none;
  place_bonds(none);
  if (me_ == 0)
    for (size_t k = 0; k < st.broken_bonds.size(); ++k)
      broken_.push_back({st.broken_bonds[k], 0, static_cast<uint32_t>(k)});
}

}  // namespace caldem::decomposed_detail
