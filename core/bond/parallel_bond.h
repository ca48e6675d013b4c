// Solid bonds between particles: the parallel bond of Potyondy and Cundall
// (2004) as used by ge2022 (eqs. 17-26) and the Hertzian-bond model of
// gimenez2018 (eqs. 8-14), one kernel for both.
//
// A bond is a massless cylinder of radius r_b between the centres, with area
// A = pi r_b^2, second moment I = pi r_b^4 / 4 and polar moment J = pi r_b^4 / 2.
// Forces and moments grow by increments from the relative motion
// (gimenez2018 eqs. 8-11, ge2022 eqs. 17-24):
//   dF_n = S_n A v_n dt,  dF_t = S_t A v_t dt,
//   dM_twist = S_t J w_n dt,  dM_bend = S_n I w_t dt,
// S_n, S_t the normal and shear stiffness per area (N/m3). Where the papers'
// letters pair the moments differently (gimenez2018 eqs. 10-11 write S_n J/2
// for the normal and S_t J for the tangential moment; ge2022 eqs. 22-24 print
// k A I), caldem follows beam theory as Potyondy and Cundall do: bending
// resists with E I (S_n I), twisting with G J (S_t J) — note S_n I = S_n J / 2.
// Local non-viscous damping, gimenez2018 eq. 12, per degree of freedom:
// phi = alpha phi' + dphi (alpha = 1: undamped).
// Breakage by beam theory (gimenez2018 eqs. 13-14, ge2022 eqs. 25-26):
//   sigma_n = F_n / A + |M_bend| r_b / I  (tension positive) > tensile strength,
//   sigma_t = |F_t| / A + |M_twist| r_b / J > shear strength;
// then the pair interacts through its contact law alone.
#pragma once

#include <cmath>
#include <numbers>

#include "core/math/vec3.h"

namespace caldem {

struct BondParams {
  double normal_stiffness = 0.0;  // S_n, N/m3
  double shear_stiffness = 0.0;   // S_t, N/m3
  double tensile_strength = 0.0;  // sigma_n max, Pa
  double shear_strength = 0.0;    // sigma_t max, Pa
  double damping = 1.0;           // alpha of gimenez2018 eq. 12, (0, 1]
  double conductivity = 0.0;      // W/(m K), for heat conduction through the bond
  double disk_radius = 0.0;       // m: every bond of the law this radius (schreiner2023 table 9, R^D); 0: its own
};

// What a bond carries between steps: 64 bytes, aligned to a cache line. The
// gather reads the loads of a particle's far ends scattered, and malloc's 16-byte
// alignment put every record across two lines: two misses per bond instead of
// one (7-10 % of a bonded bed's step, docs/performance.md). The size, and so
// the state files' records, are unchanged.
struct alignas(64) BondLoad {
  double normal_force = 0.0;  // N, > 0 in tension
  double twist_moment = 0.0;  // N m, along the bond axis
  Vec3 shear_force;           // N, on i
  Vec3 bending_moment;        // N m, on i
};
static_assert(sizeof(BondLoad) == 64);

struct BondKinematics {
  Vec3 normal;          // unit, centre of i to centre of j
  Vec3 velocity;        // velocity of j relative to i at the bond's middle, m/s
  Vec3 relative_spin;   // omega_j - omega_i, rad/s
  double arm_i, arm_j;  // centre to the bond's middle, m
  double radius;        // r_b, m
  double dt;
};

enum class BondBreak : int { none = 0, tensile = 1, shear = 2 };

// Where a bond's middle lies, from the separation d = x_j - x_i: it divides
// the centre distance in the ratio of the radii (arm_i / arm_j = r_i / r_j).
struct BondGeometry {
  Vec3 normal;          // unit, centre of i to centre of j
  double arm_i, arm_j;  // centre to the bond's middle, m
};

inline BondGeometry bond_geometry(const Vec3& d, double r_i, double r_j) {
  const double dist = norm(d);
  const double arm_i = dist * r_i / (r_i + r_j);
  return {d * (1.0 / dist), arm_i, dist - arm_i};
}

// The force on i and the torques on both ends of a bond carrying `load`
// (gimenez2018 eqs. 8-11 summed: F = F_n n + F_t on i, j gets -F; the
// moments M = M_twist n + M_bend on i, -M on j, plus each end's arm times the
// shear force). evaluate_bond takes its result from here, and so does anyone
// who needs a bond's force after the pass (the gather at j's end, outputs):
// the engine does not store it, the load and positions give the same bits.
struct BondEnds {
  Vec3 force_on_i, torque_on_i, torque_on_j;
};

inline BondEnds bond_ends(const Vec3& normal, double arm_i, double arm_j, const BondLoad& load) {
  const Vec3 moment = load.twist_moment * normal + load.bending_moment;
  return {load.normal_force * normal + load.shear_force, cross(arm_i * normal, load.shear_force) + moment,
          cross(arm_j * normal, load.shear_force) - moment};
}

struct BondResult {
  Vec3 force_on_i, torque_on_i, torque_on_j;
  double sigma_n = 0.0, sigma_t = 0.0;  // Pa
  BondBreak broke = BondBreak::none;
};

// Written without data-dependent branches (selects), so that the engine's
// batched bond loop vectorises across bonds.
inline void rotate_into_plane(Vec3& v, const Vec3& n) {
  const double before = norm2(v);
  v -= dot(v, n) * n;
  const double after = norm2(v);
  v *= after > 0.0 ? std::sqrt(before / after) : 1.0;
}

inline BondResult evaluate_bond(const BondKinematics& b, const BondParams& p, BondLoad& load) {
  const double r = b.radius;
  const double area = std::numbers::pi * r * r;
  const double inertia = 0.25 * std::numbers::pi * r * r * r * r;
  const double polar = 2.0 * inertia;
  const double v_n = dot(b.velocity, b.normal);
  const Vec3 v_t = b.velocity - v_n * b.normal;
  const double w_n = dot(b.relative_spin, b.normal);
  const Vec3 w_t = b.relative_spin - w_n * b.normal;
  const double a = p.damping;

  rotate_into_plane(load.shear_force, b.normal);
  rotate_into_plane(load.bending_moment, b.normal);
  load.normal_force = a * load.normal_force + p.normal_stiffness * area * v_n * b.dt;
  load.shear_force = a * load.shear_force + (p.shear_stiffness * area * b.dt) * v_t;
  load.twist_moment = a * load.twist_moment + p.shear_stiffness * polar * w_n * b.dt;
  load.bending_moment = a * load.bending_moment + (p.normal_stiffness * inertia * b.dt) * w_t;

  BondResult out;
  const BondEnds ends = bond_ends(b.normal, b.arm_i, b.arm_j, load);
  out.force_on_i = ends.force_on_i;
  out.torque_on_i = ends.torque_on_i;
  out.torque_on_j = ends.torque_on_j;
  out.sigma_n = load.normal_force / area + norm(load.bending_moment) * r / inertia;
  out.sigma_t = norm(load.shear_force) / area + std::abs(load.twist_moment) * r / polar;
  out.broke = out.sigma_n > p.tensile_strength ? BondBreak::tensile
              : out.sigma_t > p.shear_strength  ? BondBreak::shear
                                                : BondBreak::none;
  return out;
}

}  // namespace caldem
