#include "core/geometry/wall.h"

#include <cmath>

namespace caldem {

namespace {
bool stage_over(const WallStage& st, const WallState& w, int64_t step, double time, double dt) {
  if (st.kind == WallStage::Kind::move_to) return w.z == st.target;
  if (st.steps >= 0) return step - w.stage_start_step >= st.steps;
  // A time-bounded stage ends at the first step boundary at or past its duration.
  return time - w.stage_start_time >= st.duration - 0.5 * dt;
}
}  // namespace

bool wall_motion_done(const WallSpec& spec, const WallState& wall) {
  return wall.stage >= spec.stages.size();
}

void advance_wall(const WallSpec& spec, WallState& wall, int64_t step, double time, double dt) {
  while (wall.stage < spec.stages.size() && stage_over(spec.stages[wall.stage], wall, step, time, dt)) {
    ++wall.stage;
    wall.stage_start_step = step;
    wall.stage_start_time = time;
  }
  if (wall.stage >= spec.stages.size()) {
    wall.velocity = 0.0;
    return;
  }
  const WallStage& st = spec.stages[wall.stage];
  switch (st.kind) {
    case WallStage::Kind::velocity:
      wall.velocity = st.velocity;
      wall.z += st.velocity * dt;
      break;
    case WallStage::Kind::hold:
      wall.velocity = 0.0;
      break;
    case WallStage::Kind::move_to: {
      const double gap = st.target - wall.z;
      const double stride = st.speed * dt;
      if (std::abs(gap) <= stride) {
        wall.velocity = gap / dt;
        wall.z = st.target;
      } else {
        wall.velocity = std::copysign(st.speed, gap);
        wall.z += wall.velocity * dt;
      }
      break;
    }
  }
}

}  // namespace caldem
