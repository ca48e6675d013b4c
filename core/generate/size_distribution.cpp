#include "core/generate/size_distribution.h"

#include <cmath>
#include <stdexcept>

namespace caldem {
namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Inverse of the standard normal CDF by bisection: only called at set-up.
double normal_quantile(double p) {
  double lo = -12.0, hi = 12.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (normal_cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double LogNormal::quantile(double p) const { return std::exp(mu + sigma * normal_quantile(p)); }

LogNormal fit_log_normal(double x10, double x50, double x90) {
  if (!(x10 > 0.0 && x10 < x50 && x50 < x90))
    throw std::invalid_argument("quantiles must satisfy 0 < x10 < x50 < x90");
  // Minimise sum_k (ln x_k - mu - sigma z_k)^2 over the three quantiles; z50 = 0
  // and z10 = -z90, so the normal equations decouple.
  const double z = normal_quantile(0.9);
  const double l10 = std::log(x10), l50 = std::log(x50), l90 = std::log(x90);
  LogNormal d;
  d.mu = (l10 + l50 + l90) / 3.0;
  d.sigma = (l90 - l10) / (2.0 * z);
  return d;
}

std::vector<SizeClass> discretise(const LogNormal& dist, int n) {
  if (n < 1) throw std::invalid_argument("need at least one size class");
  std::vector<SizeClass> out;
  const double s = dist.sigma, mu = dist.mu;
  // E[d^-3; ln d in (a, b)] under q3 = exp(-3 mu + 9 s^2 / 2) (Phi(B + 3 s) - Phi(A + 3 s)),
  // with A, B the standardised bounds.
  for (int c = 0; c < n; ++c) {
    const double A = c == 0 ? -INFINITY : normal_quantile(static_cast<double>(c) / n);
    const double B = c == n - 1 ? INFINITY : normal_quantile(static_cast<double>(c + 1) / n);
    const double mass = normal_cdf(B + 3.0 * s) - normal_cdf(A + 3.0 * s);
    const double mean_inv_cube = std::exp(-3.0 * mu + 4.5 * s * s) * mass * n;
    out.push_back({std::pow(mean_inv_cube, -1.0 / 3.0), 1.0 / n});
  }
  return out;
}

std::vector<SizeClass> classes_from_number_fractions(const std::vector<double>& diameters,
                                                     const std::vector<double>& number_fractions) {
  double total = 0.0;
  for (size_t k = 0; k < diameters.size(); ++k) total += number_fractions[k] * std::pow(diameters[k], 3);
  std::vector<SizeClass> out;
  for (size_t k = 0; k < diameters.size(); ++k)
    out.push_back({diameters[k], number_fractions[k] * std::pow(diameters[k], 3) / total});
  return out;
}

}  // namespace caldem
