// Hertz-Mindlin contact law: the first law of caldem and the how-to for writing
// one. A law is
//   - an input struct of what the user sets (named, with units, in the registry),
//   - a Params struct of constants derived once per pair of materials,
//   - a History struct of the per-contact slots it carries between steps,
//   - an inline evaluate(kinematics, params, history) -> ContactForce.
// The engine's pair and wall loops are templated on the law.
#pragma once

#include <cmath>

#include "core/contact/contact_types.h"
#include "core/model/material.h"

namespace caldem {

struct HertzMindlinInput {
  double restitution = 0.5;       // coefficient of restitution e, (0, 1]
  double friction = 0.4;          // sliding friction mu, >= 0
  double rolling_friction = 0.0;  // rolling friction mu_r, >= 0 (ge2022 eq. 16)
};

struct HertzMindlinParams {
  double E_star = 0.0;        // 1 / ((1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j), Pa
  double G_star = 0.0;        // 1 / (2(2 - nu_i)(1 + nu_i)/E_i + ...), Pa
  double eta_n = 0.0;         // normal damping prefactor (restitution.h)
  double eta_t = 0.0;         // tangential damping prefactor, 2 zeta (ge2022 eq. 14)
  double friction = 0.0;
  double rolling_friction = 0.0;
};

struct HertzMindlinHistory {
  Vec3 tangential_spring;  // elastic tangential force on i, ge2022 eqs. 10-11
};

HertzMindlinParams derive_hertz_mindlin(const Material& a, const Material& b,
                                        const HertzMindlinInput& input);

// Hertz normal force, viscous damping of Tsuji et al. 1992 (restitution.h),
// Mindlin tangential spring by increments (ge2022 eqs. 9-14) with the Coulomb
// limit (ge2022 eq. 15), and constant-torque rolling friction (ge2022 eq. 16,
// taken on the relative rotation of the pair so that it is frame invariant).
inline ContactForce evaluate(const ContactKinematics& c, const HertzMindlinParams& p,
                             HertzMindlinHistory& h) {
  ContactForce out{};
  const double sqrt_Rd = std::sqrt(c.R_star * c.overlap);
  // Hertz: F = 4/3 E* sqrt(R*) delta^(3/2), tangent stiffness k_n = 2 E* sqrt(R* delta).
  const double f_elastic = (4.0 / 3.0) * p.E_star * sqrt_Rd * c.overlap;
  const double k_n = 2.0 * p.E_star * sqrt_Rd;
  const double v_n = dot(c.velocity, c.normal);  // > 0 when separating
  double f_n = f_elastic - p.eta_n * std::sqrt(c.m_star * k_n) * v_n;
  f_n = f_n > 0.0 ? f_n : 0.0;

  // Mindlin: k_t = 8 G* sqrt(R* delta), ge2022 eq. 12 with zeta_tm = 1.
  const double k_t = 8.0 * p.G_star * sqrt_Rd;
  const Vec3 v_t = c.velocity - v_n * c.normal;
  // Keep the stored spring in the current tangent plane, with its magnitude.
  Vec3 spring = h.tangential_spring;
  const double s_before = norm2(spring);
  spring -= dot(spring, c.normal) * c.normal;
  const double s_after = norm2(spring);
  if (s_after > 0.0) spring *= std::sqrt(s_before / s_after);
  spring += (k_t * c.dt) * v_t;  // the surface of j drags i along v_t

  // Coulomb limit on the whole tangential force (spring + dashpot). When
  // sliding, the force is mu F_n along the trial force and the spring keeps
  // the part that the dashpot does not carry (as LAMMPS's granular styles do),
  // so a contact that slides throughout transmits exactly mu times the normal impulse.
  const Vec3 f_damp = (p.eta_t * std::sqrt(c.m_star * k_t)) * v_t;
  Vec3 f_t = spring + f_damp;
  const double f_limit = p.friction * f_n;
  const double f_t2 = norm2(f_t);
  if (f_t2 > f_limit * f_limit) {
    f_t *= f_limit / std::sqrt(f_t2);
    spring = f_t - f_damp;
  }
  h.tangential_spring = spring;

  out.normal_force = f_n;
  out.force_on_i = f_t - f_n * c.normal;
  // i's contact point is at +arm_i n, j's at -arm_j n; j feels -f_t.
  out.torque_on_i = cross(c.arm_i * c.normal, f_t);
  out.torque_on_j = cross(c.arm_j * c.normal, f_t);

  if (p.rolling_friction > 0.0) {
    const double w = norm(c.spin);
    if (w > 0.0) {
      const Vec3 w_hat = c.spin * (1.0 / w);
      const double m_roll = p.rolling_friction * f_elastic;
      out.torque_on_i -= (m_roll * c.arm_i) * w_hat;
      out.torque_on_j += (m_roll * c.arm_j) * w_hat;
    }
  }
  return out;
}

// Elastic energy stored in the Hertz spring, 8/15 E* sqrt(R*) delta^(5/2), J.
inline double hertz_elastic_energy(double E_star, double R_star, double overlap) {
  return (8.0 / 15.0) * E_star * std::sqrt(R_star) * std::pow(overlap, 2.5);
}

}  // namespace caldem
