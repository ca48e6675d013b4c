// The neighbour list's cell grid and its cell order (neighbor_list.h says
// why this order), with the periodic wrap of a position into the box. The
// decomposed run (core/parallel/) walks the same cells in the same order on
// each rank, so both use this one grid.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/math/vec3.h"

namespace caldem {

struct CellGrid {
  // ny even, or 1: the two halves of the width have the same rows.
  int nx = 1, ny = 1, nz = 1;
  double hx = 0, hy = 0, hz = 0, z0 = 0;
  // Cell (cx, cy, cz) has index cell_index(); the band of layer l starts at
  // layer band_first[l] and has band_layers[band_first[l]] layers, and its
  // cells start at index band_first[l] * nx * ny. Bands from
  // kFirstDownwardBand on have their back halves' layers downwards.
  static constexpr double kBandParticles = 8192;
  static constexpr int kFirstDownwardBand = 3;
  std::vector<int> band_first, band_layers;
  // The grid has at most max(kMinCellBudget, kCellsPerParticle n) cells.
  static constexpr double kMinCellBudget = 1 << 22, kCellsPerParticle = 16.0;

  // The cells for n particles of radii [r_min, r_max] whose centres lie in
  // [z_min, z_max], in a periodic box of box_x by box_y, and their bands.
  void size_for(double r_min, double r_max, double z_min, double z_max, size_t n, double skin, double box_x,
                double box_y);
  void derive_bands(size_t n);
  size_t cells() const { return static_cast<size_t>(nx) * ny * nz; }

  // Within its band, cell (cx, cy, cz) lies in the front half of the rows
  // (cy < ny / 2), whose layers go upwards, or in the back half, whose layers
  // go upwards in the two bottom bands and downwards in the others; each layer
  // row by row, x fastest.
  size_t cell_index(int cx, int cy, int cz) const {
    const size_t per_layer = static_cast<size_t>(nx) * ny;
    const int half = ny / 2, first = band_first[cz], layers = band_layers[first];
    const bool back = cy >= half;
    const int rows = back ? ny - half : half;
    const size_t before = first * per_layer + (back ? static_cast<size_t>(layers) * half * nx : 0);
    const int layer_in_half = back && first >= kFirstDownwardBand ? first + layers - 1 - cz : cz - first;
    return before + (static_cast<size_t>(layer_in_half) * rows + (cy - (back ? half : 0))) * nx + cx;
  }
  std::array<int, 3> cell_coords(size_t cell) const {
    const size_t per_layer = static_cast<size_t>(nx) * ny;
    const int half = ny / 2, first = band_first[cell / per_layer], layers = band_layers[first];
    size_t rest = cell - first * per_layer;
    const size_t front_cells = static_cast<size_t>(layers) * half * nx;
    const bool back = rest >= front_cells;
    if (back) rest -= front_cells;
    const int rows = back ? ny - half : half;
    const size_t row = rest / nx;
    const int layer_in_half = static_cast<int>(row / rows);
    return {static_cast<int>(rest % nx), static_cast<int>(row % rows) + (back ? half : 0),
            back && first >= kFirstDownwardBand ? first + layers - 1 - layer_in_half : first + layer_in_half};
  }
  // The cell of a wrapped position.
  std::array<int, 3> coords_of(const Vec3& x) const {
    return {std::min(nx - 1, static_cast<int>(x.x / hx)), std::min(ny - 1, static_cast<int>(x.y / hy)),
            std::min(nz - 1, static_cast<int>((x.z - z0) / hz))};
  }
  // The cells a particle of radius r scans, on each axis.
  std::array<int, 3> reach_of(double r, double skin) const {
    const double reach = 2.0 * r + skin;
    return {static_cast<int>(std::ceil(reach / hx)), static_cast<int>(std::ceil(reach / hy)),
            static_cast<int>(std::ceil(reach / hz))};
  }
  // The positions' cells, a stable counting sort by cell: cell[k] of each
  // position, start[c] the first place of cell c (cells() + 1 entries), and
  // order the positions' indices in cell order. fill: scratch.
  void sort_by_cell(const std::vector<Vec3>& position, std::vector<uint32_t>& cell, std::vector<uint32_t>& start,
                    std::vector<uint32_t>& order, std::vector<uint32_t>& fill) const;
  // A cell index wrapped into [0, n), and the image w it lies in.
  static int wrap(int c, int n, int& w) {
    w = c >= 0 && c < n ? 0 : static_cast<int>(std::floor(static_cast<double>(c) / n));
    return c - w * n;
  }
};

// Position x wrapped into the box [0, box_x) x [0, box_y), its image counts
// moved on by the boxes it crossed.
inline void wrap_into_box(Vec3& x, std::array<int32_t, 2>& image, double box_x, double box_y) {
  const double wx = std::floor(x.x / box_x), wy = std::floor(x.y / box_y);
  x.x -= wx * box_x;
  x.y -= wy * box_y;
  if (x.x >= box_x) x.x -= box_x;  // guard the rounding of x = -tiny
  if (x.y >= box_y) x.y -= box_y;
  image[0] += static_cast<int32_t>(wx);
  image[1] += static_cast<int32_t>(wy);
}

}  // namespace caldem
