// The live 3-D view: a QOpenGLWindow hosting VTK's generic OpenGL render
// window (Debian's VTK 9.1 has Qt 5 bindings only), put into the widget tree
// by a window container. A native GL window rather than a QOpenGLWidget: with
// a QOpenGLWidget Qt composites the whole main window through OpenGL at every
// repaint of any widget (a status label, a plot), which on a software
// renderer cost the engine thread most of a core. It draws a scenes::Scene
// from the latest snapshot it was given; the mouse turns (left), pans (middle
// or shift+left) and zooms (wheel, right) the camera. Two pitfalls it avoids:
// Qt's context is made current only when it is not (an unconditional
// makeCurrent() rebinds Qt's framebuffer behind VTK's state cache and the view
// stays blank), and the hardware line width is forced to 1, which is all a
// forward-compatible core context accepts.
#pragma once

#include <algorithm>
#include <memory>

#include <QElapsedTimer>
#include <QOpenGLWindow>
#include <QPoint>
#include <QWidget>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkSmartPointer.h>

#include "core/io/render_spec.h"
#include "scenes/scene.h"
#include "scenes/snapshot.h"

namespace caldem::widgets {

class VtkWindow : public QOpenGLWindow {
  Q_OBJECT
 public:
  VtkWindow();
  ~VtkWindow() override;

  void show_snapshot(std::shared_ptr<const scenes::SceneSnapshot> s);
  const scenes::SceneSnapshot* snapshot() const { return snapshot_.get(); }
  // Display parameters (colour-by, layers, threshold, clip...).
  void set_view(const RenderView& v);
  const RenderView& view() const { return view_; }
  // While running, large scenes draw as splats; paused, as the view asks.
  void set_running(bool running);
  void apply_camera_preset(CameraPreset preset);
  bool save_png(const QString& path);  // the current frame
  // The current frame, read from VTK's own framebuffer (the window's back
  // buffer is undefined after a swap, so QOpenGLWindow::grabFramebuffer is not).
  QImage grab_frame();
  // The share of the time the view may spend drawing new snapshots while the
  // engine runs (1: draw every snapshot). On a software renderer drawing
  // competes with the engine for the cores; the view asks for the next
  // snapshot (snapshot_wanted) only once the pause after its last frame makes
  // the share fit, the frame's cost counted up to the end of its buffer swap,
  // where a software renderer does most of its work. Mouse interaction always
  // draws at once.
  void set_frame_budget(double share) { frame_budget_ = std::clamp(share, 0.01, 1.0); }
  double frame_budget() const { return frame_budget_; }
  double frames_per_second() const { return fps_; }
  int64_t frames() const { return frames_; }
  double mean_paint_ms() const { return frames_ > 0 ? paint_ms_total_ / frames_ : 0.0; }

 signals:
  // While running: the view can draw a new snapshot now.
  void snapshot_wanted();

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  std::unique_ptr<scenes::Scene> scene_;
  std::shared_ptr<const scenes::SceneSnapshot> snapshot_;
  RenderView view_;
  bool running_ = false;
  bool camera_set_ = false;
  bool scene_dirty_ = true;
  QPoint last_mouse_;
  Qt::MouseButton dragging_ = Qt::NoButton;
  bool pan_ = false;
  double fps_ = 0.0;
  int64_t frames_ = 0;
  double paint_ms_total_ = 0.0;
  double last_paint_ms_ = 0.0;
  double frame_budget_ = 0.05;
  qint64 frame_start_wall_ms_ = 0;   // when the last frame began
  double frame_start_cpu_ms_ = 0.0;  // the GUI thread's CPU time then
  bool paint_scheduled_ = false;
  qint64 fps_window_start_ = 0;
  int fps_window_frames_ = 0;
  QElapsedTimer frame_clock_;  // from the start of paintGL to the end of the swap
  bool want_scheduled_ = false;
  RenderView effective_view() const;
  void frame_swapped();
  void ask_for_snapshot();  // after the pause the budget asks for
  qint64 budget_wait_ms() const;
  void schedule_paint();
  void prepare_scene();  // applies a new snapshot or view to the scene
};

// The widget the main window lays out: the container of a VtkWindow.
class VtkView : public QWidget {
  Q_OBJECT
 public:
  explicit VtkView(QWidget* parent = nullptr);
  VtkWindow* gl_window() const { return window_; }
  void show_snapshot(std::shared_ptr<const scenes::SceneSnapshot> s) { window_->show_snapshot(std::move(s)); }
  const scenes::SceneSnapshot* snapshot() const { return window_->snapshot(); }
  void set_view(const RenderView& v) { window_->set_view(v); }
  const RenderView& view() const { return window_->view(); }
  void set_running(bool running) { window_->set_running(running); }
  void apply_camera_preset(CameraPreset preset) { window_->apply_camera_preset(preset); }
  bool save_png(const QString& path) { return window_->save_png(path); }
  QImage grabFramebuffer() { return window_->grab_frame(); }
  void set_frame_budget(double share) { window_->set_frame_budget(share); }
  double frames_per_second() const { return window_->frames_per_second(); }
  int64_t frames() const { return window_->frames(); }
  double mean_paint_ms() const { return window_->mean_paint_ms(); }

 signals:
  void snapshot_wanted();

 private:
  VtkWindow* window_;
};

}  // namespace caldem::widgets
