// Small scenarios built in code for the physics tests.
#pragma once

#include <string>

#include "core/io/scenario.h"

namespace caldem::test {

inline Material grain() { return {"grain", 2200.0, 1.0e9, 0.3}; }

// A scenario with one material and one Hertz-Mindlin law, no particles yet.
inline Scenario bare(double restitution, double friction, double box = 1e-3, double rolling = 0.0) {
  Scenario s;
  s.name = "test";
  s.materials = {grain()};
  s.box_x = box;
  s.box_y = box;
  s.contacts.push_back({0, 0, "hertz_mindlin",
                        {{"restitution", restitution}, {"friction", friction}, {"rolling_friction", rolling}}, "", {}});
  s.time_step.rayleigh_fraction = 0.05;
  s.run.steps = 1;
  return s;
}

inline ParticleInit sphere(Vec3 x, double r, Vec3 v = {}, Vec3 w = {}) {
  ParticleInit p;
  p.position = x;
  p.radius = r;
  p.velocity = v;
  p.angular_velocity = w;
  return p;
}

inline WallSpec floor_wall(double z = 0.0) { return {"collector", z, 0, +1, {}}; }

}  // namespace caldem::test
