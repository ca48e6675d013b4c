#include "widgets/main_window.h"

#include <filesystem>
#include <set>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSpinBox>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>

#include "core/io/yaml_reader.h"
#include "core/run/prepare.h"
#include "core/run/run_dir.h"
#include "widgets/contact_editor.h"
#include "widgets/engine_worker.h"
#include "widgets/live_plots.h"
#include "widgets/param_form.h"
#include "widgets/process_editor.h"
#include "widgets/recipe_editor.h"
#include "widgets/sweep_dialog.h"
#include "widgets/vtk_view.h"

namespace caldem::widgets {

namespace {

constexpr int kMaxRecent = 8;

QScrollArea* scrolled(QWidget* w) {
  auto* area = new QScrollArea();
  area->setWidget(w);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  area->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  return area;
}

// A new particle phase of mass fraction 0: a name no phase has, and a
// material no other phase uses when there is one (else the first phase's).
YAML::Node new_phase_node(const ScenarioDocument& doc, const Scenario& s) {
  const YamlPath list{std::string("electrode"), std::string("phases")};
  const size_t n = doc.sequence_size(list);
  std::set<std::string> names, materials;
  for (size_t k = 0; k < n; ++k) {
    YamlPath p = list;
    p.push_back(static_cast<int>(k));
    p.push_back(std::string("name"));
    names.insert(doc.scalar(p));
    p.back() = std::string("material");
    if (doc.has(p)) materials.insert(doc.scalar(p));
  }
  std::string name = "phase" + std::to_string(n + 1);
  for (int k = 2; names.count(name); ++k) name = "phase" + std::to_string(n + k);
  std::string material = materials.empty() ? std::string() : *materials.begin();
  std::set<int> walls;
  for (const WallSpec& w : s.walls) walls.insert(w.material);
  for (size_t m = 0; m < s.materials.size(); ++m)
    if (!materials.count(s.materials[m].name) && !walls.count(static_cast<int>(m))) {
      material = s.materials[m].name;
      break;
    }
  if (material.empty() && !s.materials.empty()) material = s.materials.front().name;
  YAML::Node size(YAML::NodeType::Map);
  size.SetStyle(YAML::EmitterStyle::Flow);
  size["x10"] = "5 um";
  size["x50"] = "10 um";
  size["x90"] = "20 um";
  size["classes"] = "5";
  YAML::Node phase(YAML::NodeType::Map);
  phase["name"] = name;
  phase["material"] = material;
  phase["mass_fraction"] = "0";
  phase["size"] = size;
  return phase;
}

}  // namespace

QStringList MainWindow::example_files() {
  QDir dir(QString::fromUtf8(CALDEM_RESOURCE_DIR) + "/scenarios");
  QStringList out;
  for (const QFileInfo& f : dir.entryInfoList({"*.yaml"}, QDir::Files, QDir::Name)) out << f.absoluteFilePath();
  return out;
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowIcon(QIcon::fromTheme("applications-science"));
  worker_ = new EngineWorker();
  worker_->moveToThread(&worker_thread_);
  connect(&worker_thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &EngineWorker::published, this, &MainWindow::on_published, Qt::QueuedConnection);
  connect(worker_, &EngineWorker::stopped, this, &MainWindow::on_stopped, Qt::QueuedConnection);
  connect(worker_, &EngineWorker::failed, this,
          [this](const QString& m) {
            if (m.startsWith("cannot start the engine") && scenario_ && scenario_->electrode &&
                scenario_->particles.empty() && !generated_)
              show_message("This scenario is a recipe: press Generate (Recipe tab) to build its structure, then Run");
            else
              show_message(m, true);
          },
          Qt::QueuedConnection);
  connect(worker_, &EngineWorker::run_finished, this,
          [this](const QString& dir, const QStringList& files) {
            if (!pictures_) return outputs_done(dir, files);
            // The snapshots of the run were handed over before this: its
            // plots are drawn after them, then the run's files are complete.
            run_files_ = files;
            QMetaObject::invokeMethod(pictures_, [p = pictures_] { p->finish(); });
          },
          Qt::QueuedConnection);
  worker_thread_.setObjectName("caldem-engine");
  worker_thread_.start();
  pictures_thread_.setObjectName("caldem-pictures");
  pictures_thread_.start(QThread::LowPriority);

  build_toolbar();
  build_menus();
  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(build_editors());
  split->addWidget(build_view_panel());
  plots_ = new LivePlots(split);
  split->addWidget(plots_);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  split->setStretchFactor(2, 0);
  split->setSizes({440, 760, 400});
  setCentralWidget(split);
  build_status_bar();
  resize(1600, 1000);
  load_document(ScenarioDocument());
}

MainWindow::~MainWindow() {
  if (cancel_generation_) cancel_generation_->store(true);
  for (const QPointer<QThread>& t : generate_threads_)  // they post to this window: they end first
    if (t) t->wait();
  drop_pictures();  // while the worker, its sender, exists
  worker_->request_pause();
  worker_thread_.quit();
  worker_thread_.wait();
  pictures_thread_.quit();
  pictures_thread_.wait();
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&New", QKeySequence::New, this, [this] {
    if (maybe_save()) new_scenario();
  });
  file->addAction("&Open...", QKeySequence::Open, this, [this] {
    if (!maybe_save()) return;
    const QString path = QFileDialog::getOpenFileName(this, "Open scenario", QString(), "Scenarios (*.yaml *.yml)");
    if (!path.isEmpty()) open_file(path);
  });
  file->addAction("Open &State...", this, [this] {
    if (!maybe_save()) return;
    const QString path = QFileDialog::getOpenFileName(this, "Open a saved state", QString(), "States (*.cdst)");
    if (!path.isEmpty()) open_state(path);
  });
  file->addAction("Open S&weep...", this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Open a sweep (the folder of caldem sweep --out)");
    if (!dir.isEmpty()) open_sweep(dir);
  });
  QMenu* examples = file->addMenu("Open &Example");
  for (const QString& path : example_files())
    examples->addAction(QFileInfo(path).fileName(), this, [this, path] {
      if (maybe_save()) open_file(path);
    });
  recent_menu_ = file->addMenu("Open &Recent");
  refresh_recent_menu();
  file->addSeparator();
  file->addAction("&Save", QKeySequence::Save, this, [this] {
    if (doc_.file().empty()) save_as_dialog();
    else save_to(QString::fromStdString(doc_.file()));
  });
  file->addAction("Save &As...", QKeySequence::SaveAs, this, [this] { save_as_dialog(); });
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
  QMenu* run = menuBar()->addMenu("&Run");
  run->addAction(run_action_);
  run->addAction(pause_action_);
  run->addAction(step_action_);
  run->addAction(reset_action_);
}

