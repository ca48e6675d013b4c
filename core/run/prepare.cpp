#include "core/run/prepare.h"

#include "core/process/process.h"

namespace caldem {

RunBed run_bed(const Scenario& s, const ElectrodeStructure& e) {
  RunBed bed;
  bed.particles = e.particles;
  bed.box_x = s.box_x;
  for (const Bond& b : e.bonds) bed.bonds.push_back({b.a, b.b, b.radius});
  const int copies = s.electrode ? s.electrode->repeat_x : 1;
  if (copies > 1) {
    repeat_along_x(bed.particles, bed.bonds, bed.box_x, copies);
    bed.box_x *= copies;
  }
  drop_bonds_without_a_law(s, bed);
  return bed;
}

void drop_bonds_without_a_law(const Scenario& s, RunBed& bed) {
  if (names_a_bond_law(s) || bed.bonds.empty()) return;
  bed.bonds.clear();
  bed.bonds_dropped = true;
}

bool names_a_bond_law(const Scenario& s) {
  for (const ContactSpec& c : s.contacts)
    if (!c.bond_model.empty()) return true;
  return false;
}

void place_on_bed(Scenario& s, RunBed bed) {
  s.particles = std::move(bed.particles);
  s.bonds = std::move(bed.bonds);
  s.box_x = bed.box_x;
  set_up_process(s.process, s);
}

bool prepare_scenario(Scenario& s, const BuildProgress& progress) {
  if (!s.particles.empty() || !s.electrode) return false;
  const ElectrodeStructure e = build_electrode(s, progress);
  Scenario built = s;  // s is left as it was when the process cannot be set up
  place_on_bed(built, run_bed(s, e));
  s = std::move(built);
  return true;
}

bool prepare_scenario(Scenario& s, std::ostream* log) {
  BuildProgress progress;
  progress.log = log;
  return prepare_scenario(s, progress);
}

}  // namespace caldem
