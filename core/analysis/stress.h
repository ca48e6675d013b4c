// Stress tensor of the representative volume from the interaction forces,
// ge2022 eq. 38 in its Love-Weber form:
//   sigma_ij = (1/V) sum_c f_i^c l_j^c,
// f^c the force on particle a, l^c = x_a - x_b across the periodic images
// (eq. 38's r_1 F_1 + r_2 F_2 = (r_1 - r_2) F_1 for F_2 = -F_1); a wall or
// tool contact contributes with l from its contact point to the centre.
// Compression is positive. Eq. 38 prints 1/(2V); with 1/V, sigma_zz of a
// column between two plates equals the plate force over the area (tested),
// as Love-Weber requires.
#pragma once

#include <array>
#include <vector>

#include "core/analysis/contact_network.h"

namespace caldem {

using Tensor3 = std::array<std::array<double, 3>, 3>;

struct StressParts {
  bool contacts = true, bonds = true, boundaries = true;
};

// Pa, over network.volume().
Tensor3 stress_tensor(const ContactNetwork& network, StressParts parts = {});

struct StressSlice {
  double z_min = 0.0, z_max = 0.0;
  Tensor3 sigma{};
};
// The volume cut into `slices` equal horizontal slices, through the particle
// stresses sum_c f^c (x_p - x^c): a pair gives half its dyad to the slice of
// each particle's centre, a wall or tool contact all of it to its particle's
// slice; over the slice's volume. The slices sum to the whole.
std::vector<StressSlice> stress_profile(const ContactNetwork& network, int slices, StressParts parts = {});

}  // namespace caldem