void MainWindow::build_toolbar() {
  QToolBar* bar = addToolBar("Run");
  bar->setObjectName("run_toolbar");
  bar->setMovable(false);
  bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  auto icon = [this](QStyle::StandardPixmap p) { return style()->standardIcon(p); };
  bar->addAction(icon(QStyle::SP_FileDialogNewFolder), "New", this, [this] {
    if (maybe_save()) new_scenario();
  });
  bar->addAction(icon(QStyle::SP_DialogOpenButton), "Open", this, [this] {
    if (!maybe_save()) return;
    const QString path = QFileDialog::getOpenFileName(this, "Open scenario", QString(), "Scenarios (*.yaml *.yml)");
    if (!path.isEmpty()) open_file(path);
  });
  bar->addAction(icon(QStyle::SP_DialogSaveButton), "Save", this, [this] {
    if (doc_.file().empty()) save_as_dialog();
    else save_to(QString::fromStdString(doc_.file()));
  });
  bar->addSeparator();
  run_action_ = bar->addAction(icon(QStyle::SP_MediaPlay), "Run", this, &MainWindow::run);
  run_action_->setShortcut(Qt::Key_F5);
  pause_action_ = bar->addAction(icon(QStyle::SP_MediaPause), "Pause", this, &MainWindow::pause);
  pause_action_->setShortcut(Qt::Key_F6);
  step_action_ = bar->addAction(icon(QStyle::SP_MediaSeekForward), "Step", this,
                                [this] { step_n(step_count_->value()); });
  step_count_ = new QSpinBox(bar);
  step_count_->setRange(1, 100000000);
  step_count_->setValue(100);
  step_count_->setSuffix(" steps");
  step_count_->setToolTip("Step N: the number of steps the Step button runs");
  bar->addWidget(step_count_);
  reset_action_ = bar->addAction(icon(QStyle::SP_BrowserReload), "Reset", this, &MainWindow::reset);
  reset_action_->setToolTip("Rebuild the engine from the scenario as it is now (time 0)");
  bar->addSeparator();
  bar->addAction(icon(QStyle::SP_DesktopIcon), "Screenshot", this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Save the view as PNG", "caldem-view.png", "PNG (*.png)");
    if (path.isEmpty()) return;
    if (view_->save_png(path)) show_message("view saved to " + path);
    else show_message("could not write " + path, true);
  });
}

