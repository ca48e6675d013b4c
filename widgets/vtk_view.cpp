#include "widgets/vtk_view.h"

#include <QDateTime>
#include <QElapsedTimer>
#include <QImage>
#include <QMouseEvent>
#include <QTimer>
#include <QOpenGLContext>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <cstring>
#include <ctime>

#include "scenes/camera.h"
#include "scenes/tools_layer.h"
#include "widgets/run_pictures_gui.h"

namespace caldem::widgets {

namespace {

// Splats above this many particles while the engine runs (spheres cost about
// eight times more on the software renderer).
constexpr size_t kSplatsWhileRunningAbove = 1000;
// While running, the longest time between two frames, whatever the budget.
constexpr qint64 kLongestFrameWaitMs = 10000;

void on_make_current(vtkObject*, unsigned long, void* client, void*) {
  auto* w = static_cast<VtkWindow*>(client);
  if (QOpenGLContext::currentContext() != w->context()) w->makeCurrent();
}

void on_is_current(vtkObject*, unsigned long, void* client, void* call) {
  auto* w = static_cast<VtkWindow*>(client);
  *static_cast<bool*>(call) = QOpenGLContext::currentContext() == w->context() && w->context() != nullptr;
}

void on_supports_gl(vtkObject*, unsigned long, void*, void* call) { *static_cast<int*>(call) = 1; }
void on_is_direct(vtkObject*, unsigned long, void*, void* call) { *static_cast<int*>(call) = 1; }

}  // namespace

VtkView::VtkView(QWidget* parent) : QWidget(parent), window_(new VtkWindow()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  QWidget* container = QWidget::createWindowContainer(window_, this);
  container->setMinimumSize(320, 240);
  container->setFocusPolicy(Qt::StrongFocus);
  layout->addWidget(container);
  connect(window_, &VtkWindow::snapshot_wanted, this, &VtkView::snapshot_wanted);
}

VtkWindow::VtkWindow()
    : QOpenGLWindow(QOpenGLWindow::NoPartialUpdate), window_(vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New()),
      scene_(std::make_unique<scenes::Scene>()) {
  window_->SetOwnContext(false);
  window_->SetForceMaximumHardwareLineWidth(1);
  window_->SetReadyForRendering(false);
  window_->SetFrameBlitModeToBlitToCurrent();
  window_->SetMultiSamples(0);
  auto observe = [this](unsigned long event, void (*fn)(vtkObject*, unsigned long, void*, void*)) {
    auto cb = vtkSmartPointer<vtkCallbackCommand>::New();
    cb->SetClientData(this);
    cb->SetCallback(fn);
    window_->AddObserver(event, cb);
  };
  observe(vtkCommand::WindowMakeCurrentEvent, on_make_current);
  observe(vtkCommand::WindowIsCurrentEvent, on_is_current);
  observe(vtkCommand::WindowSupportsOpenGLEvent, on_supports_gl);
  observe(vtkCommand::WindowIsDirectEvent, on_is_direct);
  window_->AddRenderer(scene_->renderer());
  scene_->set_font_size(15);
  connect(this, &QOpenGLWindow::frameSwapped, this, &VtkWindow::frame_swapped);
}

VtkWindow::~VtkWindow() {
  makeCurrent();
  window_->Finalize();
  doneCurrent();
}

void VtkWindow::initializeGL() {
  window_->SetSize(width() * devicePixelRatio(), height() * devicePixelRatio());
  window_->OpenGLInitContext();
}

void VtkWindow::resizeGL(int w, int h) {
  window_->SetSize(w * devicePixelRatio(), h * devicePixelRatio());
}

RenderView VtkWindow::effective_view() const {
  RenderView v = view_;
  if (running_ && snapshot_ && snapshot_->size() > kSplatsWhileRunningAbove) v.particle_style = ParticleStyle::splats;
  return v;
}

namespace {
// CPU time of the calling thread (the GUI thread for every VtkWindow call).
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}
}  // namespace

