#include <cstdio>

#include "app/offscreen.h"
#include "core/run/runner.h"
#include "scenes/run_pictures.h"

namespace caldem::app {

RunRendering::RunRendering(const Scenario& scenario, const std::string& out_dir) {
  const RenderSpec& r = scenario.render;
  if (r.snapshot_every == 0 && r.snapshot_strain == 0.0 && r.snapshot_travel == 0.0 && r.paraview_every == 0 && !r.plots)
    return;
  try {
    offscreen_ = std::make_unique<OffscreenWindow>(r.width, r.height);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caldem: no pictures for this run: %s\n", e.what());
    return;
  }
  pictures_ = std::make_unique<scenes::RunPictures>(scenario, out_dir, offscreen_->window());
}

RunRendering::~RunRendering() = default;

void RunRendering::attach(RunOptions& options) {
  if (!pictures_) return;
  options.on_output = [this](const Engine& engine) { pictures_->on_output(engine); };
}

std::vector<std::string> RunRendering::finish() {
  if (!pictures_) return {};
  pictures_->finish();
  return pictures_->files();
}

}  // namespace caldem::app
