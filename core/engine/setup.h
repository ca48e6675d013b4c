// What setting up a bed from a scenario computes, as free functions: the
// engine (Engine::set_up) and the decomposed run (core/parallel/), which must
// start from the same bits, both call them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/engine/model.h"
#include "core/model/scenario.h"
#include "core/model/state.h"

namespace caldem {

// The materials the scenario's particles use (1 each, by material index).
// Throws SetUpError for no particles or a particle of a material the
// scenario does not have.
std::vector<uint8_t> materials_used(const Scenario& scenario);

// Particle k of p from the scenario's particle `init`, with id `id`: in
// image (0, 0), a solid sphere of its material's density.
void place_particle(ParticleArrays& p, size_t k, uint32_t id, const ParticleInit& init, const Material& material);

// Particle k's radius, inverse mass and inverse moment of inertia as a
// solid sphere of radius r and the given density.
void set_solid_sphere(ParticleArrays& p, size_t k, double r, double density);

// Bond k of the scenario as it starts: its ends by id (a < b), load-free at
// the separation across the nearest periodic image. Throws SetUpError for a
// bond of particles that do not exist, that are the same or more than 100
// periodic cells apart, or whose materials' contact entry has no bond law.
struct BondStart {
  uint32_t a, b;
  std::array<int8_t, 2> image_shift;
  uint16_t law;
  double radius, rest_length;
};
BondStart bond_start(const Scenario& scenario, const Model& model, size_t k);

// The neighbour list's skin: the scenario's, or a quarter of the smallest
// particle diameter.
double neighbor_skin(const Scenario& scenario);

// The steps of the scenario's run section at time step dt.
int64_t run_steps(const Scenario& scenario, double dt);

}  // namespace caldem
