// The decomposed run's walls and tools (decomposed.h): their contacts with
// each rank's particles, their totals in the single process's block order,
// and the second half kick.
#include "core/parallel/decomposed.h"

#include <algorithm>

#include "core/engine/kinematics.h"
#include "core/geometry/tools.h"
#include "core/geometry/wall.h"
#include "core/parallel/collectives.h"

namespace caldem::decomposed_detail {

// Engine::finish_forces: the walls on each owned particle, their totals
// summed per fixed block of the single process's order and then over the
// blocks in order, and the second half kick. Wall by wall over the
// particles: each particle still gets its walls' forces in the engine's
// order (walls, then tools: Engine::wall_block, tool_block).
void Decomposed::finish(bool kick) {
  double max_ratio = 0.0;
  std::vector<WallForce>& contributions = wall_mine_;
  contributions.clear();
  for (size_t w = 0; w < walls_.size(); ++w) {
    const WallState& surface = walls_[w];
    ContactHistory* const history = wall_h_[w].data();
    Vec3* const wall_force = wall_f_[w].data();
    uint8_t* const touching = wall_touch_[w].data();
    const bool plane = w < n_walls_;
    const ToolSpec* const tool_spec = plane ? nullptr : &sc_.tools[w - n_walls_];
    const ToolState tool = plane ? ToolState{} : tool_state_at(*tool_spec, surface.z);
    for (size_t k = 0; k < n_own_; ++k) {
      const double r = p_.radius[k];
      const Vec3& x = p_.position[k];
      double overlap;
      Vec3 normal, surface_velocity;
      if (plane) {
        const WallSpec& spec = sc_.walls[w];
        const double s = spec.normal_sign;
        overlap = r - s * (x.z - surface.z);
        normal = {0.0, 0.0, -s};
        surface_velocity = {spec.surface_velocity_x, 0.0, surface.velocity};
      } else {
        double dx = 0.0;
        const ToolContact tc = tool_contact(*tool_spec, tool, x, r, p_.image[k][0], sc_.box_x, sc_.box_y, &dx);
        overlap = tc.overlap;
        normal = tc.normal;
        surface_velocity = {0.0, 0.0, surface.velocity};
        if (overlap > 0.0) surface_velocity = tool_surface_velocity(*tool_spec, tool, surface.velocity, tc, x, dx);
      }
      if (overlap <= 0.0) {
        if (touching[k]) history[k] = ContactHistory{}, wall_force[k] = Vec3{}, touching[k] = 0;
        continue;
      }
      const ContactKinematics c = surface_kinematics(normal, overlap, r, p_.inv_mass[k], p_.velocity[k],
                                                     p_.angular_velocity[k], surface_velocity, dt_);
      const ContactForce f = model_.evaluate_surface<true>(c, model_.surface_cell(w, p_.material[k]), history[k]);
      p_.force[k] += f.force_on_i;
      p_.torque[k] += f.torque_on_i;
      wall_force[k] = f.force_on_i;
      touching[k] = 1;
      contributions.push_back({g_[k], static_cast<uint32_t>(w), f.force_on_i});
      max_ratio = std::max(max_ratio, overlap / r);
    }
  }
  bool finite = true;
  if (kick) {
    const double h = 0.5 * dt_;
    const Vec3 h_gravity = h * sc_.gravity;
    const bool gravity = sc_.gravity.x != 0.0 || sc_.gravity.y != 0.0 || sc_.gravity.z != 0.0;
    for (size_t k = 0; k < n_own_; ++k) {
      engine_detail::half_kick(p_, k, h, h_gravity, gravity);
      finite = finite && engine_detail::finite_motion(p_, k);
    }
  }
  surface_ratio_ = all_max(max_ratio, comm_);
  int ok = finite ? 1 : 0;
  {
    const Counted counted(sizeof ok);
    MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm_);
  }
  finite_ = ok != 0;
  // The totals: every rank gets the contacts' forces, merged into the single
  // process's order (each rank's are in (wall, g) order); per wall, each
  // block's sum, then the blocks' in order (a block without a contact adds
  // nothing: its sum is +0).
  gather(contributions, wall_all_, scratch_, comm_);
  merge_rank_runs();
  wall_sums_.resize(walls_.size());
  for (WallSums& w : wall_sums_) w = WallSums{};
  for (const WallForce& c : wall_all_) {
    WallSums& w = wall_sums_[c.w];
    if (c.g / kBlock != w.block) {
      if (w.block != SIZE_MAX) w.total += w.block_sum;
      w.block = c.g / kBlock;
      w.block_sum = Vec3{};
    }
    w.block_sum += c.f;
  }
  for (size_t w = 0; w < walls_.size(); ++w) {
    WallSums& sums = wall_sums_[w];
    if (sums.block != SIZE_MAX) sums.total += sums.block_sum;
    walls_[w].force = -sums.total;
  }
}

// wall_all_, the ranks' runs in rank order (gather's offsets in scratch_),
// each in (wall, g) order, merged into that order: neighbouring runs in
// pairs until one is left (no sort of the whole, and no allocation once the
// buffers have grown).
void Decomposed::merge_rank_runs() {
  run_bounds_.clear();
  for (int s = 0; s < P_; ++s) run_bounds_.push_back(static_cast<size_t>(scratch_.recv_at[s]) / sizeof(WallForce));
  run_bounds_.push_back(wall_all_.size());
  const auto before = [](const WallForce& a, const WallForce& b) { return a.w != b.w ? a.w < b.w : a.g < b.g; };
  while (run_bounds_.size() > 2) {
    wall_merged_.resize(wall_all_.size());
    size_t kept = 0;
    for (size_t q = 0; q + 1 < run_bounds_.size(); q += 2) {
      const size_t lo = run_bounds_[q], mid = run_bounds_[q + 1];
      const size_t hi = q + 2 < run_bounds_.size() ? run_bounds_[q + 2] : mid;
      std::merge(wall_all_.begin() + lo, wall_all_.begin() + mid, wall_all_.begin() + mid, wall_all_.begin() + hi,
                 wall_merged_.begin() + lo, before);
      run_bounds_[kept++] = lo;
    }
    run_bounds_[kept++] = wall_all_.size();
    run_bounds_.resize(kept);
    wall_all_.swap(wall_merged_);
  }
}

}  // namespace caldem::decomposed_detail
