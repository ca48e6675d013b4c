// What a run draws besides its CSV files, as its scenario's `render:` asks:
// snapshots/<view>_<index>.png every snapshot_every steps (and at the end),
// paraview/particles_<index>.vtp and contacts_<index>.vtp with .pvd series,
// and at the end plots/<curve>.png of timeseries.csv and of the process
// curves (plots.h). Hooked into RunOptions::on_output, which the runner calls
// at every output row.
#pragma once

#include <cmath>

#include <memory>
#include <string>
#include <vector>

#include "core/engine/engine.h"
#include "scenes/scene.h"
#include "scenes/vtk_export.h"

class vtkRenderWindow;

namespace caldem::scenes {

class RunPictures {
 public:
  // The window must outlive this object; it is resized as the spec asks.
  RunPictures(const Scenario& s, std::string out_dir, vtkRenderWindow* window);
  void on_output(const Engine& engine);
  // Plots of timeseries.csv and the process curves, once the runner has
  // written them: at the end of a run, or after it stopped with an error.
  void finish();
  // Written so far, relative to the output directory.
  const std::vector<std::string>& files() const { return files_; }

 private:
  RenderSpec spec_;
  std::string name_;
  std::string out_dir_;
  vtkRenderWindow* window_;
  int64_t total_steps_ = -1;
  std::vector<std::unique_ptr<Scene>> scenes_;  // one per view, so each keeps its cache
  int snapshot_index_ = 0, paraview_index_ = 0;
  PvdSeries particles_pvd_, contacts_pvd_;
  std::vector<std::string> files_;
  double next_strain_ = 0.0, next_travel_ = 0.0;  // the next snapshot by progress
  double tool_start_ = std::nan("");
};

}  // namespace caldem::scenes
