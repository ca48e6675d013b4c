#include "core/analysis/coordination.h"

#include <algorithm>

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

CoordinationStats coordination_of(const ContactNetwork& network, bool with_bonds) {
  CoordinationStats out;
  const size_t n = network.particles.size();
  out.particles = static_cast<int64_t>(n);
  if (n == 0) return out;
  std::vector<std::pair<uint32_t, uint32_t>> links;
  for (const Interaction& c : network.interactions) {
    if (c.kind == Interaction::Kind::boundary) continue;
    if (c.kind == Interaction::Kind::bond && !with_bonds) continue;
    links.emplace_back(std::min(c.a, c.b), std::max(c.a, c.b));
  }
  std::sort(links.begin(), links.end());
  links.erase(std::unique(links.begin(), links.end()), links.end());
  std::vector<int> z(n, 0);
  for (const auto& [a, b] : links) {
    ++z[a];
    ++z[b];
  }
  out.links = static_cast<int64_t>(links.size());
  int material_count = 0;
  for (const ParticleInit& p : network.particles) material_count = std::max(material_count, p.material + 1);
  out.mean_per_material.assign(material_count, 0.0);
  out.particles_per_material.assign(material_count, 0);
  int64_t sum_loaded = 0;
  for (size_t k = 0; k < n; ++k) {
    if (static_cast<size_t>(z[k]) >= out.distribution.size()) out.distribution.resize(z[k] + 1, 0);
    ++out.distribution[z[k]];
    const int m = network.particles[k].material;
    out.mean_per_material[m] += z[k];
    ++out.particles_per_material[m];
    if (z[k] < 2) ++out.rattlers;
    else sum_loaded += z[k];
  }
  for (int m = 0; m < material_count; ++m)
    if (out.particles_per_material[m] > 0) out.mean_per_material[m] /= out.particles_per_material[m];
  out.mean = 2.0 * out.links / static_cast<double>(n);
  const int64_t loaded = out.particles - out.rattlers;
  out.mean_without_rattlers = loaded > 0 ? static_cast<double>(sum_loaded) / loaded : 0.0;
  return out;
}

}  // namespace caldem
