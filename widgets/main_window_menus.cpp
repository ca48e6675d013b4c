// The main window's menu bar (File with its sweeps, examples and exports,
// Edit, View, Run, Help) and its tool bar (main_window.h).
#include "widgets/main_window.h"

#include <QAction>
#include <QCheckBox>
#include <QDesktopServices>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenuBar>
#include <QMessageBox>
#include <QSplitter>
#include <QStyle>
#include <QToolBar>
#include <QUndoStack>
#include <QUrl>

#include "widgets/param_form.h"
#include "widgets/vtk_view.h"

namespace caldem::widgets {

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&New", QKeySequence::New, this, &MainWindow::new_asked);
  file->addAction("&Open...", QKeySequence::Open, this, &MainWindow::open_asked);
  file->addAction("Open &State...", this, [this] {
    if (!maybe_save()) return;
    const QString path = QFileDialog::getOpenFileName(this, "Open a saved state", out_dir_, "States (*.cdst)");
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
  QAction* save = file->addAction("&Save", QKeySequence::Save, this, &MainWindow::save);
  save->setObjectName("action_save");
  QAction* save_as = file->addAction("Save &As...", this, [this] { save_as_dialog(); });
  save_as->setObjectName("action_save_as");
  // Ctrl+Shift+S on every platform (QKeySequence::SaveAs has none on some).
  QList<QKeySequence> keys = QKeySequence::keyBindings(QKeySequence::SaveAs);
  if (!keys.contains(QKeySequence("Ctrl+Shift+S"))) keys.prepend(QKeySequence("Ctrl+Shift+S"));
  save_as->setShortcuts(keys);
  file->addSeparator();
  file->addAction("Export &Picture...", this, &MainWindow::picture_dialog)->setObjectName("action_export_picture");
  file->addAction("Export P&lots...", this, &MainWindow::plots_dialog)->setObjectName("action_export_plots");
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  // A red field holds the newest thing the user typed: Undo takes it back
  // first, then the document's changes one by one.
  auto* undo = new QAction("&Undo", this);
  undo->setObjectName("action_undo");
  undo->setShortcuts(QKeySequence::Undo);
  auto* redo = new QAction("&Redo", this);
  redo->setObjectName("action_redo");
  QList<QKeySequence> redo_keys = QKeySequence::keyBindings(QKeySequence::Redo);
  for (const char* k : {"Ctrl+Shift+Z", "Ctrl+Y"})
    if (!redo_keys.contains(QKeySequence(k))) redo_keys << QKeySequence(k);
  redo->setShortcuts(redo_keys);
  auto refresh = [this, undo, redo] {
    const bool red = !invalid_fields().isEmpty();
    undo->setEnabled(red || undo_->canUndo());
    undo->setText(red ? "&Undo the values not valid" : undo_->canUndo() ? "&Undo " + undo_->undoText() : "&Undo");
    redo->setEnabled(undo_->canRedo());
    redo->setText(undo_->canRedo() ? "&Redo " + undo_->redoText() : "&Redo");
  };
  connect(undo_, &QUndoStack::indexChanged, this, refresh);
  connect(&field_problems(), &FieldProblems::changed, this, refresh);
  refresh();
  connect(undo, &QAction::triggered, this, [this] {
    if (!invalid_fields().isEmpty()) take_back_invalid_fields();
    else undo_->undo();
  });
  connect(redo, &QAction::triggered, undo_, &QUndoStack::redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  edit->addAction("&Take Back Values Not Valid", this, &MainWindow::take_back_invalid_fields)
      ->setToolTip("Every red field back to its last valid value (Esc in one field does this for it)");

  QMenu* view = menuBar()->addMenu("&View");
  QMenu* camera = view->addMenu("&Camera");
  for (CameraPreset c : {CameraPreset::iso, CameraPreset::front, CameraPreset::side, CameraPreset::top})
    camera->addAction(to_string(c), this, [this, c] { view_->apply_camera_preset(c); });
  view->addSeparator();
  for (QCheckBox* box : {chains_, bonds_, tools_, box_, clip_}) {
    QAction* a = view->addAction(box->text());
    a->setCheckable(true);
    a->setChecked(box->isChecked());
    connect(a, &QAction::toggled, box, &QCheckBox::setChecked);
    connect(box, &QCheckBox::toggled, a, &QAction::setChecked);
  }
  view->addSeparator();
  const std::pair<const char*, int> panels[] = {{"&Editors", 0}, {"&Plots", 2}};
  for (const auto& [name, index] : panels) {
    QAction* a = view->addAction(name);
    a->setCheckable(true);
    a->setChecked(true);
    connect(a, &QAction::toggled, this, [this, index](bool on) { split_->widget(index)->setVisible(on); });
  }

  QMenu* run = menuBar()->addMenu("&Run");
  run->addAction(run_pause_action_);
  run->addAction(run_action_);
  run->addAction(pause_action_);
  run->addAction(step_action_);
  run->addAction(reset_action_);

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("&Scenario Format", this, [this] {
    const QString doc = QDir(QString::fromUtf8(CALDEM_RESOURCE_DIR)).filePath("../docs/scenario.md");
    if (!QFileInfo::exists(doc) || !QDesktopServices::openUrl(QUrl::fromLocalFile(QFileInfo(doc).absoluteFilePath())))
      show_message("the scenario format is described in docs/scenario.md of the source tree", true);
  });
  help->addAction("&Keyboard Shortcuts", this, [this] {
    QMessageBox::information(
        this, "Keyboard shortcuts",
        "Space\trun / pause\nF5 / F6\trun / pause\nCtrl+Z\tundo an edit (in a field: its typing)\n"
        "Ctrl+Shift+Z, Ctrl+Y\tredo\nEsc\ta red field back to its last valid value\nCtrl+S\tsave\n"
        "Ctrl+Shift+S\tsave as\nCtrl+O\topen\nCtrl+N\tnew\n\n3-D view: left drag turns, middle or Shift+left "
        "drag pans, wheel or right drag zooms.\nPlots: the mouse over a curve reads its values out.");
  });
  help->addAction("&About caldem", this, [this] {
    QMessageBox::about(this, "About caldem",
                       QString("<b>caldem %1</b><p>DEM simulation of the calendering of lithium-ion battery "
                               "electrodes: build a virtual electrode, compact or calender it, look at it, "
                               "measure it.</p><p>The physics follows the papers cited beside every law "
                               "(docs/validation.md).</p>")
                           .arg(CALDEM_VERSION));
  });
}

void MainWindow::new_asked() {
  if (maybe_save()) new_scenario();
}

void MainWindow::open_asked() {
  if (!maybe_save()) return;
  const QString path = QFileDialog::getOpenFileName(this, "Open scenario", save_folder(), "Scenarios (*.yaml *.yml)");
  if (!path.isEmpty()) open_file(path);
}

void MainWindow::build_toolbar() {
  QToolBar* bar = addToolBar("Run");
  bar->setObjectName("run_toolbar");
  bar->setMovable(false);
  bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  auto icon = [this](QStyle::StandardPixmap p) { return style()->standardIcon(p); };
  bar->addAction(icon(QStyle::SP_FileDialogNewFolder), "New", this, &MainWindow::new_asked);
  bar->addAction(icon(QStyle::SP_DialogOpenButton), "Open", this, &MainWindow::open_asked);
  bar->addAction(icon(QStyle::SP_DialogSaveButton), "Save", this, &MainWindow::save);
  bar->addSeparator();
  build_run_controls(bar);
  bar->addSeparator();
  QAction* picture = bar->addAction(icon(QStyle::SP_DesktopIcon), "Picture...", this, &MainWindow::picture_dialog);
  picture->setToolTip("Save the 3-D view as PNG at a size you choose");
}

}  // namespace caldem::widgets
