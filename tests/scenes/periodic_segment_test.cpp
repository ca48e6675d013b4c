#include <gtest/gtest.h>

#include "scenes/periodic_segment.h"

namespace caldem::scenes {
namespace {

double total_length(const std::vector<Segment>& pieces) {
  double sum = 0.0;
  for (const Segment& p : pieces) sum += norm(p.b - p.a);
  return sum;
}

TEST(PeriodicSegment, SegmentInsideTheCellIsKeptWhole) {
  std::vector<Segment> pieces;
  clip_to_periodic_cell({1, 1, 0}, {3, 2, 1}, 10, 10, pieces);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_DOUBLE_EQ(pieces[0].a.x, 1);
  EXPECT_DOUBLE_EQ(pieces[0].b.z, 1);
}

TEST(PeriodicSegment, CrossingSegmentIsSplitAtTheBoundaryIntoOppositeSides) {
  std::vector<Segment> pieces;
  clip_to_periodic_cell({9, 5, 0}, {11, 5, 2}, 10, 10, pieces);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_NEAR(total_length(pieces), std::sqrt(8.0), 1e-12);
  for (const Segment& p : pieces) {
    EXPECT_GE(std::min(p.a.x, p.b.x), 0.0);
    EXPECT_LE(std::max(p.a.x, p.b.x), 10.0);
    // Both pieces meet the boundary at the same height (z = 1 at x = 10 = 0).
    const bool at_right = std::max(p.a.x, p.b.x) == 10.0;
    const Vec3 end = at_right ? (p.a.x > p.b.x ? p.a : p.b) : (p.a.x < p.b.x ? p.a : p.b);
    EXPECT_NEAR(end.z, 1.0, 1e-12);
  }
}

TEST(PeriodicSegment, CornerCrossingKeepsTheWholeLength) {
  std::vector<Segment> pieces;
  clip_to_periodic_cell({9.5, 9.0, 0}, {10.5, 10.5, 0}, 10, 10, pieces);
  EXPECT_EQ(pieces.size(), 3u);
  EXPECT_NEAR(total_length(pieces), std::sqrt(1.0 + 2.25), 1e-12);
}

}  // namespace
}  // namespace caldem::scenes
