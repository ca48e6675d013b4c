// The overview plots of sweeps, calibrations and validation reports, drawn
// offscreen with the plot code of a run's plots/*.png (scenes/plots.h).
#pragma once

#include <string>
#include <vector>

#include "scenes/plots.h"

namespace caldem::app {

struct LabelledRun {
  std::string label, dir;
};

// The same time-series column and process curve of every run on one plot:
// DIR/plots/<prefix><stem>.png. Returns the files written, relative to out_dir.
std::vector<std::string> overlay_plots(const std::vector<LabelledRun>& runs, const std::string& out_dir,
                                       const std::string& prefix);

// Plots to out_dir/plots/<stem>.png, in one offscreen window. Returns the
// files written, relative to out_dir.
std::vector<std::string> render_plots(const std::vector<std::pair<std::string, scenes::Plot>>& plots,
                                      const std::string& out_dir, int width = 1200, int height = 800);

// A name for files: "F_max [N]" -> "F_max", "W_el/W_tot" -> "W_el_W_tot",
// "contacts[0].friction" -> "contacts_0_friction".
std::string file_stem(const std::string& name);

}  // namespace caldem::app