QWidget* MainWindow::build_editors() {
  tabs_ = new QTabWidget();
  tabs_->setMinimumWidth(380);
  recipe_ = new RecipeEditor();
  contacts_ = new ContactEditor();
  process_ = new ProcessEditor();
  std::vector<std::string> examples;
  for (const QString& f : example_files()) examples.push_back(f.toStdString());
  contacts_->set_presets(contact_presets(examples));
  tabs_->addTab(scrolled(recipe_), "Recipe");
  tabs_->addTab(scrolled(contacts_), "Contacts");
  tabs_->addTab(scrolled(process_), "Process");
  tabs_->addTab(scrolled(build_output_tab()), "Output");

  connect(recipe_, &RecipeEditor::scalar_edited, this,
          [this](const YamlPath& p, const QString& t) { edit_scalar(p, t, true); });
  connect(recipe_, &RecipeEditor::generate_requested, this, &MainWindow::generate);
  connect(recipe_, &RecipeEditor::phase_added, this, [this] {
    const YamlPath list{std::string("electrode"), std::string("phases")};
    const int n = static_cast<int>(doc_.sequence_size(list));
    YamlPath at = list;
    at.push_back(n);
    doc_.set_node(at, new_phase_node(doc_, *scenario_));
    recipe_restructured("phase added (mass fraction 0)");
  });
  connect(recipe_, &RecipeEditor::phase_removed, this, [this](int phase) {
    doc_.remove({std::string("electrode"), std::string("phases"), phase});
    recipe_restructured(QString("phase %1 removed").arg(phase + 1));
  });
  connect(recipe_, &RecipeEditor::cancel_requested, this, &MainWindow::cancel_generation);
  connect(contacts_, &ContactEditor::param_edited, this, [this](int entry, const QString& key, const QString& text) {
    edit_scalar({std::string("contacts"), entry, key.toStdString()}, text, false);
    contact_changed(entry, key);
  });
  connect(contacts_, &ContactEditor::bond_param_edited, this,
          [this](int entry, const QString& key, const QString& text) {
            edit_scalar({std::string("contacts"), entry, std::string("bond"), key.toStdString()}, text, false);
            contact_changed(entry, "bond " + key);
          });
  connect(contacts_, &ContactEditor::model_changed, this, [this](int entry, const QString& model) {
    const YamlPath base{std::string("contacts"), entry};
    const ContactModelDesc* desc = find_contact_model(model.toStdString());
    // Parameters the new model does not take would make the file invalid.
    std::vector<std::string> drop;
    for (const auto& kv : doc_.root()["contacts"][entry]) {
      const std::string key = kv.first.as<std::string>();
      if (key == "between" || key == "model" || key == "bond") continue;
      bool known = false;
      for (const ParamDesc& p : desc->params) known |= p.name == key;
      if (!known) drop.push_back(key);
    }
    for (const std::string& key : drop) doc_.remove({std::string("contacts"), entry, key});
    edit_scalar({std::string("contacts"), entry, std::string("model")}, model, false);
    contact_changed(entry, "model " + model);
  });
  connect(contacts_, &ContactEditor::bond_model_changed, this, [this](int entry, const QString& model) {
    const YamlPath path{std::string("contacts"), entry, std::string("bond")};
    if (model.isEmpty()) {
      doc_.remove(path);
    } else {
      YAML::Node bond(YAML::NodeType::Map);
      bond.SetStyle(YAML::EmitterStyle::Flow);
      bond["model"] = model.toStdString();
      doc_.set_node(path, bond);
    }
    refresh_title();
    contact_changed(entry, model.isEmpty() ? QString("no bonds") : "bond " + model);
  });
  connect(contacts_, &ContactEditor::preset_chosen, this, [this](int entry, int preset) {
    apply_contact_preset(entry, contacts_->presets().at(preset));
  });
  connect(contacts_, &ContactEditor::entry_removed, this, [this](int entry) {
    doc_.remove({std::string("contacts"), entry});
    contacts_restructured(QString("contact entry %1 removed").arg(entry));
  });
  connect(contacts_, &ContactEditor::entry_added, this, [this](const QString& a, const QString& b) {
    YAML::Node between(YAML::NodeType::Sequence);
    between.SetStyle(YAML::EmitterStyle::Flow);
    between.push_back(a.toStdString());
    between.push_back(b.toStdString());
    YAML::Node entry(YAML::NodeType::Map);
    entry["between"] = between;
    entry["model"] = contact_models().front().name;
    const int n = static_cast<int>(doc_.sequence_size({std::string("contacts")}));
    doc_.set_node({std::string("contacts"), n}, entry);
    contacts_restructured(QString("contact entry %1 - %2 added").arg(a, b));
  });

  // A change of the process's structure (its kind, a stage added or removed):
  // the editor is rebuilt from the document, valid or not, with the loader's verdict.
  auto restructure = [this] {
    refresh_title();
    QString problem;
    try {
      scenario_ = doc_.resolve();
      show_message("process changed: it applies at the next Reset");
    } catch (const std::exception& e) {
      problem = e.what();
      show_message(problem, true);
    }
    process_->build(doc_, *scenario_);
    process_->show_problem(problem);
  };
  connect(process_, &ProcessEditor::scalar_edited, this, [this](const YamlPath& p, const QString& t) {
    const QString problem = edit_scalar(p, t, true);
    process_->show_problem(problem);
    if (problem.isEmpty())
      show_message(QString("%1 = %2: it applies at the next Reset").arg(QString::fromStdString(path_text(p)), t));
  });
  connect(process_, &ProcessEditor::node_replaced, this, [this, restructure](const YamlPath& p, const YAML::Node& n) {
    doc_.set_node(p, n);
    restructure();
  });
  connect(process_, &ProcessEditor::node_removed, this, [this, restructure](const YamlPath& p) {
    doc_.remove(p);
    restructure();
  });
  connect(process_, &ProcessEditor::key_swapped, this,
          [this, restructure](const YamlPath& from, const YamlPath& to, const QString& text) {
            doc_.remove(from);
            doc_.set_scalar(to, text.toStdString());
            restructure();
          });
  return tabs_;
}

