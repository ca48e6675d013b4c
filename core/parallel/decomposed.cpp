// The decomposed run's set-up from a scenario and its step (decomposed.h):
// Engine::step's stages on one rank's particles.
#include "core/parallel/decomposed.h"

#include <sstream>

#include "core/engine/setup.h"
#include "core/engine/time_step.h"
#include "core/geometry/wall.h"
#include "core/parallel/collectives.h"

namespace caldem::decomposed_detail {

Decomposed::Decomposed(const Scenario& scenario, MPI_Comm comm, const SavedState* from) : sc_(scenario), comm_(comm) {
  MPI_Comm_rank(comm_, &me_);
  MPI_Comm_size(comm_, &P_);
  n_total_ = sc_.particles.size();
  dt_ = resolve_time_step(sc_);
  model_ = Model(sc_, materials_used(sc_), dt_);
  total_steps_ = run_steps(sc_, dt_);
  skin_ = neighbor_skin(sc_);
  n_walls_ = sc_.walls.size();
  walls_.resize(n_walls_ + sc_.tools.size());
  for (size_t w = 0; w < n_walls_; ++w) walls_[w].z = sc_.walls[w].z;
  for (size_t t = 0; t < sc_.tools.size(); ++t)
    walls_[n_walls_ + t].z = sc_.tools[t].kind == ToolSpec::Kind::roll ? sc_.tools[t].axis_x : sc_.tools[t].z;
  wall_h_.resize(walls_.size());
  wall_f_.resize(walls_.size());
  wall_touch_.resize(walls_.size());
  if (from) {
    adopt(*from);
    return;
  }
  // Before the first rebuild rank r holds a share of the ids (index = id, as
  // the single process has them); the first rebuild gives them to their slabs.
  const size_t lo = n_total_ * me_ / P_, hi = n_total_ * (me_ + 1) / P_;
  resize_owned(hi - lo);
  for (size_t k = 0; k < hi - lo; ++k) {
    const ParticleInit& init = sc_.particles[lo + k];
    place_particle(p_, k, static_cast<uint32_t>(lo + k), init, sc_.materials[init.material]);
    g_[k] = static_cast<uint32_t>(lo + k);
  }
  // Engine::initialise_bonds; each rank keeps those with an end among its
  // first share, and checks them all (a bad bond stops every rank).
  for (size_t k = 0; k < sc_.bonds.size(); ++k) {
    const BondStart start = bond_start(sc_, model_, k);
    const uint32_t a = start.a, c = start.b;
    if (!((a >= lo && a < hi) || (c >= lo && c < hi))) continue;
    HeldBond bond{};
    bond.id = static_cast<uint32_t>(k), bond.a = a, bond.b = c;
    bond.image_shift = start.image_shift;
    bond.law = start.law;
    bond.radius = start.radius;
    bond.rest_length = start.rest_length;
    bond.intact = 1;
    bonds_.push_back(bond);
  }
  rebuild();
  pair_pass();
  bond_pass();
  gather_cross();
  finish(false);
}

void Decomposed::resize_owned(size_t n) {
  p_.resize(n);
  g_.resize(n);
  n_own_ = n;
  for (size_t w = 0; w < walls_.size(); ++w) {
    wall_h_[w].assign(n, ContactHistory{});
    wall_f_[w].assign(n, Vec3{});
    wall_touch_[w].assign(n, 0);
  }
}

void Decomposed::check_state() {
  if (!finite_) {
    std::ostringstream s;
    s << "the state became NaN or infinite at step " << step_ << " (t = " << time_ << " s); the time step " << dt_
      << " s may be too large";
    throw SimulationError(s.str());
  }
  double ratio = surface_ratio_;
  if (pair_excess_ > 0.0) {  // largest_pair_overlap_ratio over the pairs here, then the ranks
    double worst = 0.0;
    for (size_t k = 0; k < pi_.size(); ++k) {
      if (!touching_[k]) continue;
      const double r_sum = p_.radius[pi_[k]] + p_.radius[pj_[k]];
      const double overlap =
          r_sum -
          std::sqrt(norm2(separation(p_.position[pi_[k]], p_.position[pj_[k]], shift_[k], sc_.box_x, sc_.box_y)));
      if (overlap > 0.0) worst = std::max(worst, overlap / std::min(p_.radius[pi_[k]], p_.radius[pj_[k]]));
    }
    ratio = std::max(ratio, all_max(worst, comm_));
  }
  if (ratio > sc_.checks.max_overlap_fraction) {
    std::ostringstream s;
    s << "runaway overlap at step " << step_ << " (t = " << time_ << " s): an overlap of " << ratio
      << " of the smaller radius exceeds checks.max_overlap_fraction = " << sc_.checks.max_overlap_fraction
      << "; the time step may be too large, the tool too fast or the load too high";
    throw SimulationError(s.str());
  }
}

// Engine::step, decomposed.
void Decomposed::step() {
  const double h = 0.5 * dt_;
  const Vec3 h_gravity = h * sc_.gravity;
  const bool gravity = sc_.gravity.x != 0.0 || sc_.gravity.y != 0.0 || sc_.gravity.z != 0.0;
  double max_d2 = 0.0;
  for (size_t k = 0; k < n_own_; ++k) {
    engine_detail::half_kick(p_, k, h, h_gravity, gravity);
    p_.position[k] += dt_ * p_.velocity[k];
    max_d2 = std::max(max_d2, norm2(p_.position[k] - reference_[k]));
  }
  max_d2 = all_max(max_d2, comm_);
  const bool rebuild_due = std::sqrt(max_d2) + 0.0 > 0.5 * skin_;  // NeighborList::exceeds_skin, radii constant
  for (size_t w = 0; w < walls_.size(); ++w)
    advance_wall(w < n_walls_ ? sc_.walls[w].stages : sc_.tool_stages[w - n_walls_], walls_[w], step_, time_, dt_);
  if (rebuild_due) rebuild();
  else forward_ghosts();
  pair_pass();
  bond_pass();
  gather_cross();
  finish(true);
  time_ += dt_;
  ++step_;
  check_state();
}

DecompositionStats Decomposed::traffic() const {
  DecompositionStats s;
  s.migrations = migrated_;
  s.most_ghosts = most_ghosts_;
  MPI_Allreduce(MPI_IN_PLACE, &s.migrations, 1, MPI_INT64_T, MPI_SUM, comm_);
  MPI_Allreduce(MPI_IN_PLACE, &s.most_ghosts, 1, MPI_INT64_T, MPI_MAX, comm_);
  s.mpi_seconds.resize(P_);
  s.mpi_bytes.resize(P_);
  const double mine[2] = {traffic_of_rank.seconds, static_cast<double>(traffic_of_rank.bytes)};
  std::vector<double> all(2 * P_);
  MPI_Allgather(mine, 2, MPI_DOUBLE, all.data(), 2, MPI_DOUBLE, comm_);
  for (int r = 0; r < P_; ++r) s.mpi_seconds[r] = all[2 * r], s.mpi_bytes[r] = all[2 * r + 1];
  s.recuts = recuts_;  // the same on every rank, as the imbalances
  s.imbalance = imbalance_;
  s.most_imbalance = most_imbalance_;
  return s;
}

}  // namespace caldem::decomposed_detail
