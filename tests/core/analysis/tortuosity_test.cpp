// Tortuosity factor (ge2022 §2.4.2): straight channels have tau = 1 along
// them and no path across; a symmetric lattice is isotropic; the solve
// converges on refinement; pendular-ring binder (eqs. 39-40) adds where the
// particles meet and lowers the conducting fraction.
#include <gtest/gtest.h>

#include <cmath>

#include "core/analysis/binder_phase.h"
#include "core/analysis/tortuosity.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

VoxelGrid solid_block(int nx, int ny, int nz) {
  VoxelGrid g;
  g.nx = nx;
  g.ny = ny;
  g.nz = nz;
  g.voxel = g.hx = g.hy = g.hz = 1e-6;
  g.phase.assign(static_cast<size_t>(nx) * ny * nz, static_cast<uint8_t>(VoxelPhase::solid));
  return g;
}

TEST(Tortuosity, StraightChannelsHaveTauOneAlongThem) {
  VoxelGrid g = solid_block(20, 12, 10);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      if ((j % 4 == 1 || j % 4 == 2) && k % 3 == 1)
        for (int i = 0; i < g.nx; ++i) g.phase[g.index(i, j, k)] = static_cast<uint8_t>(VoxelPhase::pore);
  for (bool periodic : {true, false}) {
    TortuosityOptions o;
    o.periodic_xy = periodic;
    const Tortuosity x = tortuosity_factor(g, 0, o);
    EXPECT_NEAR(x.tau, 1.0, 1e-6) << "periodic " << periodic;
    EXPECT_NEAR(x.porosity, 2.0 / 4.0 * 3.0 / 10.0, 1e-12);
    EXPECT_NEAR(x.connected_fraction, 1.0, 1e-12);
    EXPECT_LT(x.flux_mismatch, 1e-6);
    EXPECT_TRUE(std::isinf(tortuosity_factor(g, 1, o).tau));
    EXPECT_TRUE(std::isinf(tortuosity_factor(g, 2, o).tau));
  }
}

TEST(Tortuosity, OpenBoxAndPreconditionersAgree) {
  VoxelGrid g = solid_block(8, 9, 10);
  std::fill(g.phase.begin(), g.phase.end(), static_cast<uint8_t>(VoxelPhase::pore));
  TortuosityOptions o;
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(tortuosity_factor(g, axis, o).tau, 1.0, 1e-6);
  // A staggered wall: the path must bend, tau > 1, the same with either preconditioner.
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < 7; ++j) g.phase[g.index(4, j, k)] = static_cast<uint8_t>(VoxelPhase::solid);
  o.periodic_xy = false;
  o.tolerance = 1e-10;
  const double jacobi = tortuosity_factor(g, 0, o).tau;
  o.incomplete_cholesky = true;
  EXPECT_NEAR(tortuosity_factor(g, 0, o).tau, jacobi, 1e-6 * jacobi);
  EXPECT_GT(jacobi, 1.5);
}

// Body-centred cubic lattice of spheres (overlapping slightly) in a periodic
// unit cell, voxelised at h = a/12, a/24, a/48: tau is the same along x and y
// by symmetry, and the change between refinements shrinks.
std::vector<ParticleInit> bcc_cell(double a, int cells_z) {
  std::vector<ParticleInit> s;
  const double r = 0.45 * a;
  for (int k = 0; k < cells_z; ++k) {
    for (int dx : {0, 1})
      for (int dy : {0, 1})
        for (int dz : {0, 1}) s.push_back(test::sphere({dx * a, dy * a, (k + dz) * a}, r));
    s.push_back(test::sphere({0.5 * a, 0.5 * a, (k + 0.5) * a}, r));
  }
  return s;
}

