// A scene: the layers of one view (particles, force chains, bonds, tools, the
// cell box, an annotation and a colour bar) in a vtkRenderer, built from a
// const snapshot. Each layer caches its VTK objects under (snapshot version,
// the parameters it depends on), so a parameter change rebuilds only what
// depends on it. The offscreen renderer of `caldem` and the GUI's live view
// (widgets/) both drive a Scene; neither owns engine arrays.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "core/io/render_spec.h"
#include "scenes/bonds_layer.h"
#include "scenes/force_chains.h"
#include "scenes/particles_layer.h"
#include "scenes/snapshot.h"
#include "scenes/tools_layer.h"

#include <vtkActor2D.h>
#include <vtkCoordinate.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>

class vtkRenderWindow;

namespace caldem::scenes {

class Scene {
 public:
  Scene();
  vtkRenderer* renderer() const { return renderer_; }

  // Rebuilds what changed and sets which layers show. The camera is left
  // alone (the GUI's user may have turned it); call reset_camera for a preset.
  void update(const SceneSnapshot& s, const RenderView& v);
  void reset_camera(const SceneSnapshot& s, const RenderView& v);

  // The annotation text of a snapshot: name, time, step, strain, plate force
  // and pressure, and the force and place of each tool.
  static std::string annotation_text(const SceneSnapshot& s);

  const ParticlesLayer& particles() const { return particles_; }
  const ForceChainsLayer& force_chains() const { return chains_; }
  const BondsLayer& bonds() const { return bonds_; }
  void set_font_size(int pixels);

 private:
  vtkSmartPointer<vtkRenderer> renderer_;
  ParticlesLayer particles_;
  ForceChainsLayer chains_;
  BondsLayer bonds_;
  ToolsLayer tools_;
  vtkSmartPointer<vtkTextActor> annotation_;
  vtkSmartPointer<vtkScalarBarActor> color_bar_;
  std::vector<vtkSmartPointer<vtkActor>> tool_actors_;  // walls and tools in the renderer now

  // Colour by phase: a categorical legend (a swatch and the name per phase,
  // under a title) in place of the colour bar, which shows one phase as a
  // single block with its label clipped. Laid out in pixels from the top
  // left of its block, so it reads the same for 1..N phases at any size.
  struct LegendEntry {
    vtkSmartPointer<vtkActor2D> swatch;
    vtkSmartPointer<vtkTextActor> name;
  };
  vtkSmartPointer<vtkCoordinate> legend_anchor_;
  vtkSmartPointer<vtkTextActor> legend_title_;
  std::vector<LegendEntry> legend_;
  int font_pixels_ = 15;
  void update_phase_legend(bool show);
  void layout_phase_legend();
};

// Renders the scene of one view into the window at width x height and writes
// a PNG (to a temporary name, renamed into place).
void render_png(Scene& scene, vtkRenderWindow* window, const SceneSnapshot& s, const RenderView& v, int width,
                int height, const std::string& path);

// Writes what the window shows as a PNG, atomically.
void write_window_png(vtkRenderWindow* window, const std::string& path);

}  // namespace caldem::scenes