void VtkWindow::paintGL() {
  std::lock_guard lock(vtk_render_mutex());  // waiting for a picture is not the frame's cost
  frame_clock_.start();
  frame_start_wall_ms_ = QDateTime::currentMSecsSinceEpoch();
  frame_start_cpu_ms_ = thread_cpu_ms();
  prepare_scene();
  window_->SetReadyForRendering(true);
  window_->Render();
  window_->SetReadyForRendering(false);
}

void VtkWindow::frame_swapped() {
  if (!frame_clock_.isValid()) return;
  ++frames_;
  last_paint_ms_ = frame_clock_.nsecsElapsed() * 1e-6;
  frame_clock_.invalidate();
  paint_ms_total_ += last_paint_ms_;
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  if (fps_window_start_ == 0) fps_window_start_ = now;
  ++fps_window_frames_;
  if (now - fps_window_start_ >= 1000) {
    fps_ = fps_window_frames_ * 1000.0 / (now - fps_window_start_);
    fps_window_start_ = now;
    fps_window_frames_ = 0;
  }
  if (running_) ask_for_snapshot();
}

// The budget is a share of one core for everything the GUI thread does
// while the engine runs (frames, with llvmpipe rasterizing on this thread,
// and the charts and labels between them): the next frame waits until the
// thread's CPU time since the last frame began is within that share of the
// wall time since then. When the charts and labels alone take the share, a
// frame still comes every kLongestFrameWaitMs.
qint64 VtkWindow::budget_wait_ms() const {
  if (frame_budget_ >= 1.0 || frame_start_wall_ms_ == 0) return 0;
  const double cpu = thread_cpu_ms() - frame_start_cpu_ms_;
  const double wall = static_cast<double>(QDateTime::currentMSecsSinceEpoch() - frame_start_wall_ms_);
  const double wait = std::min(cpu / frame_budget_, static_cast<double>(kLongestFrameWaitMs)) - wall;
  return std::max<qint64>(0, static_cast<qint64>(std::ceil(wait)));
}

void VtkWindow::ask_for_snapshot() {
  if (want_scheduled_) return;
  const qint64 wait = budget_wait_ms();
  if (wait <= 0) {
    emit snapshot_wanted();
    return;
  }
  want_scheduled_ = true;
  QTimer::singleShot(static_cast<int>(wait), this, [this] {
    want_scheduled_ = false;
    if (running_) ask_for_snapshot();  // the thread may have worked meanwhile: ask the budget again
  });
}

void VtkWindow::show_snapshot(std::shared_ptr<const scenes::SceneSnapshot> s) {
  snapshot_ = std::move(s);
  scene_dirty_ = true;
  if (!running_ || frame_budget_ >= 1.0) {
    update();
    return;
  }
  schedule_paint();
}

// Draw when the budget allows (the snapshot was asked for then; one that came
// unasked waits).
void VtkWindow::schedule_paint() {
  const qint64 wait = budget_wait_ms();
  if (wait <= 0 || !running_) {
    update();
  } else if (!paint_scheduled_) {
    paint_scheduled_ = true;
    QTimer::singleShot(static_cast<int>(wait), this, [this] {
      paint_scheduled_ = false;
      schedule_paint();
    });
  }
}

void VtkWindow::set_view(const RenderView& v) {
  const bool camera_changed = v.camera != view_.camera;
  view_ = v;
  if (camera_changed) camera_set_ = false;
  scene_dirty_ = true;
  update();
}

void VtkWindow::set_running(bool running) {
  if (running == running_) return;
  running_ = running;
  scene_dirty_ = true;
  update();
  if (running_) emit snapshot_wanted();
}

void VtkWindow::apply_camera_preset(CameraPreset preset) {
  view_.camera = preset;
  if (snapshot_) scenes::apply_camera(scene_->renderer(), view_, scenes::scene_bounds(*snapshot_));
  camera_set_ = true;
  update();
}

