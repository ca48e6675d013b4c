// Oblique impact of a sphere on a wall against rigid-body impact with Coulomb
// friction (e.g. Brach 1991; Wu, Thornton and Li 2003). With normal approach
// speed v_n, tangential speed v_t, no initial spin, I = 2/5 m R^2:
//   sliding throughout (v_t > 7/2 mu (1 + e) v_n):
//     v_t' = v_t - mu (1 + e) v_n,   omega' R = 5/2 mu (1 + e) v_n;
//   sticking (v_t < 7/2 mu (1 + e) v_n): the contact point ends at rest,
//     v_t' = omega' R = 5/7 v_t.
// In every regime the angular momentum about the contact point is conserved:
//   v_t' + 2/5 omega' R = v_t.
#include <gtest/gtest.h>

#include <cmath>

#include "core/engine/engine.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

constexpr double kR = 5e-6;

struct Rebound {
  double v_t, v_n, spin_R;
};

Rebound impact(double e, double mu, double v_t, double v_n) {
  Scenario s = test::bare(e, mu);
  s.walls = {test::floor_wall()};
  s.particles = {test::sphere({200e-6, 200e-6, kR + 0.02e-6}, kR, {v_t, 0, -v_n})};
  Engine engine(s);
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    engine.step();
    const double gap = engine.state().particles.position[0].z - kR;
    if (gap < 0) touched = true;
    else if (touched) break;
  }
  const ParticleArrays& p = engine.state().particles;
  return {p.velocity[0].x, p.velocity[0].z, p.angular_velocity[0].y * kR};
}

TEST(ObliqueImpact, SlidingReboundMatchesCoulombImpulse) {
  const double e = 0.5, mu = 0.3, v_n = 0.1, v_t = 0.5;
  ASSERT_GT(v_t, 3.5 * mu * (1 + e) * v_n);
  const Rebound r = impact(e, mu, v_t, v_n);
  const double dv = mu * (1 + e) * v_n;
  EXPECT_NEAR(r.v_n / v_n, e, 0.02 * e);
  EXPECT_NEAR((v_t - r.v_t) / dv, 1.0, 0.02);
  EXPECT_NEAR(r.spin_R / (2.5 * dv), 1.0, 0.02);
}

TEST(ObliqueImpact, StickingReboundEndsNearRolling) {
  const double e = 0.5, mu = 0.5, v_n = 0.1, v_t = 0.02;
  ASSERT_LT(v_t, 3.5 * mu * (1 + e) * v_n);
  const Rebound r = impact(e, mu, v_t, v_n);
  // Conserved exactly up to the contact arm R - delta/2 instead of R (delta/R ~ 1e-3).
  EXPECT_NEAR((r.v_t + 0.4 * r.spin_R) / v_t, 1.0, 0.005);
  // Rigid-body sticking ends rolling at 5/7 v_t. The Mindlin spring is
  // compliant: it stores tangential energy and returns part of it (Maw, Barber
  // and Fawcett 1976), so the sphere leaves with a small residual slip. With
  // the dashpot of ge2022 eq. 14 at e = 0.5 this was measured at 0.723 v_t
  // (slip 3% of v_t); the bounds below are those of the compliance effect, and
  // far from the sliding answer (v_t' < 0 here).
  EXPECT_NEAR(r.v_t / v_t, 5.0 / 7.0, 0.02);
  EXPECT_NEAR(r.spin_R / v_t, 5.0 / 7.0, 0.03);
  EXPECT_LT(std::abs(r.v_t - r.spin_R) / v_t, 0.05);
}

}  // namespace
}  // namespace caldem
