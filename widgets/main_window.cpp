// The main window: its construction (the editors' tabs, the view's controls,
// the status bar; main_window.h). The menus and the tool bar are in
// main_window_menus.cpp, the run controls and the engine in main_window_run.cpp.
#include "widgets/main_window.h"

#include <cmath>
#include <filesystem>
#include <set>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDesktopServices>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QUrl>
#include <QVBoxLayout>

#include "core/io/yaml_reader.h"
#include "widgets/contact_editor.h"
#include "widgets/engine_worker.h"
#include "widgets/flow_layout.h"
#include "widgets/live_plots.h"
#include "widgets/material_editor.h"
#include "widgets/param_form.h"
#include "widgets/process_editor.h"
#include "widgets/recipe_editor.h"
#include "widgets/sweep_dialog.h"
#include "widgets/vtk_view.h"

namespace caldem::widgets {

namespace fs = std::filesystem;

namespace {

QScrollArea* scrolled(QWidget* w) {
  auto* area = new QScrollArea();
  area->setWidget(w);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  // The editors fit the panel's width; a scroll bar is the fallback for a very narrow one.
  area->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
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

QWidget* MainWindow::build_editors() {
  tabs_ = new QTabWidget();
  tabs_->setMinimumWidth(370);  // its five tabs side by side
  recipe_ = new RecipeEditor();
  materials_ = new MaterialEditor();
  contacts_ = new ContactEditor();
  process_ = new ProcessEditor();
  std::vector<std::string> examples;
  for (const QString& f : example_files()) examples.push_back(f.toStdString());
  contacts_->set_presets(contact_presets(examples));
  tabs_->addTab(scrolled(recipe_), "Recipe");
  tabs_->addTab(scrolled(materials_), "Materials");
  tabs_->addTab(scrolled(contacts_), "Contacts");
  tabs_->addTab(scrolled(process_), "Process");
  tabs_->addTab(scrolled(build_output_tab()), "Output");

  connect(recipe_, &RecipeEditor::scalar_edited, this,
          [this](const YamlPath& p, const QString& t) { edit_scalar(p, t, true); });
  connect(recipe_, &RecipeEditor::generate_requested, this, &MainWindow::generate);
  connect(recipe_, &RecipeEditor::phase_added, this, [this] {
    const YamlPath list{std::string("electrode"), std::string("phases")};
    YamlPath at = list;
    at.push_back(static_cast<int>(doc_.sequence_size(list)));
    change("add a phase", [&] { doc_.set_node(at, new_phase_node(doc_, *scenario_)); });
    recipe_restructured("phase added (mass fraction 0)");
  });
  connect(recipe_, &RecipeEditor::phase_removed, this, [this](int phase) {
    change(QString("remove phase %1").arg(phase + 1), [&] {
      doc_.remove({std::string("electrode"), std::string("phases"), phase});
    });
    recipe_restructured(QString("phase %1 removed").arg(phase + 1));
  });
  connect(recipe_, &RecipeEditor::cancel_requested, this, &MainWindow::cancel_generation);
  connect(materials_, &MaterialEditor::scalar_edited, this, [this](const YamlPath& p, const QString& t) {
    if (edit_scalar(p, t, true).isEmpty()) {
      show_message(QString("%1 = %2: it applies at the next Reset").arg(QString::fromStdString(path_text(p)), t));
      recipe_->build(doc_, *scenario_);  // the phases' densities, the implied count
    }
  });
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
    change(QString("contact %1 model %2").arg(entry).arg(model), [&] {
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
      doc_.set_scalar({std::string("contacts"), entry, std::string("model")}, model.toStdString());
    });
    contact_changed(entry, "model " + model);
  });
  connect(contacts_, &ContactEditor::bond_model_changed, this, [this](int entry, const QString& model) {
    const YamlPath path{std::string("contacts"), entry, std::string("bond")};
    change(QString("contact %1 bond %2").arg(entry).arg(model.isEmpty() ? "none" : model), [&] {
      if (model.isEmpty()) {
        doc_.remove(path);
      } else {
        YAML::Node bond(YAML::NodeType::Map);
        bond.SetStyle(YAML::EmitterStyle::Flow);
        bond["model"] = model.toStdString();
        doc_.set_node(path, bond);
      }
    });
    contact_changed(entry, model.isEmpty() ? QString("no bonds") : "bond " + model);
  });
  connect(contacts_, &ContactEditor::preset_chosen, this,
          [this](int entry, int preset) { apply_contact_preset(entry, contacts_->presets().at(preset)); });
  connect(contacts_, &ContactEditor::entry_removed, this, [this](int entry) {
    change(QString("remove contact entry %1").arg(entry), [&] { doc_.remove({std::string("contacts"), entry}); });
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
    change(QString("add contact entry %1 - %2").arg(a, b), [&] { doc_.set_node({std::string("contacts"), n}, entry); });
    contacts_restructured(QString("contact entry %1 - %2 added").arg(a, b));
  });

