#include "core/analysis/tortuosity.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace caldem {

double VoxelGrid::fraction(VoxelPhase p) const {
  if (phase.empty()) return 0.0;
  return static_cast<double>(std::count(phase.begin(), phase.end(), static_cast<uint8_t>(p))) / phase.size();
}

// ge2022 §2.4.1 grid approach (eq. 29) used as the voxel structure of §2.4.2.
VoxelGrid voxelise(const std::vector<ParticleInit>& spheres, double box_x, double box_y, double z_min, double z_max,
                   double voxel, const std::vector<uint8_t>& solid_material) {
  VoxelGrid g;
  g.nx = std::max(1, static_cast<int>(std::lround(box_x / voxel)));
  g.ny = std::max(1, static_cast<int>(std::lround(box_y / voxel)));
  g.nz = std::max(1, static_cast<int>(std::lround((z_max - z_min) / voxel)));
  const double hx = box_x / g.nx, hy = box_y / g.ny, hz = (z_max - z_min) / g.nz;
  g.voxel = voxel;
  g.hx = hx;
  g.hy = hy;
  g.hz = hz;
  g.z0 = z_min;
  g.phase.assign(static_cast<size_t>(g.nx) * g.ny * g.nz, static_cast<uint8_t>(VoxelPhase::pore));
  for (const ParticleInit& s : spheres) {
    const bool solid = solid_material.empty() || (static_cast<size_t>(s.material) < solid_material.size() &&
                                                  solid_material[s.material]);
    const uint8_t mark = static_cast<uint8_t>(solid ? VoxelPhase::solid : VoxelPhase::binder);
    const double r2 = s.radius * s.radius;
    const int k0 = std::max(0, static_cast<int>(std::floor((s.position.z - s.radius - z_min) / hz)));
    const int k1 = std::min(g.nz - 1, static_cast<int>(std::floor((s.position.z + s.radius - z_min) / hz)));
    const int j0 = static_cast<int>(std::floor((s.position.y - s.radius) / hy));
    const int j1 = static_cast<int>(std::floor((s.position.y + s.radius) / hy));
    const int i0 = static_cast<int>(std::floor((s.position.x - s.radius) / hx));
    const int i1 = static_cast<int>(std::floor((s.position.x + s.radius) / hx));
    for (int k = k0; k <= k1; ++k) {
      const double dz = z_min + (k + 0.5) * hz - s.position.z;
      for (int j = j0; j <= j1; ++j) {
        const double dy = (j + 0.5) * hy - s.position.y;
        const int jw = ((j % g.ny) + g.ny) % g.ny;
        for (int i = i0; i <= i1; ++i) {
          const double dx = (i + 0.5) * hx - s.position.x;
          if (dx * dx + dy * dy + dz * dz >= r2) continue;
          uint8_t& v = g.phase[g.index(((i % g.nx) + g.nx) % g.nx, jw, k)];
          if (v != static_cast<uint8_t>(VoxelPhase::solid)) v = mark;
        }
      }
    }
  }
  return g;
}

namespace {

// Voxel steps along each axis: a neighbour of (i, j, k) in direction d
// (0..5 = -x, +x, -y, +y, -z, +z), wrapped when that axis is periodic;
// -1 outside the grid.
struct Neighbours {
  std::array<int, 3> n;
  std::array<bool, 3> periodic;
  long operator()(const std::array<int, 3>& c, int d) const {
    std::array<int, 3> q = c;
    const int axis = d / 2;
    q[axis] += (d % 2) ? 1 : -1;
    if (q[axis] < 0 || q[axis] >= n[axis]) {
      if (!periodic[axis]) return -1;
      q[axis] = (q[axis] + n[axis]) % n[axis];
    }
    return (static_cast<long>(q[2]) * n[1] + q[1]) * n[0] + q[0];
  }
};

std::array<int, 3> coords(size_t v, const std::array<int, 3>& n) {
  return {static_cast<int>(v % n[0]), static_cast<int>((v / n[0]) % n[1]), static_cast<int>(v / (static_cast<size_t>(n[0]) * n[1]))};
}

// Flood fill of the conducting voxels from one face of the axis.
std::vector<uint8_t> reached_from(const std::vector<uint8_t>& open, const Neighbours& nb, int axis, int layer) {
  std::vector<uint8_t> seen(open.size(), 0);
  std::vector<size_t> stack;
  for (size_t v = 0; v < open.size(); ++v)
    if (open[v] && coords(v, nb.n)[axis] == layer) {
      seen[v] = 1;
      stack.push_back(v);
    }
  while (!stack.empty()) {
    const size_t v = stack.back();
    stack.pop_back();
    const std::array<int, 3> c = coords(v, nb.n);
    for (int d = 0; d < 6; ++d) {
      const long w = nb(c, d);
      if (w >= 0 && open[w] && !seen[w]) {
        seen[w] = 1;
        stack.push_back(static_cast<size_t>(w));
      }
    }
  }
  return seen;
}

}  // namespace

