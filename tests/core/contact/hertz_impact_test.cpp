// Head-on Hertz impacts without damping against the closed-form solution
// (Johnson, Contact Mechanics, §11.4): with approach speed v,
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
//   F_max = 4/3 E* sqrt(R*) delta_max^(3/2),
//   t_c = 2.9432 delta_max / v.
// Parameters are those of the peer check (../shared/peers RESULTS.md §5).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/engine/engine.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

struct ImpactTrace {
  double max_overlap = 0.0, max_force = 0.0, contact_time = 0.0;
  Vec3 velocity_after;  // of the first particle, by id
};

// Steps until the contact has opened again; measures from the pair or wall arrays.
ImpactTrace trace_impact(Engine& engine, bool wall) {
  ImpactTrace t;
  bool touched = false;
  int steps_in_contact = 0;
  for (int k = 0; k < 200000; ++k) {
    engine.step();
    const State& s = engine.state();
    double overlap = 0.0, force = 0.0;
    if (wall) {
      overlap = s.particles.radius[0] - (s.particles.position[0].z - s.walls[0].z);
      force = std::abs(s.walls[0].force.z);
    } else if (s.pairs.size() > 0) {
      overlap = pair_overlap(s, 0, engine.scenario().box_x, engine.scenario().box_y);
      force = pair_normal_force(s, 0, engine.scenario().box_x, engine.scenario().box_y);
    }
    if (overlap > 0.0) {
      touched = true;
      ++steps_in_contact;
      t.max_overlap = std::max(t.max_overlap, overlap);
      t.max_force = std::max(t.max_force, force);
    } else if (touched) {
      break;
    }
  }
  t.contact_time = steps_in_contact * engine.time_step();
  const ParticleArrays& p = engine.state().particles;
  for (size_t k = 0; k < p.size(); ++k)
    if (p.id[k] == 0) t.velocity_after = p.velocity[k];
  return t;
}

struct Analytic {
  double max_overlap, max_force, contact_time;
};

Analytic hertz(double E_star, double R_star, double m_star, double v) {
  const double d = std::pow(15.0 * m_star * v * v / (16.0 * E_star * std::sqrt(R_star)), 0.4);
  return {d, 4.0 / 3.0 * E_star * std::sqrt(R_star) * std::pow(d, 1.5), 2.9432 * d / v};
}

constexpr double kR = 5e-6, kV = 0.1;

double sphere_mass() { return 2200.0 * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR; }

TEST(HertzImpact, TwoSpheresMatchTheory) {
  Scenario s = test::bare(1.0, 0.0);
  s.particles = {test::sphere({200e-6, 200e-6, 200e-6}, kR, {0.5 * kV, 0, 0}),
                 test::sphere({210.05e-6, 200e-6, 200e-6}, kR, {-0.5 * kV, 0, 0})};
  Engine engine(s);
  const ImpactTrace t = trace_impact(engine, false);
  const double E_star = 1e9 / (2.0 * (1.0 - 0.09));
  const Analytic a = hertz(E_star, 0.5 * kR, 0.5 * sphere_mass(), kV);
  // One step of the contact time is ~0.7%: the contact time is counted in steps.
  EXPECT_NEAR(t.max_overlap / a.max_overlap, 1.0, 0.01);
  EXPECT_NEAR(t.max_force / a.max_force, 1.0, 0.01);
  EXPECT_NEAR(t.contact_time / a.contact_time, 1.0, 0.01);
  EXPECT_NEAR(t.velocity_after.x / (-0.5 * kV), 1.0, 1e-3);  // elastic: the speed comes back
}

TEST(HertzImpact, SphereOnWallMatchesTheory) {
  Scenario s = test::bare(1.0, 0.0);
  s.walls = {test::floor_wall()};
  s.particles = {test::sphere({200e-6, 200e-6, kR + 0.05e-6}, kR, {0, 0, -kV})};
  Engine engine(s);
  const ImpactTrace t = trace_impact(engine, true);
  const double E_star = 1e9 / (2.0 * (1.0 - 0.09));  // the wall is of the same material
  const Analytic a = hertz(E_star, kR, sphere_mass(), kV);
  EXPECT_NEAR(t.max_overlap / a.max_overlap, 1.0, 0.01);
  EXPECT_NEAR(t.max_force / a.max_force, 1.0, 0.01);
  EXPECT_NEAR(t.contact_time / a.contact_time, 1.0, 0.01);
  EXPECT_NEAR(t.velocity_after.z / kV, 1.0, 1e-3);
}

// Restitution measured from the rebound against the set value: pairs and wall.
class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, PairReboundMatchesSetValue) {
  const double e = GetParam();
  Scenario s = test::bare(e, 0.0);
  s.particles = {test::sphere({200e-6, 200e-6, 200e-6}, kR, {0.5 * kV, 0, 0}),
                 test::sphere({210.05e-6, 200e-6, 200e-6}, kR, {-0.5 * kV, 0, 0})};
  Engine engine(s);
  const ImpactTrace t = trace_impact(engine, false);
  EXPECT_NEAR(-t.velocity_after.x / (0.5 * kV), e, 0.02 * e);
}

TEST_P(Restitution, WallReboundMatchesSetValueAtAnySpeed) {
  const double e = GetParam();
  for (double v : {0.01, 0.1, 1.0}) {
    Scenario s = test::bare(e, 0.0);
    s.walls = {test::floor_wall()};
    s.particles = {test::sphere({200e-6, 200e-6, kR + 0.05e-6}, kR, {0, 0, -v})};
    Engine engine(s);
    const ImpactTrace t = trace_impact(engine, true);
    EXPECT_NEAR(t.velocity_after.z / v, e, 0.02 * e) << "impact speed " << v;
  }
}

INSTANTIATE_TEST_SUITE_P(SetValues, Restitution, ::testing::Values(0.25, 0.5, 0.9));

}  // namespace
}  // namespace caldem
