// Results are identical bit for bit for 1 and 2 OpenMP threads: pair forces
// are computed once per pair and gathered per particle in a fixed order, and
// every reduction sums over fixed blocks.
#include <gtest/gtest.h>

#include <cstring>
#include <omp.h>

#include "core/engine/engine.h"
#include "core/engine/parallel.h"
#include "core/io/scenario_loader.h"

namespace caldem {
namespace {

// The default recipe on a footprint large enough (6000 particles) that every
// loop runs in parallel (engine/parallel.h).
Scenario large_bed() {
  std::string text = default_scenario_text();
  auto replace = [&text](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("count: 1800", "count: 6000");
  replace("box: {x: 160 um, y: 160 um}", "box: {x: 292 um, y: 292 um}");
  return load_scenario_text(text, "large-bed", ".");
}

std::vector<double> final_state(int threads, int steps) {
  omp_set_num_threads(threads);
  Engine engine(large_bed());
  EXPECT_GE(engine.state().particles.size(), kParallelMinimum);
  EXPECT_EQ(omp_get_max_threads(), threads);
  engine.run(steps);
  const ParticleArrays& p = engine.state().particles;
  std::vector<double> out(p.size() * 9 + 2);
  for (size_t k = 0; k < p.size(); ++k) {
    double* row = &out[p.id[k] * 9];
    const Vec3 x = p.unwrapped_position(k, engine.scenario().box_x, engine.scenario().box_y);
    const Vec3 v = p.velocity[k], w = p.angular_velocity[k];
    const double values[9] = {x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z};
    std::memcpy(row, values, sizeof values);
  }
  out[p.size() * 9] = engine.state().walls[1].force.z;
  out[p.size() * 9 + 1] = engine.diagnostics().kinetic_energy;
  return out;
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalBits) {
  const std::vector<double> one = final_state(1, 1500);
  const std::vector<double> two = final_state(2, 1500);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
  EXPECT_NE(one.back(), 0.0);  // the bed moved
}

}  // namespace
}  // namespace caldem
