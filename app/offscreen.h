// Offscreen rendering for the headless `caldem` program: an OSMesa context
// (software GL 3.2 core, no X display, no GPU) driving VTK's generic OpenGL
// render window. Debian's VTK 9.1 is built for X only; the GL entry points
// reach OSMesa through the shim in offscreen_gl_shim.cpp and the link order
// (libOSMesa before VTK and libGL, app/CMakeLists.txt). Only programs linked
// that way (`caldem`, the scenes tests) may use this; `caldem-gui` must not.
#pragma once

#include <memory>
#include <string>

class vtkRenderWindow;

namespace caldem::app {

class OffscreenWindow {
 public:
  OffscreenWindow(int width = 800, int height = 600);  // throws std::runtime_error when OSMesa fails
  ~OffscreenWindow();
  OffscreenWindow(const OffscreenWindow&) = delete;
  OffscreenWindow& operator=(const OffscreenWindow&) = delete;

  // A window of any size: the OSMesa buffer follows SetSize at the next render.
  vtkRenderWindow* window() const;
  std::string gl_renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caldem::app

#include <string>
#include <vector>

namespace caldem {
struct Scenario;
struct RunOptions;
namespace scenes {
class RunPictures;
}
}  // namespace caldem

namespace caldem::app {

// The pictures of one `caldem run`: snapshots and ParaView files through
// RunOptions::on_output, plots at the end (scenes/run_pictures.h). When no
// OSMesa context can be made it says so once and the run goes on without them.
class RunRendering {
 public:
  RunRendering(const Scenario& scenario, const std::string& out_dir);
  ~RunRendering();
  void attach(RunOptions& options);
  // Draws the plots and, as render.movie asks, encodes each view's snapshots
  // into movies/<view>.mp4 (or .gif); returns every file written, relative to
  // the output directory.
  std::vector<std::string> finish();

 private:
  std::unique_ptr<OffscreenWindow> offscreen_;
  std::unique_ptr<scenes::RunPictures> pictures_;
  std::string out_dir_;
  std::vector<std::string> views_;
  double movie_fps_ = 0.0;  // 0: no movie
  std::string movie_format_;
};

}  // namespace caldem::app
