// Colour maps and the per-particle quantity a view colours by, in the units
// the pictures show (lengths in micrometres, forces in newtons).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "core/io/render_spec.h"
#include "scenes/snapshot.h"

class vtkLookupTable;

namespace caldem::scenes {

// A continuous map (viridis, plasma, coolwarm, grey; render_spec.h) over [lo, hi].
vtkSmartPointer<vtkLookupTable> continuous_lookup_table(const std::string& name, double lo, double hi);
// One distinct colour per material, annotated with its name, for ColorBy::phase.
vtkSmartPointer<vtkLookupTable> phase_lookup_table(const std::vector<std::string>& material_names);
// Light orange to dark red over normalised force [lo, 1], for force chains.
vtkSmartPointer<vtkLookupTable> force_chain_lookup_table(double lo);
// RGB in [0, 1] of a continuous map at fraction t in [0, 1].
std::array<double, 3> map_color(const std::string& name, double t);

struct ParticleScalars {
  std::vector<double> values;  // per particle
  std::string title;           // for the colour bar, with the unit
  bool available = true;       // false: the field is not computed in this run
};

ParticleScalars particle_scalars(const SceneSnapshot& s, ColorBy by);

}  // namespace caldem::scenes