void VtkWindow::prepare_scene() {
  if (snapshot_ && scene_dirty_) {
    const RenderView v = effective_view();
    scene_->update(*snapshot_, v);
    if (!camera_set_) {
      scene_->reset_camera(*snapshot_, v);
      camera_set_ = true;
    }
    scene_dirty_ = false;
  }
  // Anti-aliasing is a full-screen pass: a software renderer spends it on
  // the engine's cores, so the running view goes without.
  scene_->renderer()->SetUseFXAA(!running_);
  scene_->renderer()->ResetCameraClippingRange();
}

QImage VtkWindow::grab_frame() {
  if (!isExposed() || !context()) return {};
  std::lock_guard lock(vtk_render_mutex());
  makeCurrent();
  prepare_scene();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window_);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  window_->SetReadyForRendering(true);
  grab->Update();
  window_->SetReadyForRendering(false);
  vtkImageData* image = grab->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  QImage out(dims[0], dims[1], QImage::Format_RGB888);
  const auto* pixels = static_cast<const unsigned char*>(image->GetScalarPointer());
  for (int y = 0; y < dims[1]; ++y)  // VTK's rows go bottom-up
    std::memcpy(out.scanLine(dims[1] - 1 - y), pixels + static_cast<size_t>(y) * dims[0] * 3, dims[0] * 3);
  return out;
}

bool VtkWindow::save_png(const QString& path) {
  const QImage frame = grab_frame();
  return !frame.isNull() && frame.save(path, "PNG");
}

void VtkWindow::mousePressEvent(QMouseEvent* e) {
  last_mouse_ = e->position().toPoint();
  dragging_ = e->button();
  pan_ = e->button() == Qt::MiddleButton || (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier));
}

void VtkWindow::mouseReleaseEvent(QMouseEvent*) { dragging_ = Qt::NoButton; }

void VtkWindow::mouseMoveEvent(QMouseEvent* e) {
  if (dragging_ == Qt::NoButton) return;
  const QPoint p = e->position().toPoint();
  const QPoint d = p - last_mouse_;
  last_mouse_ = p;
  vtkCamera* cam = scene_->renderer()->GetActiveCamera();
  if (pan_) {
    // Move focal point and position together in the view plane, by the
    // distance the cursor moved at the focal depth.
    double fp[3], pos[3], up[3];
    cam->GetFocalPoint(fp);
    cam->GetPosition(pos);
    cam->GetViewUp(up);
    const double dist = cam->GetDistance();
    const double per_pixel = 2.0 * dist * std::tan(cam->GetViewAngle() * M_PI / 360.0) / std::max(1, height());
    double dir[3] = {fp[0] - pos[0], fp[1] - pos[1], fp[2] - pos[2]};
    double right[3] = {dir[1] * up[2] - dir[2] * up[1], dir[2] * up[0] - dir[0] * up[2], dir[0] * up[1] - dir[1] * up[0]};
    const double rn = std::sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
    for (double& c : right) c /= rn > 0 ? rn : 1;
    for (int k = 0; k < 3; ++k) {
      const double shift = (-d.x() * right[k] + d.y() * up[k]) * per_pixel;
      fp[k] += shift;
      pos[k] += shift;
    }
    cam->SetFocalPoint(fp);
    cam->SetPosition(pos);
  } else if (dragging_ == Qt::LeftButton) {
    cam->Azimuth(-0.4 * d.x());
    cam->Elevation(0.4 * d.y());
    cam->OrthogonalizeViewUp();
  } else if (dragging_ == Qt::RightButton) {
    cam->Dolly(std::pow(1.01, -d.y()));
  }
  view_.camera = CameraPreset::custom;
  update();
}

void VtkWindow::wheelEvent(QWheelEvent* e) {
  scene_->renderer()->GetActiveCamera()->Dolly(std::pow(1.1, e->angleDelta().y() / 120.0));
  update();
}

}  // namespace caldem::widgets
