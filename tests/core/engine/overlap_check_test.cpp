// The overlap check (checks.max_overlap_fraction): the pair loop only tracks
// whether some overlap exceeds the allowed fraction of the smaller radius, and
// the ratio is worked out when it does; the stop must name that ratio.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "core/engine/engine.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

// Two spheres at rest, 5 um and 4 um, overlapping by 30% of the smaller radius.
Scenario pressed_pair(double limit) {
  Scenario s = test::bare(0.5, 0.4, 100e-6);
  const double overlap = 0.3 * 4e-6;
  s.particles = {test::sphere({40e-6, 50e-6, 50e-6}, 5e-6),
                 test::sphere({40e-6 + 9e-6 - overlap, 50e-6, 50e-6}, 4e-6)};
  s.checks.max_overlap_fraction = limit;
  return s;
}

TEST(OverlapCheck, StopNamesTheRatioToTheSmallerRadius) {
  Engine engine(pressed_pair(0.2));
  try {
    engine.step();
    FAIL() << "an overlap of 0.3 of the smaller radius passed a limit of 0.2";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    ASSERT_NE(what.find("runaway overlap"), std::string::npos) << what;
    const size_t at = what.find("an overlap of ");
    ASSERT_NE(at, std::string::npos) << what;
    // One step at rest moves the spheres apart by far less than 1% of the overlap.
    EXPECT_NEAR(std::strtod(what.c_str() + at + 14, nullptr), 0.3, 0.003) << what;
  }
}

TEST(OverlapCheck, AnOverlapBelowTheLimitRuns) {
  Engine engine(pressed_pair(0.35));
  EXPECT_NO_THROW(engine.run(5));
}

}  // namespace
}  // namespace caldem
