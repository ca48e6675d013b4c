// The main window's files: open, open a state, save, the recent files, the
// output folder, the fields that are not valid, and the exports (main_window.h).
#include "widgets/main_window.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QSettings>
#include <QSpinBox>
#include <QTabWidget>
#include <QUndoStack>

#include "core/io/yaml_reader.h"
#include "core/run/run_dir.h"
#include "widgets/contact_editor.h"
#include "widgets/engine_worker.h"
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

constexpr int kMaxRecent = 8;

QString examples_dir() { return QDir(QString::fromUtf8(CALDEM_RESOURCE_DIR) + "/scenarios").canonicalPath(); }

// A run's scenario file as its summary.json names it. A relative name is
// relative to where `caldem run` was started, which the summary does not
// say: it is looked up from the run's folder and each folder above it.
std::string find_run_scenario(const fs::path& run_dir, const std::string& source) {
  const fs::path given(source);
  if (given.is_absolute()) return fs::exists(given) ? source : std::string();
  if (fs::exists(given)) return fs::absolute(given).string();
  for (fs::path dir = fs::absolute(run_dir); !dir.empty(); dir = dir.parent_path()) {
    if (fs::exists(dir / given)) return (dir / given).lexically_normal().string();
    if (dir == dir.parent_path()) break;
  }
  return {};
}

}  // namespace

// ---- fields that are not valid

QStringList MainWindow::invalid_fields() const {
  QStringList out;
  for (const QLineEdit* e : findChildren<QLineEdit*>()) {
    const QString problem = FieldProblems::problem(e);
    if (!problem.isEmpty()) out << problem;
  }
  return out;
}

void MainWindow::take_back_invalid_fields() {
  const QStringList before = invalid_fields();
  for (QLineEdit* e : findChildren<QLineEdit*>())
    if (!FieldProblems::problem(e).isEmpty()) FieldProblems::revert(e);
  if (!before.isEmpty()) show_message(QString("took back %1 value(s) that were not valid").arg(before.size()));
}

bool MainWindow::refuse_while_invalid(const QString& action) {
  const QStringList problems = invalid_fields();
  if (problems.isEmpty()) return false;
  // The first such field in front, so the user sees what to correct.
  for (QLineEdit* e : findChildren<QLineEdit*>())
    if (!FieldProblems::problem(e).isEmpty()) {
      for (int i = 0; i < tabs_->count(); ++i)
        if (tabs_->widget(i)->isAncestorOf(e)) tabs_->setCurrentIndex(i);
      e->setFocus();
      break;
    }
  show_message(QString("cannot %1: %2").arg(action, problems.join("; ")), true);
  show_error(QString("Cannot %1").arg(action),
             QString("%1 field(s) show a value that is not valid, so the scenario does not have it:\n\n- %2\n\n"
                     "Correct the value, or press Esc in the field (Edit > Undo) to go back to its last valid value.")
                 .arg(problems.size())
                 .arg(problems.join("\n- ")));
  return true;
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
    show_error("Cannot open the scenario", QString("%1\n\nfile: %2\nline %3, column %4\nkey: %5\n\n%6")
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
    const fs::path file = path.toStdString();
    const fs::path run = run_dir_of_state(file);
    const fs::path summary_file = run / "summary.json";
    if (!fs::exists(summary_file))
      throw std::runtime_error("no summary.json in " + run.string() + " names the scenario of this state");
    std::ifstream in(summary_file);
    const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
    if (summary.is_discarded() || !summary.contains("source_file"))
      throw std::runtime_error("cannot read the scenario's name from " + summary_file.string());
    const std::string source = summary["source_file"].get<std::string>();
    if (source.empty() || source == "<built-in default>")
      throw std::runtime_error("the run's summary.json names no scenario file to open with the state");
    std::string scenario_file = find_run_scenario(run, source);
    if (scenario_file.empty()) {
      // Not found from here: the user shows where it is.
      if (!ask_on_close_)
        throw std::runtime_error("the run's scenario '" + source + "' is found neither from " +
                                 fs::current_path().string() + " nor from " + run.string() + " and the folders above");
      const QString chosen =
          QFileDialog::getOpenFileName(this,
                                       QString("Where is the run's scenario %1?").arg(QString::fromStdString(source)),
                                       QString::fromStdString(run.parent_path().string()), "Scenarios (*.yaml *.yml)");
      if (chosen.isEmpty()) return false;
      scenario_file = chosen.toStdString();
    }
    if (!open_file(QString::fromStdString(scenario_file))) return false;
    // The engine runs the file's scenario, as `caldem run --resume` does, and
    // adopts the state: the process's references (the bed's initial height,
    // the punch's start) are those of the run, and Reset goes back to its
    // time 0. A recipe is generated again first (same seed, same structure).
    if (scenario_->electrode && scenario_->particles.empty()) {
      resume_after_generate_ = file.string();
      start_generation();
      show_message("generating the electrode again (same seed) to continue " + path);
      return true;
    }
    resume_from_ = file.string();
    start_engine(*scenario_);
    show_message("continuing " + path);
    return true;
  } catch (const std::exception& e) {
    show_error("Cannot open the state", QString("%1\n\n%2").arg(path, e.what()));
  }
  return false;
}