void MainWindow::show_editor(const QString& tab) {
  for (int i = 0; i < tabs_->count(); ++i)
    if (tabs_->tabText(i).compare(tab, Qt::CaseInsensitive) == 0) tabs_->setCurrentIndex(i);
}

QWidget* MainWindow::build_output_tab() {
  auto* w = new QWidget();
  auto* v = new QVBoxLayout(w);
  auto* run_box = new QGroupBox("Run and outputs", w);
  auto* rv = new QVBoxLayout(run_box);
  output_form_ = new ParamForm(run_box);
  rv->addWidget(output_form_);
  connect(output_form_, &ParamForm::edited, this, [this](const QString& name, double, const QString& text) {
    const std::string n = name.toStdString();
    if (n == "run steps") edit_scalar({std::string("run"), std::string("steps")}, text, true);
    else if (n == "run time") edit_scalar({std::string("run"), std::string("time")}, text, true);
    else if (n == "output every") edit_scalar({std::string("output"), std::string("every")}, text, true);
    else if (n == "snapshot every") edit_scalar({std::string("render"), std::string("snapshot_every")}, text, true);
    else if (n == "paraview every") edit_scalar({std::string("render"), std::string("paraview_every")}, text, true);
    show_message("output settings changed: they apply at the next Reset");
  });
  auto* dir_row = new QFormLayout();
  out_dir_edit_ = new QLineEdit(run_box);
  out_dir_edit_->setToolTip("Where a run that reaches its end writes timeseries.csv, particles_final.csv, "
                            "summary.json (as caldem run does)");
  dir_row->addRow("output folder", out_dir_edit_);
  rv->addLayout(dir_row);
  connect(out_dir_edit_, &QLineEdit::editingFinished, this, [this] {
    out_dir_ = out_dir_edit_->text();
    out_dir_custom_ = true;
    QMetaObject::invokeMethod(worker_, [w = worker_, d = out_dir_.toStdString()] { w->set_output_dir(d); });
  });
  v->addWidget(run_box);
  auto* note = new QLabel(
      "A scenario run to its end writes the same files, with the same values, as <tt>caldem run</tt>. "
      "Snapshots, plots and ParaView files of the <tt>render:</tt> section are written by <tt>caldem run</tt> "
      "(the headless renderer); the GUI's picture is the Screenshot button.",
      w);
  note->setWordWrap(true);
  note->setStyleSheet("color: #555;");
  v->addWidget(note);
  v->addStretch(1);
  return w;
}

