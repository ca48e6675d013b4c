// Porosity of a sphere packing in a slab z_min..z_max of the periodic x-y box,
// by three methods, whole and in horizontal slices (a profile over z):
//  - exact: sphere-slab volumes in closed form, minus the lens of every pair of
//    overlapping spheres (counted once). Exact as long as no point lies in three
//    spheres; the neglected triple-overlap volume (at most the smallest lens of
//    each mutually overlapping triple) is reported as `triple_bound`.
//  - grid (ge2022 eq. 29): eps = 1 - N_grid,particle / N_grid,total on a
//    simple cubic lattice of points.
//  - Monte Carlo (ge2022 eq. 30): the same ratio on uniform random points,
//    with its binomial standard error. The points come from a stream of their
//    own for the seed, not mt19937_64(seed), which places random packings.
#pragma once

#include <cstdint>
#include <vector>

#include "core/model/particle_init.h"

namespace caldem {

struct Slab {
  double box_x = 0.0, box_y = 0.0;
  double z_min = 0.0, z_max = 0.0;
  double volume() const { return box_x * box_y * (z_max - z_min); }
};

struct ExactPorosity {
  double porosity = 0.0;
  double lens_volume = 0.0;   // overlap volume removed, m3
  double triple_bound = 0.0;  // upper bound of the porosity error from triple overlaps
};

ExactPorosity porosity_exact(const std::vector<ParticleInit>& spheres, const Slab& slab);

struct SampledPorosity {
  double porosity = 0.0;
  int64_t points = 0;
  double spacing = 0.0;         // grid: lattice spacing, m
  double standard_error = 0.0;  // Monte Carlo: sqrt(eps (1 - eps) / N)
};

// Lattice points at the centres of cubes of edge close to `spacing` that tile the slab.
SampledPorosity porosity_grid(const std::vector<ParticleInit>& spheres, const Slab& slab, double spacing);
SampledPorosity porosity_monte_carlo(const std::vector<ParticleInit>& spheres, const Slab& slab, int64_t points,
                                     uint64_t seed);

struct PorositySlice {
  double z_min = 0.0, z_max = 0.0;
  double exact = 0.0, grid = 0.0, monte_carlo = 0.0;
};

// The slab cut into `slices` equal horizontal slices, each measured by the
// three methods. One lattice and one set of random points serve all slices: a
// lattice layer or a point counts in the slice holding its height.
std::vector<PorositySlice> porosity_profile(const std::vector<ParticleInit>& spheres, const Slab& slab, int slices,
                                            double grid_spacing, int64_t monte_carlo_points, uint64_t seed);

// Everything at once (the whole slab and its profile), sharing the lattice,
// the random points and the overlap pairs.
struct PorosityReport {
  ExactPorosity exact;
  SampledPorosity grid, monte_carlo;
  std::vector<PorositySlice> profile;
};
PorosityReport measure_porosity(const std::vector<ParticleInit>& spheres, const Slab& slab, int slices,
                                double grid_spacing, int64_t monte_carlo_points, uint64_t seed);

}  // namespace caldem
