#include "scenes/periodic_segment.h"

#include <algorithm>

namespace caldem::scenes {
namespace {

// Liang–Barsky clip of a + t (b - a), t in [0, 1], to the rectangle in x, y.
bool clip_to_rectangle(const Vec3& a, const Vec3& b, double box_x, double box_y, Segment& piece) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x, box_x - a.x, a.y, box_y - a.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 >= t1) return false;
  }
  piece = {a + t0 * (b - a), a + t1 * (b - a)};
  return true;
}

}  // namespace

void clip_to_periodic_cell(const Vec3& a, const Vec3& b, double box_x, double box_y, std::vector<Segment>& out) {
  // Segments are shorter than the cell, so the images one cell away cover every piece.
  for (int ox = -1; ox <= 1; ++ox)
    for (int oy = -1; oy <= 1; ++oy) {
      const Vec3 offset{ox * box_x, oy * box_y, 0.0};
      Segment piece;
      if (clip_to_rectangle(a + offset, b + offset, box_x, box_y, piece)) out.push_back(piece);
    }
}

}  // namespace caldem::scenes
