// What every contact law sees and returns. A law is a small struct of derived
// constants plus a stateless evaluate() (see hertz_mindlin.h, the how-to for
// writing a law); the engine instantiates its pair and wall loops per law, so
// there is no virtual call per contact.
#pragma once

#include "core/math/vec3.h"

namespace caldem {

// Geometry and relative motion of one contact, from particle i's side.
struct ContactKinematics {
  Vec3 normal;          // unit vector from the centre of i towards j (or into the wall)
  double overlap;       // > 0 when touching, m
  Vec3 velocity;        // velocity of j relative to i at the contact point, m/s
  Vec3 spin;            // angular velocity of i minus that of j, rad/s
  double arm_i, arm_j;  // distances from the centres to the contact point, m
  double R_star;        // effective radius r_i r_j / (r_i + r_j), m
  double m_star;        // effective mass, kg
  double dt;            // time step, s
};

struct ContactForce {
  Vec3 force_on_i;      // j's force on i (j gets the opposite), N
  Vec3 torque_on_i;     // N m
  Vec3 torque_on_j;     // N m
  double normal_force;  // magnitude of the normal part, N (>= 0 for repulsion)
};

}  // namespace caldem
