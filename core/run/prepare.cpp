#include "core/run/prepare.h"

#include "core/generate/electrode_builder.h"
#include "core/process/process.h"

namespace caldem {

bool prepare_scenario(Scenario& s, const BuildProgress& progress) {
  if (!s.particles.empty() || !s.electrode) return false;
  const ElectrodeStructure e = build_electrode(s, progress);
  Scenario built = s;
  built.particles = e.particles;
  built.bonds.clear();
  for (const Bond& b : e.bonds) built.bonds.push_back({b.a, b.b, b.radius});
  const int copies = s.electrode->repeat_x;
  if (copies > 1) {
    repeat_along_x(built.particles, built.bonds, built.box_x, copies);
    built.box_x *= copies;
  }
  // Bonds carry load only where the contact entry of their pair names a bond law.
  bool any_law = false;
  for (const ContactSpec& c : built.contacts) any_law = any_law || !c.bond_model.empty();
  if (!any_law) built.bonds.clear();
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
