// Edinburgh elasto-plastic adhesive (EEPA) contact law, ge2022 eqs. 3-16 with
// the parameters of schreiner2023 tables 6-8; branches after Thakur et al. 2014.
//
// Reading of the branches (ge2022 eq. 4 is terse): with fixed delta_p the
// hysteretic force is the continuous function
//   f_hys = f0 + max(-k_adh delta^X, min(k1 delta^n, k2 (delta^n - delta_p^n)))
// i.e. the loading curve f0 + k1 delta^n while k2 (delta^n - delta_p^n) >= k1 delta^n,
// the unloading/reloading line of slope k2 below it, and the adhesive branch
// f0 - k_adh delta^X under both. delta_p^n = lambda_p delta^n is updated only on the
// loading curve (k2 = k1 / (1 - lambda_p), eq. 6), so unloading and reloading
// retrace the same line and the contact keeps its plastic overlap.
// k_adh is a parameter, or, when left 0, is derived from the surface energy
// as in Thakur et al. 2014 / Morrissey 2013: the unloading line meets the JKR
// pull-off force f_min = f0 - 3/2 pi dgamma R* at delta_min^n = delta_p^n + (f_min - f0)/k2,
// and k_adh = (f0 - f_min) / delta_min^X, so the adhesive branch passes through
// (delta_min, f_min) and returns to f0 at separation.
// Loading stiffness (eq. 5): k1 = E* R* / 2 for n = 1 (eq. 5 as printed,
// 2 E* R* / 4), k1 = 4/3 E* sqrt(R*) for n > 1. Damping (eqs. 7-8):
// beta_n = 2 zeta sqrt(m* k) with k = k1 for n = 1 and the tangent stiffness
// n k1 delta^(n-1) for n > 1. Tangential stiffness (eq. 12): zeta_tm k1 for
// n = 1, zeta_tm 8 G* sqrt(R* delta) for n > 1, incremental (eqs. 10-11) with
// its dashpot (eqs. 13-14) and the Coulomb limit mu |f_hys + k_adh delta^X - f0|
// (eq. 15). Rolling friction mu_r |f_hys| (eq. 16).
#pragma once

#include <cmath>
#include <numbers>

#include "core/contact/contact_types.h"
#include "core/contact/tangential.h"
#include "core/model/material.h"

namespace caldem {

struct EepaInput {
  double restitution = 0.5;
  double friction = 0.4;
  double rolling_friction = 0.0;
  double exponent = 1.5;            // n
  double plasticity_ratio = 0.5;    // lambda_p in [0, 1)
  double pull_off_force = 0.0;      // f0, N
  double surface_energy = 0.0;      // dgamma, J/m2
  double tensile_exponent = 1.5;    // X
  double tangential_stiffness_multiplier = 1.0;  // zeta_tm
  double adhesive_stiffness = 0.0;  // k_adh, N/m^X; 0: from the surface energy
};

struct EepaParams {
  double E_star = 0.0, G_star = 0.0;
  double n = 1.5, lambda_p = 0.5, f0 = 0.0, surface_energy = 0.0, X = 1.5, zeta_tm = 1.0;
  double k_adh = 0.0;
  double zeta = 0.0;  // damping ratio from the restitution (restitution.h)
  double friction = 0.0, rolling_friction = 0.0;
};

EepaParams derive_eepa(const Material& a, const Material& b, const EepaInput& input);

// x^e for the exponents the papers use (n, X = 1 or 1.5, ge2022 table 3 and
// schreiner2023 table 7) without a call to pow, which costs as much as the
// rest of the contact; any other exponent goes to pow. Exact to rounding.
inline double eepa_power(double x, double e) {
  if (e == 1.5) return x * std::sqrt(x);
  if (e == 1.0) return x;
  if (e == 0.5) return std::sqrt(x);
  if (e == 2.0) return x * x;
  return std::pow(x, e);
}

inline double eepa_k1(const EepaParams& p, double R_star) {
  return p.n == 1.0 ? 0.5 * p.E_star * R_star : (4.0 / 3.0) * p.E_star * std::sqrt(R_star);
}

// The hysteretic force for overlap delta with the stored delta_p^n (updated on
// the loading curve), and the k_adh in force. Split out for tests and analysis.
inline double eepa_hysteretic_force(const EepaParams& p, double R_star, double overlap, double& plastic_overlap_n,
                                    double& k_adh_out) {
  const double k1 = eepa_k1(p, R_star);
  const double k2 = k1 / (1.0 - p.lambda_p);
  const double dn = eepa_power(overlap, p.n);
  const double load = k1 * dn;
  double unload = k2 * (dn - plastic_overlap_n);
  if (unload >= load) {
    plastic_overlap_n = p.lambda_p * dn;
    unload = load;
  }
  double k_adh = p.k_adh;
  if (k_adh == 0.0 && p.surface_energy > 0.0) {
    const double pull = 1.5 * std::numbers::pi * p.surface_energy * R_star;  // f0 - f_min
    const double dmin_n = plastic_overlap_n - pull / k2;
    if (dmin_n > 0.0) k_adh = pull / eepa_power(dmin_n, p.X / p.n);
  }
  k_adh_out = k_adh;
  const double adhesive = -k_adh * eepa_power(overlap, p.X);
  return p.f0 + std::max(adhesive, std::min(load, unload));
}

// kRolling = false when rolling_friction is 0 (tangential.h).
template <bool kRolling = true>
inline ContactForce evaluate(const ContactKinematics& c, const EepaParams& p, ContactHistory& h) {
  ContactForce out{};
  double k_adh = 0.0;
  const double f_hys = eepa_hysteretic_force(p, c.R_star, c.overlap, h.plastic_overlap_n, k_adh);
  const double k1 = eepa_k1(p, c.R_star);
  const double k_damp = p.n == 1.0 ? k1 : p.n * k1 * eepa_power(c.overlap, p.n - 1.0);
  const double v_n = dot(c.velocity, c.normal);  // > 0 when separating
  const double f_n = f_hys - 2.0 * p.zeta * std::sqrt(c.m_star * k_damp) * v_n;
  out.normal_force = f_n;
  out.force_on_i = -f_n * c.normal;

  const double k_t = p.zeta_tm * (p.n == 1.0 ? k1 : 8.0 * p.G_star * std::sqrt(c.R_star * c.overlap));
  const double adhesive = k_adh * eepa_power(c.overlap, p.X);
  const double f_limit = p.friction * std::abs(f_hys + adhesive - p.f0);
  add_tangential_and_rolling<kRolling>(c, v_n, k_t, 2.0 * p.zeta * std::sqrt(c.m_star * k_t), f_limit,
                             p.rolling_friction * std::abs(f_hys), h, out);
  return out;
}

}  // namespace caldem
