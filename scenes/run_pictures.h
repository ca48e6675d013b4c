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
#include "scenes/png_file.h"
#include "scenes/scene.h"
#include "scenes/vtk_export.h"

class vtkRenderWindow;

namespace caldem::scenes {

// Which pictures of a scenario's render: section are due at an output row:
// snapshots every N steps, by strain of the gap between the first two walls
// or by travel of the first tool, and ParaView files every N steps. The
// headless RunPictures and the GUI's picture thread share it.
class PictureSchedule {
 public:
  struct Due {
    bool snapshot = false, paraview = false;
    bool any() const { return snapshot || paraview; }
  };
  explicit PictureSchedule(const RenderSpec& spec) : spec_(spec) {}
  Due due(const Engine& engine);
  // True when the spec asks for any picture at all (plots included).
  static bool wanted(const RenderSpec& spec);

 private:
  RenderSpec spec_;
  int64_t total_steps_ = -1;
  double next_strain_ = 0.0, next_travel_ = 0.0;  // the next snapshot by progress
  double tool_start_ = std::nan("");
};

// "<stem>_<index, 4 digits>.<ext>", the names of numbered pictures and files.
std::string indexed_file(const std::string& stem, int index, const char* ext);

class RunPictures {
 public:
  // The window must outlive this object; it is resized as the spec asks.
  RunPictures(const Scenario& s, std::string out_dir, vtkRenderWindow* window);
  void on_output(const Engine& engine);
  // Plots of timeseries.csv and the process curves, once the runner has
  // written them: at the end of a run, or after it stopped with an error.
  // Waits for the snapshots still being encoded.
  void finish();
  // Written so far, relative to the output directory.
  const std::vector<std::string>& files() const { return files_; }

 private:
  RenderSpec spec_;
  std::string name_;
  std::string out_dir_;
  vtkRenderWindow* window_;
  PictureSchedule schedule_;
  std::vector<std::unique_ptr<Scene>> scenes_;  // one per view, so each keeps its cache
  int snapshot_index_ = 0, paraview_index_ = 0;
  PvdSeries particles_pvd_, contacts_pvd_;
  std::vector<std::string> files_;
  // Snapshots are drawn between two steps and encoded on the queue's
  // thread while the run goes on (the PNG is about a quarter of a picture).
  PngQueue png_;
};

}  // namespace caldem::scenes
