// A pair in contact across the periodic boundary keeps its contact and its
// tangential history: the same collision, once far from the boundary at rest
// and once riding across the boundary at a high common speed (so that the
// neighbour list is rebuilt and the particles are wrapped during the contact),
// must give the same relative motion (Galilean invariance).
#include <gtest/gtest.h>

#include "core/engine/engine.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

constexpr double kR = 5e-6, kBox = 60e-6;

struct Outcome {
  Vec3 relative_velocity, spin_a, spin_b;
  int64_t rebuilds = 0;
  int32_t images = 0;
};

Outcome collide(double x_centre, double drift) {
  Scenario s = test::bare(0.5, 0.5, kBox);
  s.time_step.rayleigh_fraction = 0.1;
  // An oblique approach: normal along x, sliding along y and z builds the spring.
  s.particles = {test::sphere({x_centre - 5.002e-6, 30e-6, 30e-6}, kR, {drift + 0.05, 0.01, 0.004}),
                 test::sphere({x_centre + 5.002e-6, 30e-6, 30e-6}, kR, {drift - 0.05, -0.01, 0.0})};
  Engine engine(s);
  for (int k = 0; k < 150; ++k) engine.step();  // the contact lasts ~60 steps
  const ParticleArrays& p = engine.state().particles;
  const size_t a = p.id[0] == 0 ? 0 : 1, b = 1 - a;
  Outcome o;
  o.relative_velocity = p.velocity[b] - p.velocity[a];
  o.spin_a = p.angular_velocity[a];
  o.spin_b = p.angular_velocity[b];
  o.rebuilds = engine.neighbor_rebuilds();
  o.images = std::abs(p.image[a][0]) + std::abs(p.image[b][0]);
  return o;
}

TEST(PeriodicContact, HistorySurvivesWrappingAndRebuilds) {
  const Outcome still = collide(30e-6, 0.0);
  // 20 m/s for 150 steps of ~6.5e-10 s: about 2 um, across x = 0 where the pair starts.
  const Outcome moving = collide(1e-6, -20.0);
  ASSERT_GT(moving.rebuilds, 2);
  ASSERT_GT(moving.images, 0);
  // The tangential force reached its limit at some point, so a lost history shows.
  ASSERT_GT(norm(still.spin_a), 1e3);
  const double scale = norm(still.relative_velocity);
  EXPECT_NEAR(norm(moving.relative_velocity - still.relative_velocity) / scale, 0.0, 1e-6);
  EXPECT_NEAR(norm(moving.spin_a - still.spin_a) / norm(still.spin_a), 0.0, 1e-6);
  EXPECT_NEAR(norm(moving.spin_b - still.spin_b) / norm(still.spin_b), 0.0, 1e-6);
}

}  // namespace
}  // namespace caldem