  connect(process_, &ProcessEditor::scalar_edited, this, [this](const YamlPath& p, const QString& t) {
    const QString problem = edit_scalar(p, t, true);
    process_->show_problem(problem);
    if (problem.isEmpty())
      show_message(QString("%1 = %2: it applies at the next Reset").arg(QString::fromStdString(path_text(p)), t));
  });
  connect(process_, &ProcessEditor::node_replaced, this, [this](const YamlPath& p, const YAML::Node& n) {
    change("change " + QString::fromStdString(path_text(p)), [&] { doc_.set_node(p, n); });
    process_restructured();
  });
  connect(process_, &ProcessEditor::node_removed, this, [this](const YamlPath& p) {
    change("remove " + QString::fromStdString(path_text(p)), [&] { doc_.remove(p); });
    process_restructured();
  });
  connect(process_, &ProcessEditor::gravity_edited, this, [this](const QStringList& components) {
    const QString problem = edit_gravity(components);
    process_->gravity_editor()->show_verdict(problem);
  });
  connect(process_, &ProcessEditor::rigid_changed, this, &MainWindow::set_wall_rigid);
  connect(process_, &ProcessEditor::key_swapped, this,
          [this](const YamlPath& from, const YamlPath& to, const QString& text) {
            change("give " + QString::fromStdString(path_text(to)), [&] {
              doc_.remove(from);
              doc_.set_scalar(to, text.toStdString());
            });
            process_restructured();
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
  output_form_->setObjectName("output_form");
  rv->addWidget(output_form_);
  connect(output_form_, &ParamForm::edited, this, [this](const QString& name, double, const QString& text) {
    static const std::map<std::string, YamlPath> paths = {
        {"run steps", {std::string("run"), std::string("steps")}},
        {"run time", {std::string("run"), std::string("time")}},
        {"output every", {std::string("output"), std::string("every")}},
        {"state every", {std::string("output"), std::string("state_every")}},
        {"snapshot every", {std::string("render"), std::string("snapshot_every")}},
        {"paraview every", {std::string("render"), std::string("paraview_every")}}};
    const auto it = paths.find(name.toStdString());
    if (it != paths.end() && edit_scalar(it->second, text, true).isEmpty())
      show_message(QString("%1 = %2: it applies at the next Reset").arg(name, text));
  });
  auto* dir_box = new QGroupBox("Output folder", w);
  auto* dv = new QVBoxLayout(dir_box);
  auto* dir_row = new QHBoxLayout();
  out_dir_edit_ = new QLineEdit(dir_box);
  out_dir_edit_->setObjectName("output_dir");
  out_dir_edit_->setToolTip("Where a run that reaches its end writes timeseries.csv, particles_final.csv, "
                            "summary.json and the pictures (as caldem run does)");
  auto* browse = new QPushButton("Choose...", dir_box);
  dir_row->addWidget(out_dir_edit_, 1);
  dir_row->addWidget(browse);
  dv->addLayout(dir_row);
  out_dir_note_ = new QLabel(dir_box);
  out_dir_note_->setWordWrap(true);
  out_dir_note_->setStyleSheet("color: #555;");
  dv->addWidget(out_dir_note_);
  connect(out_dir_edit_, &QLineEdit::editingFinished, this, [this] {
    const QString dir = out_dir_edit_->text().trimmed();
    if (dir.isEmpty() || dir == out_dir_) return out_dir_edit_->setText(out_dir_);
    set_output_dir(QDir::isRelativePath(dir) ? QDir(QFileInfo(out_dir_).absolutePath()).absoluteFilePath(dir) : dir);
    show_message("output folder: " + out_dir_);
  });
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Output folder", QFileInfo(out_dir_).absolutePath());
    if (!dir.isEmpty()) set_output_dir(dir);
  });
  v->addWidget(run_box);
  v->addWidget(dir_box);
  auto* note = new QLabel(
      "A scenario run to its end writes the same files, with the same values, as <tt>caldem run</tt>, and the "
      "snapshots, plots and ParaView files its <tt>render:</tt> section asks for. File &gt; Export writes a "
      "picture of the view at any size and the live curves (CSV, PNG).",
      w);
  note->setWordWrap(true);
  note->setStyleSheet("color: #555;");
  v->addWidget(note);
  v->addStretch(1);
  return w;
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
