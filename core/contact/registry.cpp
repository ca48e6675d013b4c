#include "core/contact/registry.h"

#include <sstream>

namespace caldem {

std::string ParamDesc::check(double v) const {
  const bool low_ok = min_inclusive ? v >= min : v > min;
  const bool high_ok = max_inclusive ? v <= max : v < max;
  if (low_ok && high_ok) return {};
  std::ostringstream s;
  s << "must be in " << (min_inclusive ? '[' : '(') << min << ", " << max
    << (max_inclusive ? ']' : ')') << ", got " << v;
  return s.str();
}

const std::vector<ContactModelDesc>& contact_models() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const std::vector<ContactModelDesc> models = {
      {"hertz_mindlin",
       "Hertz normal force; Tsuji et al. 1992 damping; Mindlin tangential spring and Coulomb "
       "limit (ge2022 eqs. 9-15); constant-torque rolling friction (ge2022 eq. 16)",
       "Elastic spheres with viscous damping, friction and rolling friction.",
       {
           {"restitution", dim::none, "-", 0.5, 0.0, 1.0, false, true,
            "coefficient of restitution e of a head-on impact"},
           {"friction", dim::none, "-", 0.4, 0.0, inf, true, true, "sliding friction coefficient mu"},
           {"rolling_friction", dim::none, "-", 0.0, 0.0, inf, true, true,
            "rolling friction coefficient mu_r (torque mu_r F_n r)"},
       }},
      {"eepa",
       "Edinburgh elasto-plastic adhesive model, ge2022 eqs. 3-16, Thakur et al. 2014; parameters as in "
       "schreiner2023 tables 6-8",
       "Hysteretic elasto-plastic contact with constant pull-off force and adhesion.",
       {
           {"restitution", dim::none, "-", 0.5, 0.0, 1.0, false, true, "coefficient of restitution e (eq. 8)"},
           {"friction", dim::none, "-", 0.4, 0.0, inf, true, true, "sliding friction mu (eq. 15)"},
           {"rolling_friction", dim::none, "-", 0.0, 0.0, inf, true, true, "rolling friction mu_r (eq. 16)"},
           {"exponent", dim::none, "-", 1.5, 1.0, inf, true, true, "EEPA exponent n (1: linear, 1.5: Hertz-like)"},
           {"plasticity_ratio", dim::none, "-", 0.5, 0.0, 1.0, true, false, "lambda_p = 1 - k1/k2 (eq. 6)"},
           {"pull_off_force", dim::force, "uN", 0.0, -inf, inf, true, true, "constant pull-off force f0 (eq. 4)"},
           {"surface_energy", dim::surface_energy, "J/m2", 0.0, 0.0, inf, true, true,
            "surface energy dgamma: JKR pull-off -3/2 pi dgamma R* sets k_adh"},
           {"tensile_exponent", dim::none, "-", 1.5, 1.0, inf, true, true, "exponent X of the adhesive branch"},
           {"tangential_stiffness_multiplier", dim::none, "-", 1.0, 0.0, inf, false, true,
            "zeta_tm (eq. 12)"},
           {"adhesive_stiffness", dim::none, "N/m^X", 0.0, 0.0, inf, true, true,
            "k_adh; 0 derives it from the surface energy"},
           {"linear_stiffness_factor", dim::none, "-", 0.5, 0.0, inf, false, true,
            "n = 1 only: k1 = factor x E* R* (eq. 5; 0.5 as printed, 2 in LIGGGHTS's Edinburgh model)"},
       }},
  };
  return models;
}

const std::vector<ContactModelDesc>& bond_models() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  auto params = [inf](double alpha) {
    return std::vector<ParamDesc>{
        {"normal_stiffness", dim::stiffness_per_area, "N/m3", 1e14, 0.0, inf, false, true,
         "S_n: normal stiffness per area"},
        {"shear_stiffness", dim::stiffness_per_area, "N/m3", 1e14, 0.0, inf, false, true,
         "S_t: shear stiffness per area"},
        {"tensile_strength", dim::pressure, "MPa", 1e8, 0.0, inf, false, true, "sigma_n max"},
        {"shear_strength", dim::pressure, "MPa", 1e8, 0.0, inf, false, true, "sigma_t max"},
        {"damping", dim::none, "-", alpha, 0.0, 1.0, false, true,
         "alpha of gimenez2018 eq. 12: 1 is undamped, < 1 dissipates"},
        {"conductivity", dim::conductivity, "W/(m K)", 0.0, 0.0, inf, true, true,
         "thermal conductivity of the bond material"},
        {"radius", dim::length, "um", 0.0, 0.0, inf, true, true,
         "bonded disk radius R^D of every bond of this pair (schreiner2023 table 9); 0: the radius each bond was made with"},
    };
  };
  static const std::vector<ContactModelDesc> models = {
      {"hertzian_bond", "gimenez2018 eqs. 8-14 (Potyondy and Cundall 2004), bond radius eq. 7",
       "Binder bridges with local non-viscous damping alpha; pair them with a frictionless hertz_mindlin contact.",
       params(1.0)},
      {"parallel_bond", "ge2022 eqs. 17-26 (Potyondy and Cundall 2004), bond radius eq. 28",
       "Parallel bonds of the carbon-binder phase beside an EEPA or Hertz contact.", params(1.0)},
  };
  return models;
}

const ContactModelDesc* find_bond_model(const std::string& name) {
  for (const ContactModelDesc& m : bond_models())
    if (m.name == name) return &m;
  return nullptr;
}

const ContactModelDesc* find_contact_model(const std::string& name) {
  for (const ContactModelDesc& m : contact_models())
    if (m.name == name) return &m;
  return nullptr;
}

std::map<std::string, double> with_defaults(const ContactModelDesc& model,
                                            std::map<std::string, double> params) {
  for (const ParamDesc& p : model.params) params.try_emplace(p.name, p.default_value);
  return params;
}

}  // namespace caldem
