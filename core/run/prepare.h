// Makes a loaded scenario ready to run: a scenario that describes an
// electrode (`electrode:`) but lists no particles gets its structure built
// here (generate/electrode_builder.h), with its binder bonds, and then its
// process set up on that structure (process/process.h). `caldem run` and the
// GUI's Generate both call it, so a recipe-only scenario runs the same in both.
#pragma once

#include <iosfwd>

#include "core/generate/electrode_builder.h"
#include "core/generate/growth_packing.h"
#include "core/model/scenario.h"

namespace caldem {

// What a run of a built structure starts from: the element repeated
// repeat_x times along x (the box with it) and its bonds, which are dropped
// when no contact entry names a bond law (bonds carry load only through a
// law, and the engine refuses bonds without one). `caldem generate` writes
// the same bed into the scenario it writes, so that scenario runs as the
// recipe does.
struct RunBed {
  std::vector<ParticleInit> particles;
  std::vector<BondInit> bonds;
  double box_x = 0.0;
  bool bonds_dropped = false;  // the structure has bonds, but no law would carry them
};
RunBed run_bed(const Scenario& s, const ElectrodeStructure& e);

// Whether a contact entry names a bond law (without one, run_bed drops the bonds).
bool names_a_bond_law(const Scenario& s);
// Drops the bed's bonds (and says so in bonds_dropped) when `s` names no bond law.
void drop_bonds_without_a_law(const Scenario& s, RunBed& bed);

// A recipe-only scenario `s` (as loaded: no particles, no process set up) on
// a bed built for it: its particles, bonds and box, and the process set up on
// them. prepare_scenario ends with it; the GUI's Reset puts the edited
// scenario on the structure Generate built with it.
void place_on_bed(Scenario& s, RunBed bed);

// Returns true when it generated the structure. With `progress`, the build
// reports how far it is and throws BuildCancelled when it is cancelled; the
// scenario is then left as it was.
bool prepare_scenario(Scenario& s, const BuildProgress& progress);
bool prepare_scenario(Scenario& s, std::ostream* log = nullptr);

}  // namespace caldem
