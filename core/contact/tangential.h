// The tangential and rolling parts shared by the laws: an incremental
// tangential spring with a dashpot and a Coulomb limit (ge2022 eqs. 9-15) and
// constant-torque rolling friction (ge2022 eq. 16).
#pragma once

#include <cmath>

#include "core/contact/contact_types.h"

namespace caldem {

// Updates h.tangential_spring and adds the tangential force and its torques
// and the rolling torques to `out`.
//   k_t: tangential stiffness, N/m; c_t: dashpot, N s/m; f_limit: Coulomb
//   bound mu |F_n|, N; m_roll: rolling moment magnitude per unit arm, N.
//
// Written without data-dependent branches (selects instead), so that the
// engine's batched force loop vectorises across contacts. kRolling = false
// leaves out the rolling moment, for laws whose rolling friction is zero (the
// moment is then zero and adding it changes no bit but the sign of a zero).
template <bool kRolling = true>
inline void add_tangential_and_rolling(const ContactKinematics& c, double v_n, double k_t, double c_t, double f_limit,
                                       double m_roll, ContactHistory& h, ContactForce& out) {
  const Vec3 v_t = c.velocity - v_n * c.normal;
  // Keep the stored spring in the current tangent plane, with its magnitude.
  Vec3 spring = h.tangential_spring;
  const double s_before = norm2(spring);
  spring -= dot(spring, c.normal) * c.normal;
  const double s_after = norm2(spring);
  spring *= s_after > 0.0 ? std::sqrt(s_before / s_after) : 1.0;
  spring += (k_t * c.dt) * v_t;  // the surface of j drags i along v_t (ge2022 eq. 11)

  // Coulomb limit on the whole tangential force (spring + dashpot). When
  // sliding, the force is mu F_n along the trial force and the spring keeps
  // the part that the dashpot does not carry (as LAMMPS's granular styles do),
  // so a contact that slides throughout transmits exactly mu times the normal impulse.
  const Vec3 f_damp = c_t * v_t;
  Vec3 f_t = spring + f_damp;
  const double f_t2 = norm2(f_t);
  const bool sliding = f_t2 > f_limit * f_limit;
  f_t *= sliding ? f_limit / std::sqrt(f_t2) : 1.0;
  const Vec3 slid = f_t - f_damp;
  h.tangential_spring = {sliding ? slid.x : spring.x, sliding ? slid.y : spring.y, sliding ? slid.z : spring.z};

  out.force_on_i += f_t;
  // i's contact point is at +arm_i n, j's at -arm_j n; j feels -f_t.
  out.torque_on_i += cross(c.arm_i * c.normal, f_t);
  out.torque_on_j += cross(c.arm_j * c.normal, f_t);

  // Rolling: a moment m_roll arm against the relative rotation (zero when
  // there is none, or m_roll = 0).
  if constexpr (!kRolling) return;
  const double w = norm(c.spin);
  const Vec3 w_hat = c.spin * (w > 0.0 ? 1.0 / w : 0.0);
  out.torque_on_i -= (m_roll * c.arm_i) * w_hat;
  out.torque_on_j += (m_roll * c.arm_j) * w_hat;
}

}  // namespace caldem
