#include "core/engine/time_step.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace caldem {

double rayleigh_time(const Material& m, double radius) {
  return std::numbers::pi * radius * std::sqrt(m.density / m.shear_modulus()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

double smallest_rayleigh_time(const Scenario& s) {
  double t = std::numeric_limits<double>::infinity();
  for (const ParticleInit& p : s.particles) t = std::min(t, rayleigh_time(s.materials[p.material], p.radius));
  return std::isfinite(t) ? t : 0.0;
}

double resolve_time_step(const Scenario& s) {
  if (s.time_step.fixed > 0.0) return s.time_step.fixed;
  return s.time_step.rayleigh_fraction * smallest_rayleigh_time(s);
}

}  // namespace caldem