void MainWindow::save() {
  if (doc_.file().empty() || QFileInfo(QString::fromStdString(doc_.file())).absolutePath() == examples_dir())
    save_as_dialog();  // the shipped examples stay as shipped
  else save_to(QString::fromStdString(doc_.file()));
}

bool MainWindow::save_to(const QString& path) {
  if (refuse_while_invalid("save")) return false;
  try {
    doc_.save_as(path.toStdString());
  } catch (const std::exception& e) {
    show_error("Cannot save the scenario", e.what());
    return false;
  }
  undo_->setClean();
  QSettings().setValue("save_folder", QFileInfo(path).absolutePath());
  add_recent(QFileInfo(path).absoluteFilePath());
  refresh_title();
  // The output folder follows a scenario saved to a new place, unless the user chose one.
  if (!out_dir_custom_) {
    set_output_dir(default_output_dir());
    out_dir_custom_ = false;
  }
  std::string problem;
  try {
    doc_.resolve();
  } catch (const std::exception& e) {
    problem = e.what();
  }
  if (problem.empty()) show_message("saved " + path);
  else show_message("saved " + path + ", but it does not load: " + QString::fromStdString(problem), true);
  return true;
}

// Where Save As and Open start: the document's folder, unless it is the shipped
// examples' (those are not the user's to overwrite), else the last folder saved to.
QString MainWindow::save_folder() const {
  if (!doc_.file().empty()) {
    const QString dir = QFileInfo(QString::fromStdString(doc_.file())).absolutePath();
    if (dir != examples_dir()) return dir;
  }
  return QSettings().value("save_folder", QDir::homePath()).toString();
}

bool MainWindow::save_as_dialog() {
  if (refuse_while_invalid("save")) return false;
  const QString name = doc_.file().empty() ? QString::fromStdString(scenario_->name) + ".yaml"
                                           : QFileInfo(QString::fromStdString(doc_.file())).fileName();
  const QString path =
      QFileDialog::getSaveFileName(this, "Save scenario", QDir(save_folder()).filePath(name), "Scenarios (*.yaml)");
  return !path.isEmpty() && save_to(path);
}

bool MainWindow::maybe_save() {
  if (!ask_on_close_) return true;
  const QStringList invalid = invalid_fields();
  if (!invalid.isEmpty()) {
    const auto answer = QMessageBox::question(
        this, "Values not valid",
        QString("These fields show values that are not valid and are not in the scenario:\n\n- %1\n\nDiscard them?")
            .arg(invalid.join("\n- ")),
        QMessageBox::Discard | QMessageBox::Cancel);
    if (answer != QMessageBox::Discard) return false;
    take_back_invalid_fields();
  }
  if (!doc_.modified()) return true;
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
  const QString name =
      doc_.file().empty() ? QString("untitled") : QFileInfo(QString::fromStdString(doc_.file())).fileName();
  // A red field is a change the file does not have yet: it counts as unsaved.
  const bool unsaved = doc_.modified() || !invalid_fields().isEmpty();
  setWindowTitle(QString("%1%2 - caldem").arg(name, unsaved ? " *" : ""));
}

QString MainWindow::default_output_dir() const {
  // Absolute, so it does not depend on where the program was started: beside
  // the scenario file, or in the home folder for the shipped examples and a
  // scenario not saved yet.
  QString base;
  if (!doc_.file().empty()) {
    const QFileInfo f(QString::fromStdString(doc_.file()));
    if (f.absolutePath() != examples_dir() && QFileInfo(f.absolutePath()).isWritable()) base = f.absolutePath();
  }
  if (base.isEmpty()) base = QDir::homePath();
  return QDir(base).filePath("caldem-out/" + QString::fromStdString(scenario_ ? scenario_->name : "untitled"));
}

void MainWindow::show_empty_view() {
  // A scenario without particles yet (a recipe): its box and walls, none of the last scenario's particles.
  auto empty = std::make_shared<scenes::SceneSnapshot>();
  empty->version = scenes::next_snapshot_version();
  empty->scenario_name = scenario_->name;
  empty->box_x = scenario_->electrode ? scenario_->electrode->box_x : scenario_->box_x;
  empty->box_y = scenario_->electrode ? scenario_->electrode->box_y : scenario_->box_y;
  for (const Material& m : scenario_->materials) empty->material_names.push_back(m.name);
  for (const WallSpec& w : scenario_->walls) empty->walls.push_back({w.name, w.z, w.normal_sign, 0.0});
  view_->show_snapshot(empty);
  view_->apply_camera_preset(view_->view().camera == CameraPreset::custom ? CameraPreset::iso : view_->view().camera);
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
  generated_recipe_.clear();
  resume_after_generate_.clear();
  resume_from_.clear();
  undo_->clear();
  if (!out_dir_custom_) {
    out_dir_ = default_output_dir();
    out_dir_edit_->setText(out_dir_);
  }
  out_dir_note_->setText(
      "A setting of this window, not saved in the scenario file (<tt>caldem run</tt> writes to "
      "<tt>caldem-out/&lt;name&gt;</tt> where it is started, or to <tt>--out</tt>). By default beside the scenario "
      "file, or in your home folder for the shipped examples.");
  // The view starts as the scenario's first render view asks.
  if (!scenario_->render.views.empty()) {
    const RenderView& rv = scenario_->render.views.front();
    color_by_->setCurrentText(to_string(rv.color_by));
    color_map_->setCurrentText(QString::fromStdString(rv.color_map));
    chains_->setChecked(rv.layers.force_chains);
    threshold_->setValue(rv.chain_threshold);
  }
  rebuild_editors();
  tabs_->setCurrentIndex(scenario_->electrode ? 0 : 2);
  refresh_title();
  reset_status();
  show_empty_view();
  fresh_view_ = true;
  start_engine(*scenario_);
  apply_view_controls();
}

