#include "core/analysis/thickness.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace caldem {
namespace {

// One strip and one phase of schreiner2023 §5.2; NaN when the strip is empty.
double strip_height(std::vector<double> tops) {
  if (tops.empty()) return NAN;
  std::sort(tops.begin(), tops.end(), std::greater<>());
  size_t first = std::min<size_t>(5, tops.size() - 1);
  while (first + 1 < tops.size() && tops[first] > 1.05 * tops[first + 1]) ++first;
  const size_t last = std::min(tops.size(), first + 5);
  double sum = 0.0;
  for (size_t k = first; k < last; ++k) sum += tops[k];
  return sum / static_cast<double>(last - first);
}

}  // namespace

double thickness_max_top(const std::vector<ParticleInit>& spheres) {
  double top = 0.0;
  for (const ParticleInit& p : spheres) top = std::max(top, p.position.z + p.radius);
  return top;
}

BucketThickness thickness_buckets(const std::vector<ParticleInit>& spheres, double box_x, int buckets,
                                  int binder_material) {
  std::vector<std::vector<double>> binder(buckets), other(buckets);
  for (const ParticleInit& p : spheres) {
    const double x = p.position.x - box_x * std::floor(p.position.x / box_x);
    const int b = std::min(buckets - 1, static_cast<int>(x / box_x * buckets));
    (p.material == binder_material ? binder : other)[b].push_back(p.position.z + p.radius);
  }
  BucketThickness out;
  double sum = 0.0;
  int counted = 0;
  for (int b = 0; b < buckets; ++b) {
    const double h_binder = strip_height(binder[b]), h_other = strip_height(other[b]);
    double h = h_other;
    if (std::isnan(h_other)) h = h_binder;
    else if (!std::isnan(h_binder) && h_binder <= 1.2 * h_other) h = h_binder;
    out.per_bucket.push_back(h);
    if (!std::isnan(h)) {
      sum += h;
      ++counted;
    }
  }
  out.thickness = counted ? sum / counted : 0.0;
  return out;
}

}  // namespace caldem
