#include "core/analysis/coordination.h"

#include "core/analysis/sphere_pairs.h"

namespace caldem {

Coordination coordination_number(const std::vector<ParticleInit>& spheres, double box_x, double box_y, double ratio) {
  Coordination c;
  if (spheres.empty()) return c;
  std::vector<int> per_particle(spheres.size(), 0);
  for (const SpherePair& p : close_pairs(spheres, box_x, box_y, ratio)) {
    ++per_particle[p.a];
    ++per_particle[p.b];
    ++c.contacts;
  }
  for (int n : per_particle) c.rattlers += n == 0;
  c.mean = 2.0 * c.contacts / static_cast<double>(spheres.size());
  return c;
}

}  // namespace caldem
