#include "core/analysis/thickness.h"

#include <gtest/gtest.h>

#include "core/analysis/coordination.h"

namespace caldem {
namespace {

constexpr double um = 1e-6;

ParticleInit ball(double x, double y, double z, double r, int material = 0) {
  ParticleInit p;
  p.position = {x, y, z};
  p.radius = r;
  p.material = material;
  return p;
}

// A flat layer of 4 um spheres topped at 20 um, 10 per bucket row.
std::vector<ParticleInit> flat_layer() {
  std::vector<ParticleInit> s;
  for (int i = 0; i < 25; ++i)
    for (int j = 0; j < 25; ++j) s.push_back(ball((4 * i + 2) * um, (4 * j + 2) * um, 18 * um, 2 * um));
  return s;
}

TEST(Thickness, MaxTopIsHighestSurface) {
  std::vector<ParticleInit> s = flat_layer();
  s.push_back(ball(50 * um, 50 * um, 40 * um, 3 * um));
  EXPECT_DOUBLE_EQ(thickness_max_top(s), 43 * um);
}

TEST(Thickness, BucketsIgnoreParticlesAboveTheSurface) {
  std::vector<ParticleInit> s = flat_layer();
  for (int k = 0; k < 5; ++k) s.push_back(ball((20 * k + 10) * um, 50 * um, 40 * um, 3 * um));
  s.push_back(ball(30 * um, 20 * um, 30 * um, 2 * um));
  const BucketThickness t = thickness_buckets(s, 100 * um, 5, -1);
  EXPECT_NEAR(t.thickness, 20 * um, 1e-12);
  ASSERT_EQ(t.per_bucket.size(), 5u);
}

TEST(Thickness, BinderHeightUnlessFarAboveTheActiveMaterial) {
  std::vector<ParticleInit> s = flat_layer();
  for (int k = 0; k < 60; ++k) s.push_back(ball((k % 20 * 5 + 2) * um, (k / 20 * 30 + 5) * um, 19 * um, 1.7 * um, 1));
  // Binder tops at 20.7 um, below 1.2 x 20 um: the binder height is taken.
  EXPECT_NEAR(thickness_buckets(s, 100 * um, 5, 1).thickness, 20.7 * um, 1e-12);
  for (ParticleInit& p : s)
    if (p.material == 1) p.position.z = 40 * um;
  EXPECT_NEAR(thickness_buckets(s, 100 * um, 5, 1).thickness, 20 * um, 1e-12);
}

TEST(Coordination, TouchingLatticeHasFourNeighboursInALayer) {
  std::vector<ParticleInit> s = flat_layer();
  for (ParticleInit& p : s) p.radius = 1.98 * um;
  // Centres 4 um apart, radii 1.98 um: a 1% gap, counted only with a 2% margin.
  EXPECT_EQ(coordination_number(s, 100 * um, 100 * um, 1.0).contacts, 0);
  const Coordination c = coordination_number(s, 100 * um, 100 * um, 1.02);
  EXPECT_DOUBLE_EQ(c.mean, 4.0);
  EXPECT_EQ(c.rattlers, 0);
}

}  // namespace
}  // namespace caldem
