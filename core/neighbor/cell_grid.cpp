#include "core/neighbor/cell_grid.h"

namespace caldem {

void CellGrid::size_for(double r_min, double r_max, double z_min, double z_max, size_t n, double skin, double box_x,
                        double box_y) {
  // Cells: the largest range over k, k = r_max / r_min clamped to [1, 4].
  const double ratio = r_max / r_min;
  const double k_split = std::clamp(std::floor(ratio), 1.0, 4.0);
  double h = (2.0 * r_max + skin) / k_split;
  // At most kMaxCells(n) cells, so the grid's memory follows the particles,
  // not the extent of the bed (a wide box of small particles, a tall one):
  // larger cells are still exact, the search scans them by their size.
  const double budget = std::max(kMinCellBudget, kCellsPerParticle * static_cast<double>(n));
  auto cells_of = [&](double side) {
    return std::max(1.0, std::floor(box_x / side)) * std::max(1.0, std::floor(box_y / side)) *
           (std::floor((z_max - z_min) / side) + 1.0);
  };
  while (cells_of(h) > budget) h *= 1.25;
  nx = std::max(1, static_cast<int>(box_x / h));
  ny = std::max(1, static_cast<int>(box_y / h));
  if (ny > 1) ny -= ny % 2;  // two halves of the same rows (cells a little wider in y)
  hx = box_x / nx;
  hy = box_y / ny;
  hz = h;
  z0 = z_min;
  nz = std::max(1, static_cast<int>((z_max - z_min) / h) + 1);
  derive_bands(n);
}

// The bands of nz layers holding n particles: layer 0 alone, layers 1-2,
// then from layer 3 on bands of at least kBandParticles particles (by the
// mean per layer), at least two layers each; the top band takes in what is
// left over, so that it is the highest (a top wall's window lies in it).
void CellGrid::derive_bands(size_t n) {
  band_first.resize(nz);
  band_layers.assign(nz, 0);
  const double per_layer = std::max(1.0, static_cast<double>(n) / nz);
  const int high = std::max(2, static_cast<int>(std::ceil(kBandParticles / per_layer)));
  for (int first = 0; first < nz;) {
    int layers = first == 0 ? 1 : first == 1 ? 2 : high;
    if (first >= kFirstDownwardBand && nz - (first + layers) < high) layers = nz - first;  // the rest
    layers = std::min(layers, nz - first);
    for (int l = first; l < first + layers; ++l) band_first[l] = first;
    band_layers[first] = layers;
    first += layers;
  }
}

void CellGrid::sort_by_cell(const std::vector<Vec3>& position, std::vector<uint32_t>& cell,
                            std::vector<uint32_t>& start, std::vector<uint32_t>& order,
                            std::vector<uint32_t>& fill) const {
  const size_t n = position.size();
  cell.resize(n);
  start.assign(cells() + 1, 0);
  for (size_t k = 0; k < n; ++k) {
    const auto [cx, cy, cz] = coords_of(position[k]);
    cell[k] = static_cast<uint32_t>(cell_index(cx, cy, cz));
    ++start[cell[k] + 1];
  }
  for (size_t c = 0; c < cells(); ++c) start[c + 1] += start[c];
  order.resize(n);
  fill.assign(start.begin(), start.end() - 1);
  for (size_t k = 0; k < n; ++k) order[fill[cell[k]]++] = static_cast<uint32_t>(k);
}

}  // namespace caldem
