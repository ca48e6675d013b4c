#include "core/analysis/overlaps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/geometry/tools.h"

namespace caldem {

const std::vector<double>& overlap_census_fractions() {
  static const std::vector<double> f = {0.1, 0.25, 0.5, 0.75, 0.95, 1.0};
  return f;
}

namespace {

void count(double ratio, std::vector<int64_t>& over) {
  const std::vector<double>& f = overlap_census_fractions();
  for (size_t i = 0; i < f.size() && ratio > f[i]; ++i) ++over[i];
}

}  // namespace

OverlapCensus overlap_census(const Scenario& sc, const State& st) {
  const ParticleArrays& p = st.particles;
  const PairArrays& pairs = st.pairs;
  const size_t nf = overlap_census_fractions().size();
  OverlapCensus c;
  c.step = st.step;
  c.pairs_over.assign(nf, 0);
  c.surface_over.assign(nf, 0);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double overlap = pair_overlap(st, k, sc.box_x, sc.box_y);
    if (overlap <= 0.0) continue;
    const double ratio = overlap / std::min(p.radius[pairs.i[k]], p.radius[pairs.j[k]]);
    c.largest_pair_ratio = std::max(c.largest_pair_ratio, ratio);
    count(ratio, c.pairs_over);
  }
  auto surface = [&c](double overlap, double r) {
    if (overlap <= 0.0) return;
    c.largest_surface_ratio = std::max(c.largest_surface_ratio, overlap / r);
    count(overlap / r, c.surface_over);
  };
  for (size_t w = 0; w < sc.walls.size() && w < st.walls.size(); ++w)
    for (size_t k = 0; k < p.size(); ++k)
      surface(p.radius[k] - sc.walls[w].normal_sign * (p.position[k].z - st.walls[w].z), p.radius[k]);
  // Tools as the engine meets them (tool_contact).
  for (size_t t = 0; t < sc.tools.size() && t < st.tools.size(); ++t) {
    const ToolSpec& spec = sc.tools[t];
    const ToolState tool = tool_state_at(spec, st.tools[t].z);
    for (size_t k = 0; k < p.size(); ++k) {
      double dx = 0.0;
      const ToolContact tc =
          tool_contact(spec, tool, p.position[k], p.radius[k], p.image[k][0], sc.box_x, sc.box_y, &dx);
      surface(tc.overlap, p.radius[k]);
    }
  }
  return c;
}

}  // namespace caldem
