// The state's storage rules that the engine relies on for memory (issue 9):
// a wall's contact slots cover a window of the particle order only, and
// follow their particles when a rebuild re-sorts them.
#include <gtest/gtest.h>

#include <numeric>

#include "core/model/state.h"

namespace caldem {
namespace {

void put_contact(WallState& w, size_t particle, double value) {
  const size_t s = particle - w.first;
  w.touching[s] = 1;
  w.force_on_particle[s] = {value, 2 * value, 3 * value};
  w.history.spring[s] = {-value, 0.0, value};
}

TEST(WallWindow, WideningKeepsEverySlotWithItsParticle) {
  WallState w;
  EXPECT_EQ(w.slot_count(), 0u);
  w.cover(10, 14);
  EXPECT_EQ(w.first, 10u);
  ASSERT_EQ(w.slot_count(), 4u);
  put_contact(w, 12, 1.5);
  w.cover(5, 12);  // below
  EXPECT_EQ(w.first, 5u);
  EXPECT_EQ(w.slot_count(), 9u);
  w.cover(13, 20);  // above
  EXPECT_EQ(w.first, 5u);
  EXPECT_EQ(w.slot_count(), 15u);
  EXPECT_EQ(w.force_on(12).y, 3.0);
  EXPECT_EQ(w.history_of(12).tangential_spring.z, 1.5);
  EXPECT_TRUE(w.touching[12 - w.first]);
  for (size_t k = 0; k < 25; ++k) {
    if (k == 12) continue;
    EXPECT_EQ(norm2(w.force_on(k)), 0.0) << k;
    EXPECT_EQ(norm2(w.history_of(k).tangential_spring), 0.0) << k;
    if (w.in_window(k)) {
      EXPECT_FALSE(w.touching[k - w.first]) << k;
    }
  }
  EXPECT_FALSE(w.in_window(4));
  EXPECT_FALSE(w.in_window(20));
}

TEST(WallWindow, ReSortCarriesTheContactsAndNarrowsToThem) {
  State s;
  const size_t n = 10;
  s.particles.resize(n);
  std::iota(s.particles.id.begin(), s.particles.id.end(), 0u);
  s.particles.force.assign(n, Vec3{1.0, 1.0, 1.0});
  s.walls.resize(1);
  WallState& w = s.walls[0];
  w.cover(0, n);
  put_contact(w, 3, 3.0);
  put_contact(w, 7, 7.0);
  std::vector<uint32_t> order(n);  // reversed: the particle now at k was at 9 - k
  for (size_t k = 0; k < n; ++k) order[k] = static_cast<uint32_t>(n - 1 - k);
  s.permute_particles(order);
  EXPECT_EQ(s.particles.id[2], 7u);
  EXPECT_EQ(s.particles.id[6], 3u);
  // The window is the span of the two contacts, now at 2 and 6.
  EXPECT_EQ(w.first, 2u);
  EXPECT_EQ(w.slot_count(), 5u);
  EXPECT_EQ(w.force_on(2).x, 7.0);
  EXPECT_EQ(w.force_on(6).z, 9.0);
  EXPECT_EQ(w.history_of(6).tangential_spring.x, -3.0);
  for (size_t k : {3u, 4u, 5u}) {
    EXPECT_FALSE(w.touching[k - w.first]);
    EXPECT_EQ(norm2(w.force_on(k)), 0.0);
  }
  // The forces were spent (their storage was the scratch) and are zero.
  for (const Vec3& f : s.particles.force) EXPECT_EQ(norm2(f), 0.0);
  // A wall with no contact left has no slots.
  WallState& empty = s.walls.emplace_back();
  empty.cover(0, n);
  s.permute_particles(order);
  EXPECT_EQ(s.walls[1].slot_count(), 0u);
  EXPECT_EQ(s.walls[0].force_on(7).x, 7.0);  // back where it started
}

}  // namespace
}  // namespace caldem