QWidget* MainWindow::build_view_panel() {
  auto* panel = new QWidget();
  auto* v = new QVBoxLayout(panel);
  v->setContentsMargins(0, 0, 0, 0);
  v->setSpacing(2);
  auto* controls = new QWidget(panel);
  auto* grid = new QHBoxLayout(controls);
  grid->setContentsMargins(4, 2, 4, 2);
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
  grid->addWidget(new QLabel("colour", controls));
  grid->addWidget(color_by_);
  grid->addWidget(color_map_);
  grid->addWidget(style_);
  grid->addWidget(chains_);
  grid->addWidget(threshold_);
  grid->addWidget(bonds_);
  grid->addWidget(tools_);
  grid->addWidget(box_);
  grid->addStretch(1);
  auto* controls2 = new QWidget(panel);
  auto* row2 = new QHBoxLayout(controls2);
  row2->setContentsMargins(4, 0, 4, 2);
  clip_ = new QCheckBox("clip slab", controls2);
  clip_axis_ = new QComboBox(controls2);
  clip_axis_->addItems({"x", "y", "z"});
  clip_axis_->setCurrentIndex(1);
  clip_lo_ = new QDoubleSpinBox(controls2);
  clip_hi_ = new QDoubleSpinBox(controls2);
  for (QDoubleSpinBox* s : {clip_lo_, clip_hi_}) {
    s->setRange(0.0, 1.0);
    s->setSingleStep(0.05);
    s->setToolTip("fraction of the cell along the axis");
  }
  clip_lo_->setValue(0.4);
  clip_hi_->setValue(0.6);
  row2->addWidget(clip_);
  row2->addWidget(clip_axis_);
  row2->addWidget(clip_lo_);
  row2->addWidget(new QLabel("to", controls2));
  row2->addWidget(clip_hi_);
  row2->addSpacing(16);
  row2->addWidget(new QLabel("camera", controls2));
  for (CameraPreset c : {CameraPreset::iso, CameraPreset::front, CameraPreset::side, CameraPreset::top}) {
    auto* b = new QToolButton(controls2);
    b->setText(to_string(c));
    connect(b, &QToolButton::clicked, this, [this, c] { view_->apply_camera_preset(c); });
    row2->addWidget(b);
  }
  row2->addSpacing(16);
  auto* budget = new QComboBox(controls2);
  budget->setObjectName("view_budget");
  budget->addItem("view: engine first (5%)", 0.05);
  budget->addItem("view: light (10%)", 0.10);
  budget->addItem("view: balanced (25%)", 0.25);
  budget->addItem("view: smooth (50%)", 0.50);
  budget->addItem("view: every snapshot", 1.0);
  // The engine first: with two engine threads on two cores a GUI thread at 5%
  // of a core costs the engine about 10% (performance.md).
  budget->setCurrentIndex(0);
  budget->setToolTip("Share of one core the window (view, plots, labels) may take while the engine runs. On a "
                     "software OpenGL renderer drawing takes cores from the engine; on a GPU any choice is cheap.");
  row2->addWidget(budget);
  row2->addStretch(1);
  view_ = new VtkView(panel);
  connect(budget, &QComboBox::currentIndexChanged, this,
          [this, budget](int) { view_->set_frame_budget(budget->currentData().toDouble()); });
  view_->setObjectName("view3d");
  // The engine copies a snapshot out only when the view can draw it.
  connect(view_, &VtkView::snapshot_wanted, this, [this] { worker_->want_snapshot(); });
  v->addWidget(controls);
  v->addWidget(controls2);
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
  inertial_label_ = new QLabel("inertial number: n/a", this);
  inertial_label_->setToolTip("Inertial number I = (v / h) d sqrt(rho / P) of the bed under the plate "
                              "(GDR MiDi 2004, core/process/analysis.h): quasi-static below the scenario's "
                              "limit (1e-3 by default); n/a while no plate presses on the bed");
  message_label_ = new QLabel(this);
  message_label_->setObjectName("status_message");
  step_label_->setObjectName("status_step");
  for (QLabel* l : {time_label_, step_label_, rate_label_, inertial_label_}) l->setMinimumWidth(150);
  statusBar()->addWidget(message_label_, 1);
  statusBar()->addPermanentWidget(time_label_);
  statusBar()->addPermanentWidget(step_label_);
  statusBar()->addPermanentWidget(rate_label_);
  statusBar()->addPermanentWidget(inertial_label_);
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
         rate_label_->text();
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

// ---- files

void MainWindow::new_scenario() { load_document(ScenarioDocument()); }

bool MainWindow::open_file(const QString& path) {
  try {
    ScenarioDocument doc = ScenarioDocument::open(path.toStdString());
    load_document(std::move(doc));
    add_recent(QFileInfo(path).absoluteFilePath());
    show_message("opened " + path);
    return true;
  } catch (const ScenarioError& e) {
    show_error("Cannot open the scenario",
               QString("%1\n\nfile: %2\nline %3, column %4\nkey: %5\n\n%6")
                   .arg(QString::fromStdString(e.message), QString::fromStdString(e.file))
                   .arg(e.line)
                   .arg(e.column)
                   .arg(QString::fromStdString(e.key), QString::fromStdString(e.what())));
  } catch (const std::exception& e) {
    show_error("Cannot open the scenario", QString("%1\n\n%2").arg(path, e.what()));
  }
  return false;
}

SweepDialog* MainWindow::open_sweep(const QString& dir) {
  auto* dialog = new SweepDialog(this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  if (const QString why = dialog->load(dir); !why.isEmpty()) {
    delete dialog;
    show_error("Open sweep", why);
    return nullptr;
  }
  connect(dialog, &SweepDialog::open_variant, this, [this](const QString& scenario, const QString& state) {
    if (!maybe_save()) return;
    if (state.isEmpty()) open_file(scenario);
    else open_state(state);
  });
  dialog->show();
  return dialog;
}

bool MainWindow::open_state(const QString& path) {
  try {
    const std::string file = path.toStdString();
    const LoadedState run = load_run_scenario(run_dir_of_state(file), "", true);
    const std::string source = run.summary.value("source_file", std::string());
    if (source.empty() || source == "<built-in default>")
      throw std::runtime_error("the run's summary.json names no scenario file to open with the state");
    if (!open_file(QString::fromStdString(source))) return false;
    // The structure is the state's (a generated electrode is not generated again).
    generated_ = load_saved(file, run, true).scenario;
    resume_from_ = file;
    start_engine(*generated_);
    show_message("continuing " + path);
    return true;
  } catch (const std::exception& e) {
    show_error("Cannot open the state", QString("%1\n\n%2").arg(path, e.what()));
  }
  return false;
}

bool MainWindow::save_to(const QString& path) {
  try {
    doc_.save_as(path.toStdString());
  } catch (const std::exception& e) {
    show_error("Cannot save the scenario", e.what());
    return false;
  }
  add_recent(QFileInfo(path).absoluteFilePath());
  refresh_title();
  show_message("saved " + path);
  return true;
}

bool MainWindow::save_as_dialog() {
  const QString path = QFileDialog::getSaveFileName(this, "Save scenario", QString::fromStdString(doc_.file()),
                                                    "Scenarios (*.yaml)");
  return !path.isEmpty() && save_to(path);
}

bool MainWindow::maybe_save() {
  if (!doc_.modified() || !ask_on_close_) return true;
  const auto answer = QMessageBox::question(this, "Unsaved changes", "The scenario has unsaved changes. Save them?",
                                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) {
    if (doc_.file().empty()) return save_as_dialog();
    return save_to(QString::fromStdString(doc_.file()));
  }
  return true;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (maybe_save()) e->accept();
  else e->ignore();
}

void MainWindow::add_recent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recent_files").toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > kMaxRecent) recent.removeLast();
  settings.setValue("recent_files", recent);
  refresh_recent_menu();
}

void MainWindow::refresh_recent_menu() {
  recent_menu_->clear();
  const QStringList recent = QSettings().value("recent_files").toStringList();
  for (const QString& path : recent)
    recent_menu_->addAction(path, this, [this, path] {
      if (maybe_save()) open_file(path);
    });
  recent_menu_->setEnabled(!recent.isEmpty());
}

void MainWindow::refresh_title() {
  const QString name = doc_.file().empty() ? QString("untitled") : QFileInfo(QString::fromStdString(doc_.file())).fileName();
  setWindowTitle(QString("%1%2 - caldem").arg(name, doc_.modified() ? " *" : ""));
}

void MainWindow::load_document(ScenarioDocument doc) {
  pause();
  if (generating_) {  // the build in flight belongs to the old document: stopped and forgotten
    cancel_generation_->store(true);
    generating_ = false;
  }
  ++generation_;
  Scenario s;
  try {
    s = doc.resolve();
  } catch (const std::exception& e) {
    show_error("Cannot open the scenario", e.what());
    return;
  }
  doc_ = std::move(doc);
  scenario_ = std::move(s);
  generated_.reset();
  if (!out_dir_custom_) {
    out_dir_ = QString::fromStdString((std::filesystem::path("caldem-out") / scenario_->name).string());
    out_dir_edit_->setText(out_dir_);
  }
  // The view starts as the scenario's first render view asks.
  if (!scenario_->render.views.empty()) {
    const RenderView& rv = scenario_->render.views.front();
    color_by_->setCurrentText(to_string(rv.color_by));
    color_map_->setCurrentText(QString::fromStdString(rv.color_map));
    chains_->setChecked(rv.layers.force_chains);
    threshold_->setValue(rv.chain_threshold);
  }
  rebuild_editors();
  tabs_->setCurrentIndex(scenario_->electrode ? 0 : 1);
  refresh_title();
  start_engine(*scenario_);
  apply_view_controls();
}

void MainWindow::rebuild_editors() {
  recipe_->build(doc_, *scenario_);
  contacts_->build(doc_, *scenario_);
  process_->build(doc_, *scenario_);
  std::vector<ParamDesc> out;
  std::map<std::string, double> values;
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (doc_.has({std::string("run"), std::string("time")})) {
    out.push_back({"run time", dim::time, "us", 1e-5, 0, inf, false, true, "simulated time of the run"});
    values["run time"] = scenario_->run.time;
  } else {
    out.push_back({"run steps", dim::none, "-", 1000, 1, inf, true, true, "number of steps of the run"});
    values["run steps"] = static_cast<double>(scenario_->run.steps);
  }
  out.push_back({"output every", dim::none, "-", 1000, 1, inf, true, true, "steps between rows of timeseries.csv"});
  values["output every"] = static_cast<double>(scenario_->output.every);
  out.push_back({"snapshot every", dim::none, "-", 0, 0, inf, true, true,
                 "steps between PNG snapshots of caldem run (0: none)"});
  values["snapshot every"] = static_cast<double>(scenario_->render.snapshot_every);
  out.push_back({"paraview every", dim::none, "-", 0, 0, inf, true, true,
                 "steps between ParaView files of caldem run (0: none)"});
  values["paraview every"] = static_cast<double>(scenario_->render.paraview_every);
  output_form_->build(out, values, {"run steps", "output every", "snapshot every", "paraview every"});
}

// ---- edits

QString MainWindow::edit_scalar(const YamlPath& path, const QString& text, bool resolve_now) {
  try {
    doc_.set_scalar(path, text.toStdString());
  } catch (const std::exception& e) {
    show_message(e.what(), true);
    return e.what();
  }
  refresh_title();
  if (!resolve_now) return {};
  try {
    scenario_ = doc_.resolve();
    recipe_->refresh(&*scenario_, {});
    show_message(QString("%1 = %2").arg(QString::fromStdString(path_text(path)), text));
    return {};
  } catch (const std::exception& e) {
    recipe_->refresh(nullptr, e.what());
    show_message(e.what(), true);
    return e.what();
  }
}

void MainWindow::recipe_restructured(const QString& what) {
  refresh_title();
  QString problem;
  try {
    scenario_ = doc_.resolve();
    show_message(what);
  } catch (const std::exception& e) {
    problem = e.what();
    show_message(problem, true);
  }
  recipe_->build(doc_, *scenario_);
  if (!problem.isEmpty()) recipe_->refresh(nullptr, problem);
}

void MainWindow::contacts_restructured(const QString& what) {
  refresh_title();
  QString problem;
  try {
    scenario_ = doc_.resolve();
    show_message(what + ": it applies at the next Reset");
  } catch (const std::exception& e) {
    problem = e.what();
    show_message(problem, true);
  }
  contacts_->build(doc_, *scenario_);
  contacts_->show_problem(problem);
}

void MainWindow::apply_contact_preset(int entry, const ContactPreset& preset) {
  const YamlPath base{std::string("contacts"), entry};
  auto at = [&base](const std::string& key) {
    YamlPath p = base;
    p.push_back(key);
    return p;
  };
  // The entry becomes the preset's: keys it lacks go (they take their defaults), its keys are set in place.
  std::vector<std::string> drop;
  for (const auto& kv : doc_.root()["contacts"][entry]) {
    const std::string key = kv.first.as<std::string>();
    bool keep = key == "between" || key == "model" || (key == "bond" && preset.bond.IsDefined());
    for (const auto& [k, text] : preset.params) keep = keep || k == key;
    if (!keep) drop.push_back(key);
  }
  for (const std::string& key : drop) doc_.remove(at(key));
  doc_.set_scalar(at("model"), preset.model);
  for (const auto& [key, text] : preset.params) doc_.set_scalar(at(key), text);
  if (preset.bond.IsDefined()) doc_.set_node(at("bond"), preset.bond);
  contacts_restructured(QString::fromStdString("preset " + preset.label()));
  if (contacts_->problem_label()->isHidden()) contact_changed(entry, QString::fromStdString("preset " + preset.file));
}

void MainWindow::contact_changed(int entry, const QString& what) {
  refresh_title();
  for (auto [a, b] : contacts_->pairs(entry)) {
    const ContactSpec spec = contacts_->spec(entry, a, b);
    // Kept in the resolved scenario, and sent to the engine between steps.
    for (ContactSpec& c : scenario_->contacts)
      if ((c.material_a == a && c.material_b == b) || (c.material_a == b && c.material_b == a)) c = spec;
    worker_->queue_contact(spec);
  }
  last_edit_ = what;
  show_message(QString("contact %1 changed: %2 (applied between steps)").arg(entry).arg(what));
  if (!running_) {
    // Paused: the change is applied before the next step; mark it now.
    plots_->mark_edit(what);
  }
}

// ---- engine

void MainWindow::start_engine(const Scenario& s) {
  plots_->clear();
  edits_seen_ = 0;
  current_step_ = 0;
  const std::string dir = out_dir_.toStdString();
  const uint64_t epoch = ++epoch_;
  drop_pictures();
  const bool pictures = PictureSchedule::wanted(s.render);
  if (pictures) {
    pictures_ = new RunPicturesGui(s, dir);
    pictures_->moveToThread(&pictures_thread_);
    connect(worker_, &EngineWorker::picture_due, pictures_,
            [p = pictures_, epoch](std::shared_ptr<const scenes::SceneSnapshot> snapshot, PictureSchedule::Due due,
                                   quint64 from) {
              if (from == epoch) p->draw(std::move(snapshot), due);
            });
    connect(pictures_, &RunPicturesGui::finished, this,
            [this, p = pictures_](const QStringList& files, const QString& problem) {
              if (p != pictures_) return;
              if (!problem.isEmpty()) show_message("pictures: " + problem, true);
              outputs_done(out_dir_, run_files_ + files);
            },
            Qt::QueuedConnection);
  }
  QMetaObject::invokeMethod(worker_, [w = worker_, s, dir, epoch, pictures, resume = resume_from_] {
    w->reset(s, dir, epoch, pictures, resume);
  });
  resume_from_.clear();  // Reset goes back to time 0
  update_run_actions();
}

// The pictures of an engine a Reset replaced: deleted on their thread, after
// what they were given to draw.
void MainWindow::drop_pictures() {
  if (!pictures_) return;
  disconnect(worker_, &EngineWorker::picture_due, pictures_, nullptr);
  pictures_->deleteLater();
  pictures_ = nullptr;
}

void MainWindow::outputs_done(const QString& dir, const QStringList& files) {
  // The count in the status bar (a list of pictures would push the step and
  // the inertial number out of it), the names in its tooltip.
  show_message(QString("run finished: %1 files written to %2").arg(files.size()).arg(dir));
  message_label_->setToolTip(files.join("\n"));
  emit outputs_written(dir);
}

void MainWindow::run() {
  if (running_) return;
  running_ = true;
  view_->set_running(true);
  update_run_actions();
  QMetaObject::invokeMethod(worker_, [w = worker_] { w->run(-1); });
}

void MainWindow::step_n(int64_t n) {
  if (running_) return;
  running_ = true;
  view_->set_running(true);
  update_run_actions();
  QMetaObject::invokeMethod(worker_, [w = worker_, n] { w->run(n); });
}

void MainWindow::pause() {
  if (worker_) worker_->request_pause();
}

void MainWindow::reset() {
  pause();
  try {
    scenario_ = doc_.resolve();
  } catch (const std::exception& e) {
    show_error("The scenario is not valid", e.what());
    return;
  }
  start_engine(generated_ ? *generated_ : *scenario_);
  show_message("reset to time 0");
}

void MainWindow::set_output_dir(const QString& dir) {
  out_dir_ = dir;
  out_dir_custom_ = true;
  out_dir_edit_->setText(dir);
  QMetaObject::invokeMethod(worker_, [w = worker_, d = dir.toStdString()] { w->set_output_dir(d); });
  if (pictures_) QMetaObject::invokeMethod(pictures_, [p = pictures_, d = dir.toStdString()] { p->set_output_dir(d); });
}

void MainWindow::set_publish_hz(double hz) { worker_->set_publish_hz(hz); }

void MainWindow::update_run_actions() {
  run_action_->setEnabled(!running_);
  step_action_->setEnabled(!running_);
  pause_action_->setEnabled(running_);
}

void MainWindow::on_published() {
  Publication p = worker_->take();
  if (p.status.epoch != epoch_) return;  // from an engine that a Reset replaced
  if (p.snapshot && (!view_->snapshot() || view_->snapshot()->version != p.snapshot->version)) {
    const bool first = !view_->snapshot();
    view_->show_snapshot(p.snapshot);
    if (first) apply_view_controls();
  }
  for (const LiveSample& s : p.samples) plots_->add(s);
  const WorkerStatus& st = p.status;
  if (st.edits_applied > edits_seen_) {
    edits_seen_ = st.edits_applied;
    if (running_) plots_->mark_edit(last_edit_);
  }
  current_step_ = st.step;
  // While running, the labels change at 2 Hz: each new text lays out the
  // status bar on the GUI thread, beside the engine.
  if (st.running && status_clock_.isValid() && status_clock_.elapsed() < 500) return;
  status_clock_.start();
  time_label_->setText(QString("t = %1 us").arg(st.time * 1e6, 0, 'g', 5));
  step_label_->setText(QString("step %1 / %2").arg(st.step).arg(st.total_steps));
  rate_label_->setText(st.running ? QString("%1 steps/s  (%2 particle-steps/s)")
                                        .arg(st.steps_per_second, 0, 'f', 0)
                                        .arg(st.steps_per_second * st.particles, 0, 'g', 3)
                                  : QString("%1 particles").arg(st.particles));
  if (st.inertial_number >= 0) {
    const bool fast = st.inertial_number > st.quasi_static_limit;
    inertial_label_->setText(QString("inertial number %1%2")
                                 .arg(st.inertial_number, 0, 'g', 3)
                                 .arg(fast ? QString("  > %1: not quasi-static").arg(st.quasi_static_limit) : ""));
    inertial_label_->setStyleSheet(fast ? "color: #b00020; font-weight: bold;" : "");
  } else {
    inertial_label_->setText("inertial number: n/a");
    inertial_label_->setStyleSheet("");
  }
}

void MainWindow::on_stopped() {
  on_published();
  running_ = false;
  view_->set_running(false);
  update_run_actions();
  emit run_stopped();
}

void MainWindow::generate() {
  if (!scenario_ || !scenario_->electrode || generating_) return;
  pause();
  generating_ = true;
  const uint64_t id = ++generation_;
  cancel_generation_ = std::make_shared<std::atomic<bool>>(false);
  recipe_->set_generating(true);
  show_message("generating the electrode structure...");
  // The build runs on its own thread; it polls the flag between growth steps
  // and posts its progress and its result back to this (GUI) thread.
  QThread* thread = QThread::create([this, s = *scenario_, cancel = cancel_generation_, id]() mutable {
    BuildProgress progress;
    progress.cancelled = [cancel] { return cancel->load(); };
    progress.fraction = [this, id](double done) {
      QMetaObject::invokeMethod(this, [this, id, done] {
        if (id == generation_) recipe_->set_progress(done);
      });
    };
    QString outcome = "done", problem;
    try {
      prepare_scenario(s, progress);
    } catch (const BuildCancelled&) {
      outcome = "cancelled";
    } catch (const std::exception& e) {
      outcome = "failed";
      problem = e.what();
    }
    QMetaObject::invokeMethod(this, [this, id, outcome, problem, g = std::move(s)] {
      if (id != generation_) return;  // a newer document or build took over
      generating_ = false;
      if (outcome == "done") {
        const QString counts = QString("%1 particles, %2 bonds").arg(g.particles.size()).arg(g.bonds.size());
        recipe_->set_generating(false, counts, true);
        generated_ = g;
        start_engine(*generated_);
        show_message("generated " + counts + " (kept for this session; caldem generate writes them as CSV files)");
      } else if (outcome == "cancelled") {
        recipe_->set_generating(false, "cancelled");
        show_message("generation cancelled: the scenario is as it was");
      } else {
        recipe_->set_generating(false, "failed");
        show_error("Generation failed", problem);
      }
      emit generation_finished(outcome);
    });
  });
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  std::erase_if(generate_threads_, [](const QPointer<QThread>& t) { return t.isNull(); });
  generate_threads_.push_back(thread);
  thread->start();
}

void MainWindow::cancel_generation() {
  if (!generating_ || !cancel_generation_) return;
  cancel_generation_->store(true);
  recipe_->set_cancelling();
  show_message("cancelling the generation: it stops at its next growth step");
}

}  // namespace caldem::widgets
