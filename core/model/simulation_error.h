// A run that went wrong (NaN, runaway overlap, a particle that left the
// domain): says what, where and when. The run driver writes the outputs of
// the last state and stops (run/runner.h).
#pragma once

#include <stdexcept>

namespace caldem {

struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace caldem
