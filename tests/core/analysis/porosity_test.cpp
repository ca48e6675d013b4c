#include "core/analysis/porosity.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/generate/random_insertion.h"

namespace caldem {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double um = 1e-6;

ParticleInit ball(double x, double y, double z, double r) {
  ParticleInit p;
  p.position = {x, y, z};
  p.radius = r;
  return p;
}

// Union volume of two spheres of radius r at distance d: 2 V - lens.
double pair_union(double r, double d) {
  const double lens = pi * (4.0 * r + d) * (2.0 * r - d) * (2.0 * r - d) / 12.0;
  return 2.0 * 4.0 / 3.0 * pi * r * r * r - lens;
}

TEST(Porosity, SingleSphereByEveryMethod) {
  const Slab slab{50 * um, 50 * um, 0.0, 50 * um};
  const std::vector<ParticleInit> s = {ball(25 * um, 25 * um, 25 * um, 10 * um)};
  const double expected = 1.0 - 4.0 / 3.0 * pi * 1e-15 / slab.volume();
  EXPECT_NEAR(porosity_exact(s, slab).porosity, expected, 1e-12);
  // Grid error of a sphere of 20 lattice spacings: well below 1e-3 in porosity.
  EXPECT_NEAR(porosity_grid(s, slab, 0.5 * um).porosity, expected, 1e-3);
  const SampledPorosity mc = porosity_monte_carlo(s, slab, 400000, 7);
  EXPECT_NEAR(mc.porosity, expected, 4.0 * mc.standard_error);
}

TEST(Porosity, SphereAcrossThePeriodicEdgeCountsOnce) {
  const Slab slab{50 * um, 50 * um, 0.0, 50 * um};
  const std::vector<ParticleInit> centred = {ball(25 * um, 25 * um, 25 * um, 10 * um)};
  const std::vector<ParticleInit> edge = {ball(2 * um, 49 * um, 25 * um, 10 * um)};
  EXPECT_NEAR(porosity_exact(edge, slab).porosity, porosity_exact(centred, slab).porosity, 1e-12);
  EXPECT_NEAR(porosity_grid(edge, slab, 0.5 * um).porosity, porosity_grid(centred, slab, 0.5 * um).porosity, 2e-4);
}

TEST(Porosity, SimpleCubicLatticeIsOneMinusPiOverSix) {
  std::vector<ParticleInit> s;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) s.push_back(ball((10 * i + 5) * um, (10 * j + 5) * um, (10 * k + 5) * um, 5 * um));
  const Slab slab{40 * um, 40 * um, 0.0, 40 * um};
  const double expected = 1.0 - pi / 6.0;
  EXPECT_NEAR(porosity_exact(s, slab).porosity, expected, 1e-12);
  EXPECT_NEAR(porosity_grid(s, slab, 0.25 * um).porosity, expected, 2e-3);
  const SampledPorosity mc = porosity_monte_carlo(s, slab, 400000, 3);
  EXPECT_NEAR(mc.porosity, expected, 4.0 * mc.standard_error);
  // Half-way slices cut every sphere layer in two equal caps.
  const std::vector<PorositySlice> profile = porosity_profile(s, slab, 8, 0.25 * um, 80000, 5);
  for (const PorositySlice& p : profile) EXPECT_NEAR(p.exact, expected, 1e-12);
}

TEST(Porosity, OverlappingPairIsCountedOnce) {
  const double r = 5 * um, d = 6 * um;
  const std::vector<ParticleInit> s = {ball(20 * um, 20 * um, 20 * um, r), ball(20 * um + d, 20 * um, 20 * um, r)};
  const Slab slab{40 * um, 40 * um, 0.0, 40 * um};
  const double expected = 1.0 - pair_union(r, d) / slab.volume();
  const ExactPorosity exact = porosity_exact(s, slab);
  EXPECT_NEAR(exact.porosity, expected, 1e-8);
  EXPECT_EQ(exact.triple_bound, 0.0);
  EXPECT_NEAR(porosity_grid(s, slab, 0.25 * um).porosity, expected, 1e-3);
  const SampledPorosity mc = porosity_monte_carlo(s, slab, 400000, 11);
  EXPECT_NEAR(mc.porosity, expected, 4.0 * mc.standard_error);
}

