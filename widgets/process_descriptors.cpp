#include "widgets/process_descriptors.h"

#include <limits>

namespace caldem::widgets {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

const std::vector<ProcessStageDesc>& process_stage_kinds() {
  static const std::vector<ProcessStageDesc> kinds = {
      {"velocity", "move at a velocity", "The wall moves along z at a constant velocity (negative: down).",
       {{"velocity", dim::velocity, "m/s", -1.0, -inf, inf, true, true, "wall velocity along z"}}},
      {"move_to", "move to a position", "The wall moves at a speed until it reaches the target height.",
       {{"move_to", dim::length, "um", 50e-6, -inf, inf, true, true, "target height of the wall"},
        {"speed", dim::velocity, "m/s", 0.5, 0.0, inf, false, true, "speed of approach"}}},
      {"hold", "hold", "The wall stays where it is.", {}, true},
  };
  return kinds;
}

const ProcessStageDesc* find_process_stage(const std::string& kind) {
  for (const ProcessStageDesc& d : process_stage_kinds())
    if (d.kind == kind) return &d;
  return nullptr;
}

const ParamDesc& stage_steps_param() {
  static const ParamDesc p{"steps", dim::none, "-", 1000, 1, inf, true, true, "duration in steps"};
  return p;
}

const ParamDesc& stage_time_param() {
  static const ParamDesc p{"time", dim::time, "us", 10e-6, 0, inf, false, true, "duration in simulated time"};
  return p;
}

}  // namespace caldem::widgets
