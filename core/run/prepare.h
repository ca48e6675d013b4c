// Makes a loaded scenario ready to run: a scenario that describes an
// electrode (`electrode:`) but lists no particles gets its structure built
// here (generate/electrode_builder.h), with its binder bonds, and then its
// process set up on that structure (process/process.h). `caldem run` and the
// GUI's Generate both call it, so a recipe-only scenario runs the same in both.
#pragma once

#include <iosfwd>

#include "core/generate/growth_packing.h"
#include "core/io/scenario.h"

namespace caldem {

// Returns true when it generated the structure. With `progress`, the build
// reports how far it is and throws BuildCancelled when it is cancelled; the
// scenario is then left as it was.
bool prepare_scenario(Scenario& s, const BuildProgress& progress);
bool prepare_scenario(Scenario& s, std::ostream* log = nullptr);

}  // namespace caldem
