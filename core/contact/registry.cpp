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
  };
  return models;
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
