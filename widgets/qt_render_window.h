// VTK's render window for the live view: the generic OpenGL window of
// vtk_view.h, whose frame goes straight from the framebuffer VTK draws into
// to the Qt window's (one colour blit). VTK's own Frame() copies colour and
// depth into a display framebuffer first and blits that on, two more
// full-size copies that llvmpipe pays on the GUI thread every frame. The
// frame can also be drawn smaller than the window and stretched into it (a
// level of detail while the engine runs on a software renderer).
#pragma once

#include <vtkGenericOpenGLRenderWindow.h>

namespace caldem::widgets {

class QtRenderWindow : public vtkGenericOpenGLRenderWindow {
 public:
  static QtRenderWindow* New();
  vtkTypeMacro(QtRenderWindow, vtkGenericOpenGLRenderWindow);

  // The size of the Qt framebuffer the frame is blitted into (device pixels);
  // the frame itself is drawn at SetSize's.
  void set_output_size(int width, int height);

  // Blits the frame drawn to the currently bound draw framebuffer, stretched
  // to the output size; reading the frame back (GetPixelData, back buffer)
  // reads the framebuffer VTK drew into, as before.
  void Frame() override;

 protected:
  QtRenderWindow() = default;
  ~QtRenderWindow() override = default;

 private:
  int output_[2] = {0, 0};
  QtRenderWindow(const QtRenderWindow&) = delete;
  void operator=(const QtRenderWindow&) = delete;
};

}  // namespace caldem::widgets