// ge2022 §2.4.2, eq. tau = eps D / D_eff (see tortuosity.h).
Tortuosity tortuosity_factor(const VoxelGrid& grid, int axis, const TortuosityOptions& options) {
  Tortuosity out;
  const std::array<int, 3> n{grid.nx, grid.ny, grid.nz};
  Neighbours nb{n, {options.periodic_xy && axis != 0, options.periodic_xy && axis != 1, false}};
  std::vector<uint8_t> open(grid.size());
  int64_t open_count = 0;
  for (size_t v = 0; v < grid.size(); ++v) {
    const auto p = static_cast<VoxelPhase>(grid.phase[v]);
    open[v] = p == VoxelPhase::pore || (p == VoxelPhase::binder && options.binder_is_pore);
    open_count += open[v];
  }
  out.porosity = static_cast<double>(open_count) / std::max<size_t>(1, grid.size());
  out.tau = std::numeric_limits<double>::infinity();
  if (open_count == 0) return out;
  const std::vector<uint8_t> from_in = reached_from(open, nb, axis, 0);
  const std::vector<uint8_t> from_out = reached_from(open, nb, axis, n[axis] - 1);
  std::vector<long> unknown(grid.size(), -1);
  std::vector<size_t> voxel_of;
  for (size_t v = 0; v < grid.size(); ++v)
    if (from_in[v] && from_out[v]) {
      unknown[v] = static_cast<long>(voxel_of.size());
      voxel_of.push_back(v);
    }
  out.unknowns = static_cast<int64_t>(voxel_of.size());
  out.connected_fraction = static_cast<double>(voxel_of.size()) / open_count;
  if (voxel_of.empty()) return out;

  const size_t m = voxel_of.size();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(7 * m);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<long>(m)), guess(static_cast<long>(m));
  for (size_t u = 0; u < m; ++u) {
    const std::array<int, 3> c = coords(voxel_of[u], n);
    double diagonal = 0.0;
    if (c[axis] == 0) {
      diagonal += 2.0;  // inlet face at c = 1, half a voxel away
      rhs[static_cast<long>(u)] += 2.0;
    }
    if (c[axis] == n[axis] - 1) diagonal += 2.0;  // outlet at c = 0
    for (int d = 0; d < 6; ++d) {
      const long w = nb(c, d);
      if (w < 0 || unknown[w] < 0) continue;
      diagonal += 1.0;
      triplets.emplace_back(static_cast<int>(u), static_cast<int>(unknown[w]), -1.0);
    }
    triplets.emplace_back(static_cast<int>(u), static_cast<int>(u), diagonal);
    guess[static_cast<long>(u)] = 1.0 - (c[axis] + 0.5) / n[axis];
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> a(static_cast<long>(m), static_cast<long>(m));
  a.setFromTriplets(triplets.begin(), triplets.end());
  triplets = {};
  Eigen::VectorXd conc;
  auto solve = [&](auto& solver) {
    solver.setTolerance(options.tolerance);
    solver.setMaxIterations(options.max_iterations);
    solver.compute(a);
    conc = solver.solveWithGuess(rhs, guess);
    out.iterations = static_cast<int>(solver.iterations());
    out.residual = solver.error();
  };
  if (options.incomplete_cholesky) {
    Eigen::ConjugateGradient<decltype(a), Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg;
    solve(cg);
  } else {
    Eigen::ConjugateGradient<decltype(a), Eigen::Lower | Eigen::Upper> cg;
    solve(cg);
  }
  double q_in = 0.0, q_out = 0.0;
  for (size_t u = 0; u < m; ++u) {
    const int layer = coords(voxel_of[u], n)[axis];
    if (layer == 0) q_in += 2.0 * (1.0 - conc[static_cast<long>(u)]);
    if (layer == n[axis] - 1) q_out += 2.0 * conc[static_cast<long>(u)];
  }
  const double q = 0.5 * (q_in + q_out);
  const double cross = static_cast<double>(grid.size()) / n[axis];
  out.relative_diffusivity = q * n[axis] / cross;
  out.flux_mismatch = q_in > 0.0 ? std::abs(q_in - q_out) / q_in : 0.0;
  out.tau = out.relative_diffusivity > 0.0 ? out.porosity / out.relative_diffusivity
                                           : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace caldem
