// The Verlet list holds exactly the pairs (with their periodic images) closer
// than r_i + r_j + skin, checked against brute force over all images, for a
// 6:1 size ratio (carbon-binder beside active material) and for a box only a
// few diameters wide where a particle meets several images of another.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "core/engine/engine.h"
#include "core/generate/random_insertion.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

using PairKey = std::tuple<uint32_t, uint32_t, int, int>;

std::set<PairKey> engine_pairs(const Engine& engine) {
  const State& s = engine.state();
  std::set<PairKey> out;
  for (size_t k = 0; k < s.pairs.size(); ++k) {
    const bool inserted =
        out.insert({s.particles.id[s.pairs.i[k]], s.particles.id[s.pairs.j[k]], s.pairs.shift[k][0], s.pairs.shift[k][1]})
            .second;
    EXPECT_TRUE(inserted) << "a pair is listed twice";
  }
  return out;
}

std::set<PairKey> brute_force_pairs(const Engine& engine, double skin) {
  const State& s = engine.state();
  const ParticleArrays& p = s.particles;
  const double lx = engine.scenario().box_x, ly = engine.scenario().box_y;
  std::set<PairKey> out;
  for (size_t a = 0; a < p.size(); ++a)
    for (size_t b = 0; b < p.size(); ++b)
      for (int wx = -4; wx <= 4; ++wx)
        for (int wy = -4; wy <= 4; ++wy) {
          if (p.id[a] > p.id[b] || (a == b && (wx < 0 || (wx == 0 && wy <= 0)))) continue;
          const Vec3 d = p.position[b] + Vec3{wx * lx, wy * ly, 0} - p.position[a];
          const double range = p.radius[a] + p.radius[b] + skin;
          if (norm2(d) < range * range) out.insert({p.id[a], p.id[b], wx, wy});
        }
  return out;
}

Scenario random_bed(double box, int count, double r_small, double r_large, uint64_t seed) {
  Scenario s = test::bare(0.5, 0.3, box);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < count; ++k) {
    const double r = (k % 5 == 0) ? r_large : r_small;
    s.particles.push_back(test::sphere({u(rng) * box, u(rng) * box, u(rng) * 3 * box}, r));
  }
  s.neighbor_skin = 0.5 * r_small;
  return s;
}

TEST(NeighborList, SixToOneSizeRatioMatchesBruteForce) {
  const Scenario s = random_bed(120e-6, 600, 1.7e-6, 10.2e-6, 3);
  Engine engine(s);
  EXPECT_EQ(engine_pairs(engine), brute_force_pairs(engine, s.neighbor_skin));
}

TEST(NeighborList, NarrowBoxFindsEveryImage) {
  // 22 um wide for 10 um spheres: a sphere can touch two images of a neighbour.
  Scenario s = random_bed(22e-6, 40, 5e-6, 5e-6, 11);
  s.particles.push_back(test::sphere({5e-6, 11e-6, 200e-6}, 5e-6));
  s.particles.push_back(test::sphere({16e-6, 11e-6, 200e-6}, 5e-6));  // 11 um away, both ways
  Engine engine(s);
  const auto expected = brute_force_pairs(engine, s.neighbor_skin);
  bool multiple_images = false;
  for (const auto& [a, b, wx, wy] : expected)
    multiple_images = multiple_images || expected.count({a, b, wx + 1, wy}) || expected.count({a, b, wx, wy + 1});
  ASSERT_TRUE(multiple_images);
  EXPECT_EQ(engine_pairs(engine), expected);
}

TEST(NeighborList, StaysCorrectAfterRebuildsInMotion) {
  Scenario s = test::bare(0.5, 0.3, 60e-6);
  InsertionSpec ins;
  ins.count = 150;
  ins.diameters = {4e-6, 12e-6};
  ins.number_fractions = {0.8, 0.2};
  ins.z_max = 60e-6;
  s.particles = insert_randomly(ins, s.box_x, s.box_y, 5);
  s.neighbor_skin = 1e-6;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 2.0);
  for (ParticleInit& p : s.particles) p.velocity = {g(rng), g(rng), g(rng)};
  Engine engine(s);
  engine.run(400);
  ASSERT_GT(engine.neighbor_rebuilds(), 3);
  // Between rebuilds the list is a superset of the pairs in contact range.
  const State& st = engine.state();
  for (const auto& [a, b, wx, wy] : brute_force_pairs(engine, 0.0)) {
    bool listed = false;
    for (size_t k = 0; k < st.pairs.size() && !listed; ++k)
      listed = st.particles.id[st.pairs.i[k]] == a && st.particles.id[st.pairs.j[k]] == b;
    EXPECT_TRUE(listed) << "a touching pair is missing from the list";
  }
}

}  // namespace
}  // namespace caldem
