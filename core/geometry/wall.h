// Plane walls z = const and their motion stages.
#pragma once

#include "core/io/scenario.h"
#include "core/model/state.h"

namespace caldem {

// Moves the wall by one step of length dt along its stages: a stage at a set
// velocity lasts its steps or time; move_to runs at its speed until the target
// is reached (the last step lands on it exactly); after the last stage the wall
// stays where it is. `step` and `time` are the values before this step.
void advance_wall(const WallSpec& spec, WallState& wall, int64_t step, double time, double dt);

// True once the wall has passed all its stages.
bool wall_motion_done(const WallSpec& spec, const WallState& wall);

}  // namespace caldem