void MainWindow::rebuild_editors() {
  recipe_->build(doc_, *scenario_);
  materials_->build(doc_, *scenario_);
  contacts_->build(doc_, *scenario_);
  process_->build(doc_, *scenario_);
  rebuild_output_form();
}

void MainWindow::rebuild_output_form() {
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
  out.push_back({"state every", dim::none, "-", 0, 0, inf, true, true,
                 "steps between saved states (states/state_N.cdst, which File > Open State and caldem run "
                 "--resume continue; 0: none)"});
  values["state every"] = static_cast<double>(scenario_->output.state_every);
  out.push_back({"snapshot every", dim::none, "-", 0, 0, inf, true, true,
                 "steps between PNG snapshots of the render: section's views (0: none)"});
  values["snapshot every"] = static_cast<double>(scenario_->render.snapshot_every);
  out.push_back({"paraview every", dim::none, "-", 0, 0, inf, true, true,
                 "steps between ParaView files (paraview/*.vtp; 0: none)"});
  values["paraview every"] = static_cast<double>(scenario_->render.paraview_every);
  output_form_->build(out, values, {"run steps", "output every", "state every", "snapshot every", "paraview every"});
}

// ---- export

void MainWindow::export_picture(const QString& path, int width, int height) {
  std::shared_ptr<const scenes::SceneSnapshot> snapshot;
  if (const scenes::SceneSnapshot* s = view_->snapshot()) snapshot = std::make_shared<scenes::SceneSnapshot>(*s);
  RenderView v = view_->view();
  if (v.camera == CameraPreset::custom) v.camera = CameraPreset::iso;
  show_message(QString("drawing a %1 x %2 picture...").arg(width).arg(height));
  QMetaObject::invokeMethod(exports_, [e = exports_, snapshot, v, width, height, path] {
    e->picture(snapshot, v, width, height, path);
  });
}

QStringList MainWindow::export_plots(const QString& dir) {
  QString problem;
  QStringList files = plots_->save_pngs(dir, 2.0, &problem);
  const QString csv = QDir(dir).filePath("live_curves.csv");
  if (problem.isEmpty() && plots_->save_csv(csv, &problem)) files << csv;
  if (problem.isEmpty()) show_message(QString("plots saved: %1 files in %2").arg(files.size()).arg(dir));
  else show_message("could not save the plots: " + problem, true);
  return files;
}

void MainWindow::picture_dialog() {
  auto* dialog = new QDialog(this);
  dialog->setObjectName("picture_dialog");
  dialog->setWindowTitle("Export picture");
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  auto* form = new QFormLayout(dialog);
  auto* width = new QSpinBox(dialog);
  auto* height = new QSpinBox(dialog);
  width->setObjectName("picture_width");
  height->setObjectName("picture_height");
  for (QSpinBox* b : {width, height}) {
    b->setRange(64, 8192);
    b->setSuffix(" px");
  }
  const QSettings settings;
  width->setValue(settings.value("picture_width", 1920).toInt());
  height->setValue(settings.value("picture_height", 1200).toInt());
  auto* note = new QLabel("The view's colours, layers and clip with the camera preset chosen last (iso, front, side, "
                          "top); text is scaled to the picture.",
                          dialog);
  note->setWordWrap(true);
  note->setStyleSheet("color: #555;");
  form->addRow("width", width);
  form->addRow("height", height);
  form->addRow(note);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel, dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::reject);
  connect(buttons, &QDialogButtonBox::accepted, dialog, [this, dialog, width, height] {
    const QString path = QFileDialog::getSaveFileName(
        this, "Save the picture",
        QDir(QFileInfo(out_dir_).absolutePath()).filePath(QString::fromStdString(scenario_->name) + ".png"),
        "PNG (*.png)");
    if (path.isEmpty()) return;
    QSettings settings;
    settings.setValue("picture_width", width->value());
    settings.setValue("picture_height", height->value());
    export_picture(path, width->value(), height->value());
    dialog->accept();
  });
  dialog->open();
}

void MainWindow::plots_dialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, "Save the plots (PNG) and the curves (CSV) into",
                                                        QFileInfo(out_dir_).absolutePath());
  if (!dir.isEmpty()) export_plots(dir);
}

}  // namespace caldem::widgets
