// The mutable state of a run, as structure-of-arrays in SI units.
//
// Particles are kept sorted by neighbour cell (re-sorted at each neighbour
// rebuild), so `index` is not stable over a run: `id` is. Contacts are stored
// per pair of particles in the Verlet list, oriented so that id(i) < id(j),
// with the periodic image of j relative to i; their history (the tangential
// spring) is carried across rebuilds, re-sorting and periodic wrapping by the
// key (id_i, id_j, unwrapped image shift) (see neighbor_list.h).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/contact/hertz_mindlin.h"
#include "core/math/vec3.h"

namespace caldem {

struct ParticleArrays {
  std::vector<uint32_t> id;
  std::vector<uint16_t> material;
  std::vector<double> radius, inv_mass, inv_inertia;
  std::vector<Vec3> position;          // wrapped into the periodic cell at rebuilds
  std::vector<std::array<int32_t, 2>> image;  // periodic image counts in x and y
  std::vector<Vec3> velocity, angular_velocity;
  std::vector<Vec3> force, torque;
  std::vector<Vec3> start_position;    // unwrapped position at t = 0, for displacements

  size_t size() const { return id.size(); }
  void resize(size_t n);
  // Reorders every array: new[k] = old[order[k]]. Reuses scratch buffers, so
  // after the first call it does not allocate.
  void permute(const std::vector<uint32_t>& order);
  Vec3 unwrapped_position(size_t i, double box_x, double box_y) const {
    return {position[i].x + image[i][0] * box_x, position[i].y + image[i][1] * box_y, position[i].z};
  }

 private:
  std::vector<uint32_t> scratch_u32_;
  std::vector<uint16_t> scratch_u16_;
  std::vector<double> scratch_double_;
  std::vector<Vec3> scratch_vec3_;
  std::vector<std::array<int32_t, 2>> scratch_image_;
};

// The Verlet pair list with per-contact history and per-pair results.
struct PairArrays {
  std::vector<uint32_t> i, j;            // particle indices, id[i] < id[j]
  std::vector<std::array<int8_t, 2>> shift;  // image of j relative to i, in box lengths
  std::vector<HertzMindlinHistory> history;
  // Results of the last force evaluation, gathered per particle afterwards.
  std::vector<Vec3> force_on_i, torque_on_i, torque_on_j;
  std::vector<double> overlap, normal_force;

  size_t size() const { return i.size(); }
  void resize(size_t n);
};

struct WallState {
  double z = 0.0;
  double velocity = 0.0;
  size_t stage = 0;
  int64_t stage_start_step = 0;
  double stage_start_time = 0.0;
  Vec3 force;  // force of the particles on the wall, N
  std::vector<HertzMindlinHistory> history;  // one per particle (by index)
  std::vector<Vec3> force_on_particle;       // per particle, for the deterministic sum
};

struct State {
  ParticleArrays particles;
  PairArrays pairs;
  std::vector<WallState> walls;
  double time = 0.0;
  int64_t step = 0;

  // Reorders the particles and everything stored per particle (wall history).
  void permute_particles(const std::vector<uint32_t>& order);

 private:
  std::vector<HertzMindlinHistory> scratch_history_;
};

}  // namespace caldem
