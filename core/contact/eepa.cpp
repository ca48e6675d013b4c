#include "core/contact/eepa.h"

#include "core/contact/hertz_mindlin.h"
#include "core/contact/restitution.h"

namespace caldem {

EepaParams derive_eepa(const Material& a, const Material& b, const EepaInput& input) {
  // The effective moduli are those of Hertz-Mindlin.
  const HertzMindlinParams hm = derive_hertz_mindlin(a, b, HertzMindlinInput{input.restitution, 0.0, 0.0});
  EepaParams p;
  p.E_star = hm.E_star;
  p.G_star = hm.G_star;
  p.n = input.exponent;
  p.lambda_p = input.plasticity_ratio;
  p.f0 = input.pull_off_force;
  p.surface_energy = input.surface_energy;
  p.X = input.tensile_exponent;
  p.zeta_tm = input.tangential_stiffness_multiplier;
  p.k_adh = input.adhesive_stiffness;
  p.k1_linear = input.linear_stiffness_factor;
  p.zeta = linear_damping_ratio(input.restitution);
  p.friction = input.friction;
  p.rolling_friction = input.rolling_friction;
  p.half_whole = eepa_half_whole(p.n) && eepa_half_whole(p.X) && eepa_half_whole(p.n - 1.0) &&
                 eepa_half_whole(p.X / p.n);
  return p;
}

}  // namespace caldem
