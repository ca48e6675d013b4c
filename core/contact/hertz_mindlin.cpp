#include "core/contact/hertz_mindlin.h"

#include <cmath>

#include "core/contact/restitution.h"

namespace caldem {

HertzMindlinParams derive_hertz_mindlin(const Material& a, const Material& b,
                                        const HertzMindlinInput& input) {
  HertzMindlinParams p;
  auto compliance = [](const Material& m) {
    return (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
  };
  auto shear_compliance = [](const Material& m) {
    return 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus;
  };
  p.E_star = 1.0 / (compliance(a) + compliance(b));
  p.G_star = 1.0 / (shear_compliance(a) + shear_compliance(b));
  p.eta_n = hertz_damping_prefactor(input.restitution);
  p.eta_t = 2.0 * linear_damping_ratio(input.restitution);
  p.friction = input.friction;
  p.rolling_friction = input.rolling_friction;
  p.damp_n = p.eta_n * std::sqrt(2.0 * p.E_star);
  p.damp_t = p.eta_t * std::sqrt(8.0 * p.G_star);
  return p;
}

}  // namespace caldem
