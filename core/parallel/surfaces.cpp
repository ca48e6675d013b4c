// The decomposed run's walls and tools (decomposed.h): their contacts with
// each rank's particles, their totals in the single process's block order,
// and the second half kick.
#include "core/parallel/decomposed.h"

#include "core/engine/kinematics.h"
#include "core/geometry/tools.h"
#include "core/geometry/wall.h"
#include "core/parallel/collectives.h"

namespace caldem::decomposed_detail {

// Engine::finish_forces: the walls on each owned particle, their totals
// summed per fixed block of the single process's order and then over the
// blocks in order, and the second half kick.
void Decomposed::finish(bool kick) {
  const double h = 0.5 * dt_;
  const Vec3 h_gravity = h * sc_.gravity;
  const bool gravity = sc_.gravity.x != 0.0 || sc_.gravity.y != 0.0 || sc_.gravity.z != 0.0;
  double max_ratio = 0.0;
  bool finite = true;
  std::vector<WallForce> contributions;
  for (size_t k = 0; k < n_own_; ++k) {
    for (size_t w = 0; w < walls_.size(); ++w) {  // walls, then tools (Engine::wall_block, tool_block)
      const WallState& surface = walls_[w];
      const double r = p_.radius[k];
      const Vec3& x = p_.position[k];
      double overlap;
      Vec3 normal, surface_velocity;
      if (w < n_walls_) {
        const WallSpec& spec = sc_.walls[w];
        const double s = spec.normal_sign;
        overlap = r - s * (x.z - surface.z);
        normal = {0.0, 0.0, -s};
        surface_velocity = {spec.surface_velocity_x, 0.0, surface.velocity};
      } else {
        const ToolSpec& spec = sc_.tools[w - n_walls_];
        const ToolState tool = tool_state_at(spec, surface.z);
        double dx = 0.0;
        const ToolContact tc = tool_contact(spec, tool, x, r, p_.image[k][0], sc_.box_x, sc_.box_y, &dx);
        overlap = tc.overlap;
        normal = tc.normal;
        surface_velocity = {0.0, 0.0, surface.velocity};
        if (overlap > 0.0) surface_velocity = tool_surface_velocity(spec, tool, surface.velocity, tc, x, dx);
      }
      if (overlap <= 0.0) {
        if (wall_touch_[w][k]) wall_h_[w][k] = ContactHistory{}, wall_f_[w][k] = Vec3{}, wall_touch_[w][k] = 0;
        continue;
      }
      const ContactKinematics c = surface_kinematics(normal, overlap, r, p_.inv_mass[k], p_.velocity[k],
                                                     p_.angular_velocity[k], surface_velocity, dt_);
      const ContactForce f = model_.evaluate_surface<true>(c, model_.surface_cell(w, p_.material[k]), wall_h_[w][k]);
      p_.force[k] += f.force_on_i;
      p_.torque[k] += f.torque_on_i;
      wall_f_[w][k] = f.force_on_i;
      wall_touch_[w][k] = 1;
      contributions.push_back({g_[k], static_cast<uint32_t>(w), f.force_on_i});
      max_ratio = std::max(max_ratio, overlap / r);
    }
    if (!kick) continue;
    engine_detail::half_kick(p_, k, h, h_gravity, gravity);
    finite = finite && engine_detail::finite_motion(p_, k);
  }
  surface_ratio_ = all_max(max_ratio, comm_);
  int ok = finite ? 1 : 0;
  {
    const Counted counted(sizeof ok);
    MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm_);
  }
  finite_ = ok != 0;
  // The totals: every rank gets the contacts' forces, sorted into the single
  // process's order; each block's sum, then the blocks' in order (a block
  // without a contact adds nothing: its sum is +0).
  std::vector<WallForce> all = gather(contributions, comm_);
  std::sort(all.begin(), all.end(),
            [](const WallForce& a, const WallForce& b) { return a.w != b.w ? a.w < b.w : a.g < b.g; });
  for (size_t w = 0; w < walls_.size(); ++w) {
    Vec3 total, block_sum;
    size_t block = SIZE_MAX;
    for (const WallForce& c : all) {
      if (c.w != w) continue;
      if (c.g / kBlock != block) {
        if (block != SIZE_MAX) total += block_sum;
        block = c.g / kBlock;
        block_sum = Vec3{};
      }
      block_sum += c.f;
    }
    if (block != SIZE_MAX) total += block_sum;
    walls_[w].force = -total;
  }
}

}  // namespace caldem::decomposed_detail
