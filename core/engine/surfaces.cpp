// Walls and tools: their motion, and the end of the force pass (the gather of the cross
// ends, the walls' and tools' forces, the second half kick).
#include <algorithm>
#include <cmath>

#include <omp.h>

#include "core/engine/engine.h"
#include "core/engine/engine_internal.h"
#include "core/engine/kinematics.h"
#include "core/geometry/wall.h"

namespace caldem {

using namespace engine_detail;

// A wall or tool whose last stage ends in this step ends a process
// (process/process.h: process_done), whose outputs are then written: the
// step keeps its pairs' results whatever keep_pair_results() says.
void Engine::move_walls() {
  motion_ended_ = false;
  auto advance = [this](const std::vector<WallStage>& stages, WallState& surface) {
    const bool done = wall_motion_done(stages, surface);
    advance_wall(stages, surface, state_.step, state_.time, dt_);
    motion_ended_ = motion_ended_ || (!done && wall_motion_done(stages, surface));
  };
  for (size_t w = 0; w < scenario_.walls.size(); ++w) advance(scenario_.walls[w].stages, state_.walls[w]);
  for (size_t t = 0; t < scenario_.tools.size(); ++t) advance(scenario_.tool_stages[t], state_.tools[t]);
}

// The gather of particles [begin, end): to the sums of the pairs and bonds
// of each particle's zone (pair_loop, bond_forces), the other ends of its
// cross pairs in pair order, then of its cross bonds in bond order (one run
// of slots per particle, derive_zones; fixed, so the sums do not depend on
// the thread count).
void Engine::gather_block(size_t begin, size_t end) {
  ParticleArrays& p = state_.particles;
  const uint32_t* __restrict start = cross_start_.data();
  const PairArrays::Force* __restrict far_end = cross_force_.data();  // the cross ends, j's in a row
  Vec3* __restrict force = p.force.data();
  Vec3* __restrict torque = p.torque.data();
  for (size_t k = begin; k < end; ++k) {
    Vec3 f = force[k], t = torque[k];
    for (uint32_t e = start[k]; e < start[k + 1]; ++e) {
      f -= far_end[e].on_i;
      t += far_end[e].torque_on_j;
    }
    force[k] = f;
    torque[k] = t;
  }
}

// Plane wall w on particles [begin, end): the same law as a sphere of
// infinite radius and mass, R* = r, m* = m; the wall's material moves along
// x at its surface velocity (a slipping roll over a nip element,
// process/nip.h; 0 for every other wall). Returns the sum of the forces on
// the particles.
template <class Evaluate>
Vec3 Engine::wall_block(size_t w, size_t begin, size_t end, Evaluate& evaluate_law, double& max_ratio) {
  ParticleArrays& p = state_.particles;
  const WallSpec& spec = scenario_.walls[w];
  WallState& wall = state_.walls[w];
  const double s = spec.normal_sign;
  const Vec3 normal{0.0, 0.0, -s};
  const Vec3 wall_velocity{spec.surface_velocity_x, 0.0, wall.velocity};
  Vec3 sum;
  for (size_t k = begin; k < end; ++k) {
    const size_t slot = k - wall.first;  // the window covers [begin, end) (finish_forces)
    const double r = p.radius[k];
    const double overlap = r - s * (p.position[k].z - wall.z);
    if (overlap <= 0.0) {
      if (wall.touching[slot]) wall.release(slot);
      continue;
    }
    const ContactKinematics c =
        surface_kinematics(normal, overlap, r, p.inv_mass[k], p.velocity[k], p.angular_velocity[k], wall_velocity, dt_);
    ContactHistory h = wall.history.get(slot);
    const ContactForce f = evaluate_law(c, model_.surface_cell(w, p.material[k]), h);
    wall.history.set(slot, h);
    p.force[k] += f.force_on_i;
    p.torque[k] += f.torque_on_i;
    wall.force_on_particle[slot] = f.force_on_i;
    wall.touching[slot] = 1;
    sum += f.force_on_i;
    max_ratio = std::max(max_ratio, overlap / r);
  }
  return sum;
}

// The punch and the roll (geometry/tools.h) on particles [begin, end):
// closest-point contacts, the tool's surface velocity at the contact point,
// R* = r (the tool is much larger than a particle; at the punch's rim this is
// an approximation). Returns the sum of the forces on the particles.
template <class Evaluate>
Vec3 Engine::tool_block(size_t t, size_t begin, size_t end, Evaluate& evaluate_law, double& max_ratio) {
  ParticleArrays& p = state_.particles;
  const ToolSpec& spec = scenario_.tools[t];
  WallState& motion = state_.tools[t];
  const ToolState tool = tool_state_at(spec, motion.z);
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  Vec3 sum;
  for (size_t k = begin; k < end; ++k) {
    const size_t slot = k - motion.first;  // the window covers [begin, end) (finish_forces)
    const Vec3& x = p.position[k];
    const double r = p.radius[k];
    double dx = 0.0;
    const ToolContact tc = tool_contact(spec, tool, x, r, p.image[k][0], lx, ly, &dx);
    if (tc.overlap <= 0.0) {
      if (motion.touching[slot]) motion.release(slot);
      continue;
    }
    const Vec3 surface_velocity = tool_surface_velocity(spec, tool, motion.velocity, tc, x, dx);
    const ContactKinematics c = surface_kinematics(tc.normal, tc.overlap, r, p.inv_mass[k], p.velocity[k],
                                                   p.angular_velocity[k], surface_velocity, dt_);
    ContactHistory h = motion.history.get(slot);
    const ContactForce f = evaluate_law(c, model_.surface_cell(scenario_.walls.size() + t, p.material[k]), h);
    motion.history.set(slot, h);
    p.force[k] += f.force_on_i;
    p.torque[k] += f.torque_on_i;
    motion.force_on_particle[slot] = f.force_on_i;
    motion.touching[slot] = 1;
    sum += f.force_on_i;
    max_ratio = std::max(max_ratio, tc.overlap / r);
  }
  return sum;
}

// The end of the force pass in one parallel loop over fixed blocks of
// particles: the gather, the walls and the tools, and (when `kick`) the
// second half kick and the finite check. Walls and tools sum their force per
// block and then over the blocks in order, so the totals do not depend on the
// thread count; per particle the order is gather, walls, tools as before.
// One parallel region instead of five: on two cores every region's fork and
// join is a synchronisation that a busy machine makes expensive.
void Engine::finish_forces(bool kick) {
  ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  const size_t n_walls = scenario_.walls.size(), n_tools = scenario_.tools.size();
  // Walls and tools (surface g: wall g, then tool g - n_walls) visit only the
  // particles that can reach them (NeighborList::z_range) and those of the
  // last step's range, which may hold a contact to release; after a rebuild
  // re-sorted the particles, those of the window, which holds every particle
  // with a contact (State::permute_particles). The window is widened to the
  // visit first (serially: it may allocate). A tool is reached from above
  // its lowest point only: the punch's face, the roll's gap (geometry/tools.h).
  const double reach = neighbors_.largest_radius();
  std::vector<std::array<uint64_t, 2>>& last_range = state_.continuation.surface_range;
  std::vector<uint8_t>& last_valid = state_.continuation.surface_range_valid;
  for (size_t g = 0; g < n_walls + n_tools; ++g) {
    WallState& surface = g < n_walls ? state_.walls[g] : state_.tools[g - n_walls];
    std::array<size_t, 2> range;
    if (g < n_walls) {
      range = scenario_.walls[g].normal_sign > 0 ? neighbors_.z_range(-INFINITY, surface.z, reach)
                                                 : neighbors_.z_range(surface.z, INFINITY, reach);
    } else {
      const ToolSpec& spec = scenario_.tools[g - n_walls];
      range = neighbors_.z_range(spec.kind == ToolSpec::Kind::roll ? spec.z : surface.z, INFINITY, reach);
    }
    const std::array<size_t, 2> held =
        last_valid[g] ? last_range[g] : std::array<size_t, 2>{surface.first, surface.first + surface.slot_count()};
    surface_visit_[g] =
        held[0] < held[1] ? std::array<size_t, 2>{std::min(range[0], held[0]), std::max(range[1], held[1])} : range;
    surface.cover(surface_visit_[g][0], surface_visit_[g][1]);
    last_range[g] = range;
    last_valid[g] = 1;
  }
  block_forces_.assign((n_walls + n_tools) * ((n + kBlock - 1) / kBlock), Vec3{});
  // Where one law serves every pair, its kernel inline in the surfaces' loop
  // (as the pair pass does); otherwise the cell's law looked up per contact.
  if (model_.single_law()) {
    Model::visit_law(model_.first_law(), [&]<class Law>() {
      const typename Law::Params* table = model_.surface_table<Law>();
      surfaces_and_kick(kick, [table](const ContactKinematics& c, size_t cell, ContactHistory& h) {
        return Law::template General<true>::evaluate(c, table[cell], h);
      });
    });
  } else {
    surfaces_and_kick(kick, [this](const ContactKinematics& c, size_t cell, ContactHistory& h) {
      return model_.evaluate_surface<true>(c, cell, h);
    });
  }
}

template <class Evaluate>
void Engine::surfaces_and_kick(bool kick, Evaluate&& law) {
  ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  const size_t n_walls = scenario_.walls.size(), n_tools = scenario_.tools.size();
  const size_t blocks = (n + kBlock - 1) / kBlock;
  const double h = 0.5 * dt_;
  const Vec3 h_gravity = h * scenario_.gravity;
  const bool gravity = scenario_.gravity.x != 0.0 || scenario_.gravity.y != 0.0 || scenario_.gravity.z != 0.0;
  double max_ratio = 0.0;
  bool finite = true;
  reset_blocks();
#pragma omp parallel if (n >= kParallelMinimum) reduction(max : max_ratio) reduction(&& : finite)
  {
    ChunkQueue::Cursor cursor(omp_get_thread_num());
    for (size_t b; chunk_queue_.take(cursor, b);) {
      const size_t begin = b * kBlock, end = std::min(n, begin + kBlock);
      gather_block(begin, end);
      for (size_t g = 0; g < n_walls + n_tools; ++g) {  // walls, then tools
        const size_t lo = std::max(begin, surface_visit_[g][0]), hi = std::min(end, surface_visit_[g][1]);
        if (lo >= hi) continue;
        block_forces_[g * blocks + b] =
            g < n_walls ? wall_block(g, lo, hi, law, max_ratio) : tool_block(g - n_walls, lo, hi, law, max_ratio);
      }
      if (!kick) continue;
      for (size_t k = begin; k < end; ++k) {
        half_kick(p, k, h, h_gravity, gravity);
        finite = finite && finite_motion(p, k);
      }
    }
  }
  max_overlap_ratio_ = max_ratio;
  state_finite_ = finite;
  for (size_t g = 0; g < n_walls + n_tools; ++g) {
    Vec3 total;
    for (size_t b = 0; b < blocks; ++b) total += block_forces_[g * blocks + b];
    (g < n_walls ? state_.walls[g] : state_.tools[g - n_walls]).force = -total;
  }
}

}  // namespace caldem
