// A segment between two particle centres in the periodic cell, cut into the
// pieces that lie inside the cell [0, box_x] x [0, box_y] (z unbounded). A
// chain or bond across a periodic boundary becomes the piece leaving the cell
// and the piece entering from the opposite side, as in the periodic picture.
#pragma once

#include <vector>

#include "core/math/vec3.h"

namespace caldem::scenes {

struct Segment {
  Vec3 a, b;
};

// Appends the pieces of a -> b and of its images shifted by whole cells.
void clip_to_periodic_cell(const Vec3& a, const Vec3& b, double box_x, double box_y, std::vector<Segment>& out);

}  // namespace caldem::scenes
