// A small known scene for the scenes tests: a 6 x 6 x 2 lattice of spheres
// (radii 4 to 6 um, growing with x) in a 60 x 60 um periodic cell between a
// collector and a plate, with contacts between x-neighbours (the last column
// touching the first across the periodic boundary), forces growing with y.
#pragma once

#include <string>
#include <vector>

#include "scenes/snapshot.h"

class vtkRenderWindow;

namespace caldem::scenes::testing {

SceneSnapshot lattice_snapshot();

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // row-major, 3 bytes a pixel
  const unsigned char* at(int x, int y) const { return &rgb[3 * (static_cast<size_t>(y) * width + x)]; }
};
Image read_png(const std::string& path);

// Pixels whose colour passes the test.
template <typename Test>
int count_pixels(const Image& im, Test test) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const unsigned char* p = im.at(x, y);
      if (test(p[0], p[1], p[2])) ++n;
    }
  return n;
}

std::string temp_path(const std::string& name);

// One 320 x 240 offscreen (OSMesa) render window shared by a test program.
vtkRenderWindow* offscreen_window();

}  // namespace caldem::scenes::testing
