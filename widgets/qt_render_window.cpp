#include "widgets/qt_render_window.h"

#include <vtk_glew.h>

#include <vtkCommand.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>

namespace caldem::widgets {

vtkStandardNewMacro(QtRenderWindow);

void QtRenderWindow::set_output_size(int width, int height) {
  output_[0] = width;
  output_[1] = height;
}

void QtRenderWindow::Frame() {
  if (!this->SwapBuffers || this->MultiSamples > 1 || !this->RenderFramebuffer) {
    vtkGenericOpenGLRenderWindow::Frame();  // VTK's way (a multisampled frame needs its resolve)
    return;
  }
  const int out_w = output_[0] > 0 ? output_[0] : this->Size[0], out_h = output_[1] > 0 ? output_[1] : this->Size[1];
  const bool stretched = out_w != this->Size[0] || out_h != this->Size[1];
  vtkOpenGLState* state = this->GetState();
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->PushReadFramebufferBinding();
  this->RenderFramebuffer->Bind(GL_READ_FRAMEBUFFER);
  this->RenderFramebuffer->ActivateReadBuffer(0);
  state->vtkglViewport(0, 0, out_w, out_h);
  state->vtkglBlitFramebuffer(0, 0, this->Size[0], this->Size[1], 0, 0, out_w, out_h, GL_COLOR_BUFFER_BIT,
                              stretched ? GL_LINEAR : GL_NEAREST);
  state->PopReadFramebufferBinding();
  state->vtkglViewport(0, 0, this->Size[0], this->Size[1]);
  this->InvokeEvent(vtkCommand::WindowFrameEvent, nullptr);
}

}  // namespace caldem::widgets
