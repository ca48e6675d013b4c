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
  bool any_law = false;
  for (const ContactSpec& c : s.contacts) any_law = any_law || !c.bond_model.empty();
  if (!any_law && !bed.bonds.empty()) {
    bed.bonds.clear();
    bed.bonds_dropped = true;
  }
  return bed;
}

bool prepare_scenario(Scenario& s, const BuildProgress& progress) {
  if (!s.particles.empty() || !s.electrode) return false;
  const ElectrodeStructure e = build_electrode(s, progress);
  RunBed bed = run_bed(s, e);
  Scenario built = s;
  built.particles = std::move(bed.particles);
  built.bonds = std::move(bed.bonds);
  built.box_x = bed.box_x;
  set_up_process(built.process, built);
  s = std::move(built);
  return true;
}

bool prepare_scenario(Scenario& s, std::ostream* log) {
  BuildProgress progress;
  progress.log = log;
  return prepare_scenario(s, progress);
}

}  // namespace caldem
