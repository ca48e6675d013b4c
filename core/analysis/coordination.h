// Coordination number: contacts (centre distance below the radius sum) per particle.
#pragma once

#include <cstdint>
#include <vector>

#include "core/io/scenario.h"

namespace caldem {

struct Coordination {
  double mean = 0.0;       // 2 x contacts / particles
  int64_t contacts = 0;
  int64_t rattlers = 0;    // particles without a contact (walls not counted)
};

// Pairs with centre distance below ratio x (r_a + r_b) count as contacts (ratio 1: touching).
Coordination coordination_number(const std::vector<ParticleInit>& spheres, double box_x, double box_y,
                                 double ratio = 1.0);

}  // namespace caldem
