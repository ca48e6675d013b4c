// Tools other than plane walls: the flat punch of nanoindentation
// (gimenez2018 §2, schreiner2023 §2.2) and the calender roll segment
// (schreiner2023 §5.2). Each meets a sphere at the closest point of its
// surface; the contact law is that of the pair (particle material, tool material).
#pragma once

#include <cmath>
#include <string>

#include "core/math/vec3.h"

namespace caldem {

struct ToolSpec {
  enum class Kind { punch, roll };
  Kind kind = Kind::punch;
  std::string name;
  int material = 0;
  // Punch: a solid cylinder of `radius` with its axis vertical through
  // (axis_x, axis_y), its flat face at `z` and the body above it.
  // Roll: a cylinder of `radius` with its axis along y at (axis_x, z + radius):
  // `z` is its lowest point, i.e. the roll gap above the collector.
  double radius = 0.0;
  double axis_x = 0.0, axis_y = 0.0;
  double z = 0.0;
  // Motion: the punch moves along z and the roll along x (line speed), each
  // through the stages of its process (process/); the roll also turns at
  // angular_velocity about +y.
  double angular_velocity = 0.0;  // rad/s
  bool rigid = false;             // infinitely stiff, as WallSpec::rigid
};

struct ToolState {
  double x = 0.0, z = 0.0;  // axis_x and the face / lowest point, now
  double velocity_x = 0.0, velocity_z = 0.0;
  Vec3 force;  // of the particles on the tool, N
};

struct ToolContact {
  double overlap = 0.0;  // > 0 when touching, m
  Vec3 normal;           // unit, from the particle's centre towards the tool
  Vec3 point;            // contact point on the tool surface, m
};

// Closest-point contact of a sphere (centre c, radius r) with the tool.
// `dx` is the horizontal offset of the centre from the tool axis in x after
// the periodic minimum image; the caller supplies it.
inline ToolContact punch_contact(const ToolSpec& t, const ToolState& s, const Vec3& c, double r, double dx, double dy) {
  ToolContact out;
  // Closest point of the solid cylinder {rho <= R, z >= face}.
  const double rho = std::sqrt(dx * dx + dy * dy);
  double qx = dx, qy = dy;
  if (rho > t.radius) {
    qx *= t.radius / rho;
    qy *= t.radius / rho;
  }
  const double qz = std::max(c.z, s.z);
  const Vec3 d{qx - dx, qy - dy, qz - c.z};  // centre -> closest point
  const double dist = norm(d);
  if (dist >= r) return out;
  if (dist > 0.0) {
    out.normal = d * (1.0 / dist);
    out.overlap = r - dist;
  } else {  // the centre is inside the punch: push it out through the face
    out.normal = {0.0, 0.0, 1.0};
    out.overlap = r + (c.z - s.z);
  }
  out.point = c + out.normal * (r - out.overlap);
  return out;
}

inline ToolContact roll_contact(const ToolSpec& t, const ToolState& s, const Vec3& c, double r, double dx) {
  ToolContact out;
  const double axis_z = s.z + t.radius;
  const Vec3 d{dx, 0.0, c.z - axis_z};  // axis -> centre, in the x-z plane
  const double dist = std::sqrt(d.x * d.x + d.z * d.z);
  const double overlap = r - (dist - t.radius);
  if (overlap <= 0.0 || dist <= 0.0) return out;
  out.overlap = overlap;
  out.normal = d * (-1.0 / dist);  // towards the axis
  out.point = c + out.normal * (r - overlap);
  return out;
}

// Where the tool stands: the one coordinate its process moves (WallState::z
// holds it) is the roll's axis x or the punch's face height.
inline ToolState tool_state_at(const ToolSpec& t, double moved) {
  const bool roll = t.kind == ToolSpec::Kind::roll;
  ToolState s;
  s.x = roll ? moved : t.axis_x;
  s.z = roll ? t.z : moved;
  return s;
}

// The contact of a sphere with the tool as every caller meets it (the engine,
// the decomposed run, the overlap census). The punch is centred in the cell
// and narrower than it, so a particle meets its nearest periodic image. The
// roll passes once over the cell and its nip is often longer than the cell:
// it has no images and meets the particle at its unwrapped x (`image_x`
// periodic images of `lx`), so a particle it pushes ahead across the boundary
// stays ahead of it instead of reappearing under it. `*dx` gets the centre's
// x offset from the axis as met.
inline ToolContact tool_contact(const ToolSpec& t, const ToolState& s, const Vec3& c, double r, int image_x, double lx,
                                double ly, double* dx) {
  *dx = c.x - s.x;
  if (t.kind == ToolSpec::Kind::roll) {
    *dx += image_x * lx;
    return roll_contact(t, s, c, r, *dx);
  }
  *dx -= lx * std::round(*dx / lx);
  double dy = c.y - t.axis_y;
  dy -= ly * std::round(dy / ly);
  return punch_contact(t, s, c, r, *dx, dy);
}

// The velocity of the tool's surface at contact `tc` of the sphere at `c`
// (met at offset dx): the punch moves along z at `velocity`; the roll moves
// along x at `velocity` and turns about +y, so its surface also has ω × arm.
inline Vec3 tool_surface_velocity(const ToolSpec& t, const ToolState& s, double velocity, const ToolContact& tc,
                                  const Vec3& c, double dx) {
  if (t.kind != ToolSpec::Kind::roll) return {0.0, 0.0, velocity};
  const Vec3 arm{dx + (tc.point.x - c.x), 0.0, tc.point.z - (s.z + t.radius)};
  return Vec3{velocity, 0.0, 0.0} + cross(Vec3{0.0, t.angular_velocity, 0.0}, arm);
}

}  // namespace caldem