TEST(Tortuosity, LatticeConvergesOnRefinementAndIsIsotropic) {
  const double a = 10e-6;
  const std::vector<ParticleInit> s = bcc_cell(a, 1);
  double previous = 0.0, previous_change = INFINITY;
  for (int n : {12, 24, 48}) {
    const VoxelGrid g = voxelise(s, a, a, 0.0, a, a / n);
    const Tortuosity x = tortuosity_factor(g, 0), y = tortuosity_factor(g, 1);
    EXPECT_NEAR(x.tau, y.tau, 1e-6 * x.tau);
    EXPECT_GT(x.tau, 1.0);
    if (previous > 0.0) {
      const double change = std::abs(x.tau - previous);
      EXPECT_LT(change, previous_change);
      previous_change = change;
    }
    RecordProperty("tau_x_n" + std::to_string(n), std::to_string(x.tau));
    previous = x.tau;
  }
}

TEST(Voxelise, ExplicitBinderParticlesAreTheirOwnPhase) {
  std::vector<ParticleInit> s = {test::sphere({5e-6, 5e-6, 5e-6}, 3e-6), test::sphere({5e-6, 5e-6, 5e-6}, 4e-6)};
  s[1].material = 1;
  const VoxelGrid g = voxelise(s, 10e-6, 10e-6, 0.0, 10e-6, 0.25e-6, {1, 0});
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(g.fraction(VoxelPhase::solid), 4.0 / 3.0 * pi * 27.0 / 1000.0, 2e-3);
  EXPECT_NEAR(g.fraction(VoxelPhase::binder), 4.0 / 3.0 * pi * (64.0 - 27.0) / 1000.0, 3e-3);
  TortuosityOptions o;
  o.binder_is_pore = false;
  EXPECT_NEAR(tortuosity_factor(g, 2, o).porosity, g.fraction(VoxelPhase::pore), 1e-12);
}

TEST(BinderPhase, PorosityOfEquation40MatchesGe2022Table2) {
  // NMC 4.7, carbon black 2, PVDF 1.78 g/cm3, 5 wt% each (ge2022 §3.3).
  EXPECT_NEAR(porosity_with_binder(0.372, 5.0, 4.7, 2.0, 1.78), 0.525, 1e-3);
  EXPECT_NEAR(porosity_with_binder(0.583, 5.0, 4.7, 2.0, 1.78), 0.255, 1e-3);
}

TEST(BinderPhase, PendularRingsFillTheNeckAndReachTheCalibratedAmount) {
  const double r = 5e-6;
  const std::vector<ParticleInit> s = {test::sphere({6e-6, 10e-6, 10e-6}, r), test::sphere({6e-6 + 2 * r, 10e-6, 10e-6}, r)};
  const VoxelGrid bare = voxelise(s, 24e-6, 20e-6, 0.0, 20e-6, 0.25e-6);
  const ParticlePairs pairs = {{0, 1}};
  const double o = 30e-6;
  VoxelGrid small = bare, large = bare;
  const int64_t a = add_pendular_rings(small, s, 24e-6, 20e-6, pairs, {o, o * o * 1.02});
  const int64_t b = add_pendular_rings(large, s, 24e-6, 20e-6, pairs, {o, o * o * 1.08});
  EXPECT_GT(a, 0);
  EXPECT_GT(b, a);
  // The ring sits at the neck (x = 11 um), not at the far poles.
  EXPECT_EQ(large.phase[large.index(static_cast<int>(11e-6 / large.hx), static_cast<int>(12.2e-6 / large.hy),
                                    static_cast<int>(10e-6 / large.hz))],
            static_cast<uint8_t>(VoxelPhase::binder));
  EXPECT_EQ(large.phase[large.index(static_cast<int>(0.6e-6 / large.hx), static_cast<int>(10e-6 / large.hy),
                                    static_cast<int>(10e-6 / large.hz))],
            static_cast<uint8_t>(VoxelPhase::pore));
  const double target = 0.01;
  const double size = pendular_ring_size_for(bare, s, 24e-6, 20e-6, pairs, o, target, 4e-6);
  VoxelGrid calibrated = bare;
  add_pendular_rings(calibrated, s, 24e-6, 20e-6, pairs, {o, size});
  EXPECT_NEAR(calibrated.fraction(VoxelPhase::binder), target, 2e-4);
}

}  // namespace
}  // namespace caldem
