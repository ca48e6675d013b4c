// The time step against the fastest contact of a scenario (engine/time_step.h).
#include <gtest/gtest.h>

#include <cmath>

#include "core/engine/engine.h"
#include "core/engine/time_step.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

// A soda-lime glass sphere of 0.5 mm radius dropped at 20 m/s on a glass
// plate, elastic (restitution 1), at the default step of 0.2 Rayleigh times.
Scenario glass_impact(double rayleigh_fraction) {
  Scenario s = test::bare(1.0, 0.0);
  s.materials = {{"glass", 2500.0, 63e9, 0.23}};
  s.time_step.rayleigh_fraction = rayleigh_fraction;
  s.walls = {test::floor_wall()};
  s.particles = {test::sphere({0.5e-3, 0.5e-3, 0.5e-3 + 1e-6}, 0.5e-3, {0.0, 0.0, -20.0})};
  s.run.steps = 100000;
  return s;
}

// Steps with the sphere overlapping the plate, as the engine integrates it.
int steps_in_contact(const Scenario& s) {
  Engine engine(s);
  int steps = 0;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    engine.step();
    const State& st = engine.state();
    const bool touching = st.particles.radius[0] > st.particles.position[0].z - st.walls[0].z;
    if (touching) touched = true, ++steps;
    else if (touched) break;
  }
  return steps;
}

TEST(ContactResolution, GlassImpactAtTwentyMetresPerSecondWarnsAtTheDefaultStep) {
  const Scenario s = glass_impact(0.2);
  const double dt = resolve_time_step(s);
  const std::optional<ContactResolution> c = fastest_contact(s, dt);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->speed, 20.0);
  // Johnson §11.4 by hand: m = 2500 * 4/3 pi (0.5 mm)^3 = 1.309e-6 kg,
  // E* = 63 GPa / (2 (1 - 0.23^2)) = 3.326e10 Pa, R* = 0.5 mm,
  // delta_max = (15 m v^2 / (16 E* sqrt(R)))^(2/5) = 1.343e-5 m, t_c = 2.9432 delta_max / v = 1.976e-6 s.
  EXPECT_NEAR(c->contact_time / 1.976e-6, 1.0, 0.002);
  // The engine's contact lasts as many steps as the estimate says (counted in whole steps).
  EXPECT_NEAR(steps_in_contact(s), c->steps, 1.0);
  RecordProperty("steps_per_contact", std::to_string(c->steps));
  RecordProperty("steps_per_contact", std::to_string(c->steps));
  EXPECT_LT(c->steps, kMinStepsPerContact);
  const std::vector<std::string> w = time_step_warnings(s, dt);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("time_step.rayleigh_fraction"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("20 m/s"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("glass"), std::string::npos) << w[0];
}

TEST(ContactResolution, AFinerStepOrASlowImpactGivesNoWarning) {
  // Half the step: twice the steps, above 30.
  const Scenario fine = glass_impact(0.1);
  EXPECT_TRUE(time_step_warnings(fine, resolve_time_step(fine)).empty());
  EXPECT_NEAR(fastest_contact(fine, resolve_time_step(fine))->steps,
              2.0 * fastest_contact(glass_impact(0.2), resolve_time_step(glass_impact(0.2)))->steps, 1e-9);
  // t_c grows as v^(-1/5): at 0.1 m/s the default step resolves the impact.
  Scenario slow = glass_impact(0.2);
  slow.particles[0].velocity = {0.0, 0.0, -0.1};
  EXPECT_TRUE(time_step_warnings(slow, resolve_time_step(slow)).empty());
  // At rest with nothing moving there is no contact to resolve.
  slow.particles[0].velocity = {};
  EXPECT_FALSE(fastest_contact(slow, resolve_time_step(slow)).has_value());
}

TEST(ContactResolution, AGivenStepIsNamedAsTheKeyToChange) {
  Scenario s = glass_impact(0.2);
  s.time_step.fixed = resolve_time_step(s);
  const std::vector<std::string> w = time_step_warnings(s, resolve_time_step(s));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("set time_step to"), std::string::npos) << w[0];
}

TEST(ContactResolution, TwoSpheresHeadOnMeetAtTheirRelativeSpeed) {
  // Each at 10 m/s towards the other: 20 m/s apart, R* = r/2, m* = m/2.
  Scenario s = glass_impact(0.2);
  s.walls.clear();
  s.particles = {test::sphere({0.2e-3 + 0.5e-3, 0.5e-3, 2e-3}, 0.5e-3, {10.0, 0.0, 0.0}),
                 test::sphere({1.8e-3 + 0.5e-3, 0.5e-3, 2e-3}, 0.5e-3, {-10.0, 0.0, 0.0})};
  s.box_x = s.box_y = 10e-3;
  const std::optional<ContactResolution> c = fastest_contact(s, resolve_time_step(s));
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->speed, 20.0);
  const double m = 2500.0 * 4.0 / 3.0 * 3.14159265358979 * std::pow(0.5e-3, 3);
  EXPECT_NEAR(c->contact_time, hertz_contact_time(63e9 / (2.0 * (1.0 - 0.23 * 0.23)), 0.25e-3, 0.5 * m, 20.0), 1e-18);
}

}  // namespace
}  // namespace caldem
