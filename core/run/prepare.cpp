#include "core/run/prepare.h"

#include "core/generate/electrode_builder.h"
#include "core/process/process.h"

namespace caldem {

bool prepare_scenario(Scenario& s, std::ostream* progress) {
  if (!s.particles.empty() || !s.electrode) return false;
  const ElectrodeStructure e = build_electrode(s, progress);
  s.particles = e.particles;
  s.bonds.clear();
  for (const Bond& b : e.bonds) s.bonds.push_back({b.a, b.b, b.radius});
  // Bonds carry load only where the contact entry of their pair names a bond law.
  bool any_law = false;
  for (const ContactSpec& c : s.contacts) any_law = any_law || !c.bond_model.empty();
  if (!any_law) s.bonds.clear();
  set_up_process(s.process, s);
  return true;
}

}  // namespace caldem
