#include "core/process/analysis.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace caldem {

IndentationWork indentation_work(const std::vector<double>& depth, const std::vector<double>& force) {
  IndentationWork w;
  if (depth.size() < 2) return w;
  const size_t peak = static_cast<size_t>(std::max_element(depth.begin(), depth.end()) - depth.begin());
  w.h_max = depth[peak];
  for (size_t k = 0; k <= peak; ++k) w.f_max = std::max(w.f_max, force[k]);
  for (size_t k = 1; k <= peak; ++k) w.w_tot += 0.5 * (force[k] + force[k - 1]) * (depth[k] - depth[k - 1]);
  // Unloading: from the peak until the force first reaches zero (interpolated).
  w.h_f = depth.back();
  for (size_t k = peak + 1; k < depth.size(); ++k) {
    const double f0 = std::max(force[k - 1], 0.0), f1 = force[k];
    if (f1 <= 0.0) {
      const double t = f0 > 0.0 ? f0 / (f0 - f1) : 0.0;
      const double h_zero = depth[k - 1] + t * (depth[k] - depth[k - 1]);
      w.w_el += 0.5 * f0 * (depth[k - 1] - h_zero);
      w.h_f = h_zero;
      break;
    }
    w.w_el += 0.5 * (f0 + f1) * (depth[k - 1] - depth[k]);
  }
  w.w_pl = w.w_tot - w.w_el;
  if (w.w_tot > 0.0) {
    w.el_ratio = w.w_el / w.w_tot;
    w.pl_ratio = w.w_pl / w.w_tot;
  }
  return w;
}

KawakitaFit fit_kawakita(const std::vector<double>& pressure, const std::vector<double>& compression) {
  KawakitaFit fit;
  std::vector<double> P, C;
  for (size_t k = 0; k < pressure.size(); ++k)
    if (pressure[k] > 0.0 && compression[k] > 0.0) {
      P.push_back(pressure[k]);
      C.push_back(compression[k]);
    }
  const size_t n = P.size();
  if (n < 3) return fit;
  // Linear start: P/C = (1/a) P + b/a.
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd y(n);
  for (size_t k = 0; k < n; ++k) {
    A(k, 0) = P[k];
    A(k, 1) = 1.0;
    y(k) = P[k] / C[k];
  }
  const Eigen::Vector2d lin = A.colPivHouseholderQr().solve(y);
  if (!(lin(0) > 0.0)) return fit;
  double a = 1.0 / lin(0), b = std::max(lin(1) * a, 1e-12 * P.back());
  // Gauss-Newton on the residuals C - aP/(b+P), in log b for positivity.
  for (int it = 0; it < 50; ++it) {
    Eigen::MatrixXd J(n, 2);
    Eigen::VectorXd r(n);
    for (size_t k = 0; k < n; ++k) {
      const double d = b + P[k];
      r(k) = C[k] - a * P[k] / d;
      J(k, 0) = P[k] / d;                  // -dr/da
      J(k, 1) = -a * P[k] * b / (d * d);   // -dr/dlog b
    }
    const Eigen::Vector2d step = (J.transpose() * J).ldlt().solve(J.transpose() * r);
    if (!step.allFinite()) break;
    a += step(0);
    b *= std::exp(std::clamp(step(1), -2.0, 2.0));
    if (std::abs(step(0)) < 1e-12 * std::abs(a) && std::abs(step(1)) < 1e-12) break;
  }
  double mean = 0.0;
  for (double c : C) mean += c / n;
  double ss_res = 0.0, ss_tot = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double e = C[k] - a * P[k] / (b + P[k]);
    ss_res += e * e;
    ss_tot += (C[k] - mean) * (C[k] - mean);
  }
  fit.a = a;
  fit.b = b;
  fit.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0;
  fit.ok = std::isfinite(a) && std::isfinite(b);
  return fit;
}

double inertial_number(double tool_speed, double bed_height, double mean_diameter, double density, double pressure) {
  if (!(pressure > 0.0) || !(bed_height > 0.0)) return 0.0;
  return std::abs(tool_speed) / bed_height * mean_diameter * std::sqrt(density / pressure);
}

double solid_volume(const Engine& engine) {
  const ParticleArrays& p = engine.state().particles;
  const PairArrays& pairs = engine.state().pairs;
  double v = 0.0;
  for (size_t k = 0; k < p.size(); ++k) v += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[k], 3);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double delta = pair_overlap(engine.state(), k, engine.scenario().box_x, engine.scenario().box_y);
    if (delta <= 0.0) continue;
    const double r1 = p.radius[pairs.i[k]], r2 = p.radius[pairs.j[k]];
    const double d = r1 + r2 - delta;
    // Cap heights of the lens: h1 = (r2^2 - (r1 - d)^2) / 2d, and likewise.
    const double h1 = (r2 * r2 - (r1 - d) * (r1 - d)) / (2.0 * d);
    const double h2 = (r1 * r1 - (r2 - d) * (r2 - d)) / (2.0 * d);
    v -= std::numbers::pi * h1 * h1 * (3.0 * r1 - h1) / 3.0 + std::numbers::pi * h2 * h2 * (3.0 * r2 - h2) / 3.0;
  }
  return v;
}

double bed_top(const Engine& engine) {
  const ParticleArrays& p = engine.state().particles;
  double top = 0.0;
  for (size_t k = 0; k < p.size(); ++k) top = std::max(top, p.position[k].z + p.radius[k]);
  return top;
}

}  // namespace caldem
