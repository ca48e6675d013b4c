#include "core/analysis/fits.h"

#include <cmath>

namespace caldem {

// ge2022 §3.3: tau = a eps^b, least squares in log-log.
BruggemanFit fit_bruggeman(const std::vector<double>& porosity, const std::vector<double>& tortuosity) {
  BruggemanFit fit;
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  std::vector<double> xs, ys;
  for (size_t k = 0; k < porosity.size() && k < tortuosity.size(); ++k) {
    if (!(porosity[k] > 0.0) || !(tortuosity[k] > 0.0) || !std::isfinite(tortuosity[k])) continue;
    const double x = std::log(porosity[k]), y = std::log(tortuosity[k]);
    xs.push_back(x);
    ys.push_back(y);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = static_cast<double>(xs.size());
  fit.points = static_cast<int>(xs.size());
  const double det = n * sxx - sx * sx;
  if (xs.size() < 2 || !(std::abs(det) > 1e-300)) return fit;
  fit.b = (n * sxy - sx * sy) / det;
  const double ln_a = (sy - fit.b * sx) / n;
  fit.a = std::exp(ln_a);
  double ss_res = 0.0, ss_tot = 0.0;
  for (size_t k = 0; k < xs.size(); ++k) {
    const double r = ys[k] - (ln_a + fit.b * xs[k]);
    ss_res += r * r;
    ss_tot += (ys[k] - sy / n) * (ys[k] - sy / n);
  }
  fit.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
  fit.ok = true;
  return fit;
}

}  // namespace caldem
