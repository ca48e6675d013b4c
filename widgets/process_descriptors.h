// What a process stage is made of, described like the contact models (name,
// help, parameters with units, defaults and ranges), so the process editor is
// built from descriptions and needs no code per process. Today's processes are
// the stages of a wall's motion (scenario `walls[i].motion`); when core grows a
// process registry (issue 7: compaction to a pressure, nanoindentation, the
// roll), its rows are added to process_stage_kinds() and appear in the editor.
#pragma once

#include <string>
#include <vector>

#include "core/contact/registry.h"

namespace caldem::widgets {

struct ProcessStageDesc {
  std::string kind;   // the key that selects it in a stage map, e.g. "velocity"
  std::string label;  // as the editor shows it
  std::string help;
  std::vector<ParamDesc> params;  // the first one is written under `kind`
  bool kind_is_flag = false;      // `hold: true` rather than `hold: <value>`
};

const std::vector<ProcessStageDesc>& process_stage_kinds();
const ProcessStageDesc* find_process_stage(const std::string& kind);

// A stage ends after `steps`, or after `time` when the file gives a time.
const ParamDesc& stage_steps_param();
const ParamDesc& stage_time_param();

}  // namespace caldem::widgets
