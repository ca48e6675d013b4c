// Pendular-ring binder between pairs of particles on a voxel grid, the
// level-set construction of Trembacki et al. used by ge2022 eq. 39:
//   psi_binder = min over pairs of (psi_i + O)(psi_j + O) - S,
// psi_i the distance outside particle i; a pore voxel becomes binder where
// psi_binder < 0. The shape offset O makes the ring concave (ge2022: 30 um),
// the size S sets its amount; ge2022 tunes S to reach the porosity of eq. 40.
// A ring can only reach pore voxels within S/O - O of both particles.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/analysis/tortuosity.h"

namespace caldem {

using ParticlePairs = std::vector<std::pair<uint32_t, uint32_t>>;

struct PendularRings {
  double shape_offset = 30e-6;  // O, m
  double size = 0.0;            // S, m^2
};

// Marks the binder voxels of eq. 39 around the given pairs; returns how many.
int64_t add_pendular_rings(VoxelGrid& grid, const std::vector<ParticleInit>& spheres, double box_x, double box_y,
                           const ParticlePairs& pairs, const PendularRings& rings);

// The size S for which the rings fill `binder_fraction` of the grid volume,
// from the level-set values of the pore voxels (a quantile; no iteration).
// `reach` bounds how far from the particles the rings may grow, m.
double pendular_ring_size_for(const VoxelGrid& grid, const std::vector<ParticleInit>& spheres, double box_x,
                              double box_y, const ParticlePairs& pairs, double shape_offset, double binder_fraction,
                              double reach);

// Porosity left beside the particles and their carbon-binder domain, ge2022
// eq. 40: eps = 1 - phi - phi x / (100 - 2x) (rho_par / rho_cb + rho_par / rho_pvdf),
// x the carbon black and PVDF mass percentage each.
double porosity_with_binder(double particle_fraction, double mass_percent, double rho_particle, double rho_carbon,
                            double rho_pvdf);

}  // namespace caldem
