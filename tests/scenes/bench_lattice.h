// The benchmarks' scene (tests/scenes/render_benchmark.cpp and
// tests/widgets/view_benchmark.cpp): a jittered lattice of n spheres (radius
// 4-6 um, 10 um apart) in a film half as high as wide, whose neighbours along
// x, y and z are in contact (about 3n contacts, random forces, exponentially
// distributed around 1 mN); with bonds, every contact is also a bond.
#pragma once

#include <cstddef>

#include "scenes/snapshot.h"

namespace caldem::scenes::testing {

SceneSnapshot benchmark_lattice(size_t n, bool bonds);

}  // namespace caldem::scenes::testing
