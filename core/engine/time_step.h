// The time step: given, or a fraction of the Rayleigh time of the smallest particle.
#pragma once

#include "core/io/scenario.h"

namespace caldem {

// Smallest Rayleigh time over the particles (material.h), s; 0 without particles.
double smallest_rayleigh_time(const Scenario& s);

// The step the scenario asks for, s. A given step larger than the smallest
// Rayleigh time is unstable for Hertz contacts: the caller reports it.
double resolve_time_step(const Scenario& s);

}  // namespace caldem