TEST(Porosity, TiltedOverlapSplitBySlicesSumsToTheWhole) {
  const double r = 5 * um;
  const std::vector<ParticleInit> s = {ball(20 * um, 20 * um, 18 * um, r), ball(23 * um, 21 * um, 23 * um, r)};
  const Slab slab{40 * um, 40 * um, 0.0, 40 * um};
  const double whole = 1.0 - pair_union(r, std::sqrt(9.0 + 1.0 + 25.0) * um) / slab.volume();
  EXPECT_NEAR(porosity_exact(s, slab).porosity, whole, 1e-7);
  double solid = 0.0;
  for (const PorositySlice& p : porosity_profile(s, slab, 5, 0.5 * um, 1000, 1)) solid += (1.0 - p.exact) / 5.0;
  EXPECT_NEAR(1.0 - solid, whole, 1e-7);
}

TEST(Porosity, TripleOverlapIsBounded) {
  const double r = 5 * um;
  const std::vector<ParticleInit> s = {ball(20 * um, 20 * um, 20 * um, r), ball(26 * um, 20 * um, 20 * um, r),
                                       ball(23 * um, 25 * um, 20 * um, r)};
  const Slab slab{40 * um, 40 * um, 0.0, 40 * um};
  const ExactPorosity exact = porosity_exact(s, slab);
  const SampledPorosity fine = porosity_grid(s, slab, 0.1 * um);
  EXPECT_GT(exact.triple_bound, 0.0);
  EXPECT_LE(std::abs(fine.porosity - exact.porosity), exact.triple_bound + 2e-4);
}

TEST(Porosity, ThreeMethodsAgreeOnAPackingMadeWithTheSameSeed) {
  // A loose random packing placed with seed 11 (as a generated electrode is
  // placed with the scenario's seed) and measured with seed 11, as `caldem
  // analyze` measures a run of that scenario: 2000 spheres against 20000
  // random points. The points must not follow the stream that placed the
  // spheres, or a tenth of them sit at sphere centres. Monte Carlo within four
  // standard errors of the exact value, whole and per slice; the grid (0.25 um,
  // an eighth of the radius) within 2e-3.
  std::vector<ParticleInit> spheres(2000);
  for (ParticleInit& p : spheres) p.radius = 2 * um;
  const Slab slab{80 * um, 80 * um, 0.0, 60 * um};
  const uint64_t seed = 11;
  spheres = place_spheres(spheres, slab.z_min, slab.z_max, 0.1 * um, 2000, slab.box_x, slab.box_y, seed);
  const int slices = 5;
  const int64_t points = 20000;
  const PorosityReport r = measure_porosity(spheres, slab, slices, 0.25 * um, points, seed);
  EXPECT_NEAR(r.monte_carlo.porosity, r.exact.porosity, 4.0 * r.monte_carlo.standard_error);
  EXPECT_NEAR(r.grid.porosity, r.exact.porosity, 2e-3);
  for (const PorositySlice& p : r.profile) {
    const double se = std::sqrt(p.exact * (1.0 - p.exact) / (points / slices));
    EXPECT_NEAR(p.monte_carlo, p.exact, 4.0 * se) << "slice from " << p.z_min;
    EXPECT_NEAR(p.grid, p.exact, 2e-3) << "slice from " << p.z_min;
  }
  const SampledPorosity mc = porosity_monte_carlo(spheres, slab, points, seed);
  EXPECT_NEAR(mc.porosity, r.exact.porosity, 4.0 * mc.standard_error);
}

}  // namespace
}  // namespace caldem
