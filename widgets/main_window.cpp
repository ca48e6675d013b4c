// The main window's construction and layout: the splitter of editors, view
// and plots, the 3-D view's display controls, the status bar and its
// messages (main_window.h). The menus and tool bar are in
// main_window_menus.cpp, the editors' tabs in main_window_editors.cpp, the
// run controls and the engine in main_window_run.cpp.
#include "widgets/main_window.h"

#include <algorithm>

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPainter>
#include <QSplitter>
#include <QStatusBar>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include "widgets/engine_worker.h"
#include "widgets/flow_layout.h"
#include "widgets/live_plots.h"
#include "widgets/param_form.h"
#include "widgets/run_pictures_gui.h"
#include "widgets/vtk_view.h"

namespace caldem::widgets {

QStringList MainWindow::example_files() {
  QDir dir(QString::fromUtf8(CALDEM_RESOURCE_DIR) + "/scenarios");
  QStringList out;
  for (const QFileInfo& f : dir.entryInfoList({"*.yaml"}, QDir::Files, QDir::Name)) out << f.absoluteFilePath();
  return out;
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowIcon(QIcon::fromTheme("applications-science"));
  undo_ = new QUndoStack(this);
  connect(undo_, &QUndoStack::cleanChanged, this, [this](bool clean) {
    doc_.set_modified(!clean);
    refresh_title();
  });
  connect(&field_problems(), &FieldProblems::changed, this, &MainWindow::refresh_title);
  start_threads();
  build_toolbar();
  split_ = new QSplitter(Qt::Horizontal, this);
  split_->setObjectName("main_split");
  split_->setChildrenCollapsible(false);
  split_->addWidget(build_editors());
  split_->addWidget(build_view_panel());
  plots_ = new LivePlots(split_);
  split_->addWidget(plots_);
  split_->setStretchFactor(0, 0);
  split_->setStretchFactor(1, 1);
  split_->setStretchFactor(2, 0);
  setCentralWidget(split_);
  connect(split_, &QSplitter::splitterMoved, this, [this] { split_moved_ = true; });
  build_menus();
  build_status_bar();
  resize(1600, 1000);
  load_document(ScenarioDocument());
}

MainWindow::~MainWindow() {
  // Neither may call into this window while its children go.
  disconnect(&field_problems(), nullptr, this, nullptr);
  disconnect(undo_, nullptr, this, nullptr);
  if (cancel_generation_) cancel_generation_->store(true);
  for (const QPointer<QThread>& t : generate_threads_)  // they post to this window: they end first
    if (t) t->wait();
  drop_pictures();  // while the worker, its sender, exists
  exports_->deleteLater();
  worker_->request_pause();
  worker_thread_.quit();
  worker_thread_.wait();
  pictures_thread_.quit();
  pictures_thread_.wait();
}

QWidget* MainWindow::build_view_panel() {
  auto* panel = new QWidget();
  panel->setMinimumWidth(300);
  auto* v = new QVBoxLayout(panel);
  v->setContentsMargins(0, 0, 0, 0);
  v->setSpacing(2);
  // The controls in groups that wrap onto more rows in a narrow window.
  auto* controls = new QWidget(panel);
  controls->setObjectName("view_controls");
  auto* flow = new FlowLayout(controls, 10);
  flow->setContentsMargins(4, 2, 4, 2);
  auto group = [controls, flow](const std::vector<QWidget*>& widgets) {
    auto* g = new QWidget(controls);
    auto* h = new QHBoxLayout(g);
    h->setContentsMargins(0, 0, 0, 0);
    h->setSpacing(4);
    for (QWidget* w : widgets) {
      w->setParent(g);
      h->addWidget(w);
    }
    flow->addWidget(g);
  };
  color_by_ = new QComboBox(controls);
  for (ColorBy c : {ColorBy::phase, ColorBy::radius, ColorBy::displacement, ColorBy::velocity, ColorBy::contact_force,
                    ColorBy::coordination, ColorBy::stress, ColorBy::temperature})
    color_by_->addItem(to_string(c));
  color_map_ = new QComboBox(controls);
  for (const std::string& m : color_map_names()) color_map_->addItem(QString::fromStdString(m));
  style_ = new QComboBox(controls);
  style_->addItems({"spheres", "splats"});
  style_->setToolTip("Paused: as chosen. Running: large scenes draw as splats");
  chains_ = new QCheckBox("force chains", controls);
  threshold_ = new QDoubleSpinBox(controls);
  threshold_->setRange(0.0, 20.0);
  threshold_->setSingleStep(0.25);
  threshold_->setValue(1.0);
  threshold_->setPrefix("F > ");
  threshold_->setSuffix(" x mean");
  threshold_->setToolTip("Force chains: contacts with F above this multiple of the mean force (ge2022 §3.2)");
  bonds_ = new QCheckBox("bonds", controls);
  tools_ = new QCheckBox("tools", controls);
  tools_->setChecked(true);
  box_ = new QCheckBox("box", controls);
  box_->setChecked(true);
  clip_ = new QCheckBox("clip slab", controls);
  clip_axis_ = new QComboBox(controls);
  clip_axis_->addItems({"x", "y", "z"});
  clip_axis_->setCurrentIndex(1);
  clip_lo_ = new QDoubleSpinBox(controls);
  clip_hi_ = new QDoubleSpinBox(controls);
  for (QDoubleSpinBox* s : {clip_lo_, clip_hi_}) {
    s->setRange(0.0, 1.0);
    s->setSingleStep(0.05);
    s->setToolTip("fraction of the cell along the axis");
  }
  clip_lo_->setValue(0.4);
  clip_hi_->setValue(0.6);
  group({new QLabel("colour"), color_by_, color_map_, style_});
  group({chains_, threshold_});
  group({bonds_, tools_, box_});
  group({clip_, clip_axis_, clip_lo_, new QLabel("to"), clip_hi_});
  std::vector<QWidget*> cameras{new QLabel("camera")};
  for (CameraPreset c : {CameraPreset::iso, CameraPreset::front, CameraPreset::side, CameraPreset::top}) {
    auto* b = new QToolButton(controls);
    b->setText(to_string(c));
    connect(b, &QToolButton::clicked, this, [this, c] { view_->apply_camera_preset(c); });
    cameras.push_back(b);
  }
  group(cameras);
  auto* budget = new QComboBox(controls);
  budget->setObjectName("view_budget");
  budget->addItem("view: engine first (5%)", 0.05);
  budget->addItem("view: light (10%)", 0.10);
  budget->addItem("view: balanced (25%)", 0.25);
  budget->addItem("view: smooth (50%)", 0.50);
  budget->addItem("view: every snapshot", 1.0);
  // The engine first: with two engine threads on two cores a GUI thread at 5%
  // of a core costs the engine about 10% (performance.md); no share gives 10
  // frames/s at 10^4 particles and keeps 0.85 of the engine (rendering.md).
  budget->setCurrentIndex(0);
  budget->setToolTip("Share of one core the window (view, plots, labels) may take while the engine runs. On a "
                     "software OpenGL renderer drawing takes cores from the engine; on a GPU any choice is cheap.");
  flow->addWidget(budget);
  view_ = new VtkView(panel);
  connect(budget, &QComboBox::currentIndexChanged, this,
          [this, budget](int) { view_->set_frame_budget(budget->currentData().toDouble()); });
  view_->setObjectName("view3d");
  // The engine copies a snapshot out only when the view can draw it.
  connect(view_, &VtkView::snapshot_wanted, this, [this] { worker_->want_snapshot(); });
  v->addWidget(controls);
  v->addWidget(view_, 1);
  for (QComboBox* c : {color_by_, color_map_, style_, clip_axis_})
    connect(c, &QComboBox::currentIndexChanged, this, [this] { apply_view_controls(); });
  for (QCheckBox* c : {chains_, bonds_, tools_, box_, clip_})
    connect(c, &QCheckBox::toggled, this, [this] { apply_view_controls(); });
  for (QDoubleSpinBox* s : {threshold_, clip_lo_, clip_hi_})
    connect(s, &QDoubleSpinBox::valueChanged, this, [this] { apply_view_controls(); });
  return panel;
}

void MainWindow::apply_view_controls() {
  RenderView v = view_->view();
  v.color_by = color_by_from_string(color_by_->currentText().toStdString()).value_or(ColorBy::phase);
  v.color_map = color_map_->currentText().toStdString();
  v.particle_style = style_->currentIndex() == 0 ? ParticleStyle::spheres : ParticleStyle::splats;
  v.layers.force_chains = chains_->isChecked();
  v.chain_threshold = threshold_->value();
  v.layers.bonds = bonds_->isChecked();
  v.layers.tools = tools_->isChecked();
  v.layers.cell_box = box_->isChecked();
  v.clip.enabled = clip_->isChecked();
  v.clip.axis = clip_axis_->currentIndex();
  const scenes::SceneSnapshot* s = view_->snapshot();
  double extent = 0.0;
  if (s) {
    if (v.clip.axis == 0) extent = s->box_x;
    else if (v.clip.axis == 1) extent = s->box_y;
    else
      for (size_t k = 0; k < s->size(); ++k) extent = std::max(extent, s->position[k].z + s->radius[k]);
  }
  v.clip.min = clip_lo_->value() * extent;
  v.clip.max = clip_hi_->value() * extent;
  view_->set_view(v);
}

void MainWindow::build_status_bar() {
  time_label_ = new QLabel(this);
  step_label_ = new QLabel(this);
  rate_label_ = new QLabel(this);
  eta_label_ = new QLabel(this);
  eta_label_->setObjectName("status_eta");
  eta_label_->setToolTip("Time left at the present speed, to the scenario's run length; a process that ends "
                         "sooner (its plate or tool back up) ends the run sooner");
  inertial_label_ = new QLabel("inertial number: n/a", this);
  inertial_label_->setToolTip("Inertial number I = (v / h) d sqrt(rho / P) of the bed under the plate "
                              "(GDR MiDi 2004, core/process/analysis.h): quasi-static below the scenario's "
                              "limit (1e-3 by default); n/a while no plate presses on the bed");
  message_label_ = new QLabel(this);
  message_label_->setObjectName("status_message");
  message_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  step_label_->setObjectName("status_step");
  for (QLabel* l : {time_label_, step_label_, rate_label_, inertial_label_}) l->setMinimumWidth(120);
  statusBar()->addWidget(message_label_, 1);
  statusBar()->addPermanentWidget(time_label_);
  statusBar()->addPermanentWidget(step_label_);
  statusBar()->addPermanentWidget(rate_label_);
  statusBar()->addPermanentWidget(eta_label_);
  statusBar()->addPermanentWidget(inertial_label_);
}

// The labels of a run that is not there yet: nothing of the last scenario stays.
void MainWindow::reset_status() {
  time_label_->setText("t = 0 us");
  step_label_->setText("step 0");
  rate_label_->clear();
  eta_label_->clear();
  inertial_label_->setText("inertial number: n/a");
  inertial_label_->setStyleSheet("");
  status_clock_.invalidate();
}

QImage MainWindow::grab_window() {
  QImage out = grab().toImage();
  QPainter painter(&out);
  const QImage frame = view_->grabFramebuffer();
  const QPoint at = view_->mapTo(this, QPoint(0, 0)) * out.devicePixelRatio();
  painter.drawImage(QRect(at, view_->size() * out.devicePixelRatio()), frame);
  return out;
}

QString MainWindow::status_text() const {
  return message_label_->text() + " | " + time_label_->text() + " | " + step_label_->text() + " | " +
         rate_label_->text() + (eta_label_->text().isEmpty() ? QString() : " | " + eta_label_->text());
}

void MainWindow::show_message(const QString& text, bool error) {
  message_label_->setText(text);
  message_label_->setToolTip(text);
  message_label_->setStyleSheet(error ? "color: #b00020;" : "");
}

void MainWindow::show_error(const QString& title, const QString& text) {
  if (error_dialog_) error_dialog_->deleteLater();
  error_dialog_ = new QMessageBox(QMessageBox::Critical, title, text, QMessageBox::Ok, this);
  error_dialog_->setObjectName("error_dialog");
  error_dialog_->setAttribute(Qt::WA_DeleteOnClose);
  connect(error_dialog_, &QObject::destroyed, this, [this](QObject* o) {
    if (o == error_dialog_) error_dialog_ = nullptr;
  });
  error_dialog_->open();
}

// The editors and the plots take what they need of the width, the view the
// rest: 440 + 760 + 400 at 1600 px, 370 + 390 + 240 at 1000 px.
void MainWindow::resizeEvent(QResizeEvent* e) {
  QMainWindow::resizeEvent(e);
  if (split_moved_) return;
  const int w = split_->width();
  const int editors = std::clamp(static_cast<int>(0.28 * w), 370, 460);
  const int plots = std::clamp(static_cast<int>(0.25 * w), 240, 420);
  split_->setSizes({editors, std::max(300, w - editors - plots), plots});
}

}  // namespace caldem::widgets
