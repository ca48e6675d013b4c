// The main window's run controls (Run, Pause, Step N, Reset) and the engine
// behind them: the engine's and the pictures' threads, the hand-off of each
// publication to the view, the plots and the status bar, and the run's
// outputs (main_window.h).
#include "widgets/main_window.h"

#include <cmath>

#include <yaml-cpp/yaml.h>
#include <QAction>
#include <QLabel>
#include <QLineEdit>
#include <QSpinBox>
#include <QStyle>
#include <QToolBar>

#include "core/run/prepare.h"
#include "widgets/engine_worker.h"
#include "widgets/live_plots.h"
#include "widgets/run_pictures_gui.h"
#include "widgets/vtk_view.h"

namespace caldem::widgets {

namespace {

// "7 h 55 min", "12 min 30 s", "45 s".
QString duration_text(double seconds) {
  const long s = std::lround(seconds);
  if (s >= 3600) return QString("%1 h %2 min").arg(s / 3600).arg((s / 60) % 60, 2, 10, QChar('0'));
  if (s >= 60) return QString("%1 min %2 s").arg(s / 60).arg(s % 60, 2, 10, QChar('0'));
  return QString("%1 s").arg(s);
}

}  // namespace

// The engine on its thread and the pictures on theirs, started, their signals wired to this window.
void MainWindow::start_threads() {
  worker_ = new EngineWorker();
  worker_->moveToThread(&worker_thread_);
  connect(&worker_thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &EngineWorker::published, this, &MainWindow::on_published, Qt::QueuedConnection);
  connect(worker_, &EngineWorker::stopped, this, &MainWindow::on_stopped, Qt::QueuedConnection);
  connect(
      worker_, &EngineWorker::failed, this,
      [this](const QString& m) {
        if (m.startsWith("cannot start the engine") && scenario_ && scenario_->electrode &&
            scenario_->particles.empty() && !generated_)
          show_message(generating_ ? "generating the electrode structure..."
                                   : "This scenario is a recipe: press Generate (Recipe tab) to build its "
                                     "structure, then Run");
        else show_message(m, true);
      },
      Qt::QueuedConnection);
  connect(
      worker_, &EngineWorker::run_finished, this,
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
  exports_ = new RunPicturesGui(Scenario{}, std::string());
  exports_->moveToThread(&pictures_thread_);
  connect(
      exports_, &RunPicturesGui::picture_written, this,
      [this](const QString& path, const QString& problem) {
        if (problem.isEmpty()) show_message("picture saved to " + path);
        else show_message("could not draw the picture: " + problem, true);
        emit picture_exported(path, problem);
      },
      Qt::QueuedConnection);
}

void MainWindow::build_run_controls(QToolBar* bar) {
  auto icon = [this](QStyle::StandardPixmap p) { return style()->standardIcon(p); };
  run_action_ = bar->addAction(icon(QStyle::SP_MediaPlay), "Run", this, &MainWindow::run);
  run_action_->setShortcut(Qt::Key_F5);
  pause_action_ = bar->addAction(icon(QStyle::SP_MediaPause), "Pause", this, &MainWindow::pause);
  pause_action_->setShortcut(Qt::Key_F6);
  // Space toggles; a text field takes its Space itself (it overrides the shortcut).
  run_pause_action_ = new QAction("Run / Pause", this);
  run_pause_action_->setObjectName("action_run_pause");
  run_pause_action_->setShortcut(Qt::Key_Space);
  connect(run_pause_action_, &QAction::triggered, this, [this] { running_ ? pause() : run(); });
  addAction(run_pause_action_);
  step_action_ =
      bar->addAction(icon(QStyle::SP_MediaSeekForward), "Step", this, [this] { step_n(step_count_->value()); });
  step_count_ = new QSpinBox(bar);
  step_count_->setRange(1, 100000000);
  step_count_->setValue(100);
  step_count_->setSuffix(" steps");
  step_count_->setToolTip("Step N: the number of steps the Step button runs");
  bar->addWidget(step_count_);
  reset_action_ = bar->addAction(icon(QStyle::SP_BrowserReload), "Reset", this, &MainWindow::reset);
  reset_action_->setToolTip("Rebuild the engine from the scenario as it is now (time 0)");
}

void MainWindow::start_engine(const Scenario& s) {
  plots_->clear();
  // What the porosity readout needs of this structure (the solid volume is constant).
  BedGeometry bed;
  for (const ParticleInit& p : s.particles) bed.solid_volume += 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius;
  bed.area = s.box_x * s.box_y;
  for (const WallSpec& w : s.walls)
    if (w.normal_sign > 0) {
      bed.floor = w.z;
      break;
    }
  plots_->set_bed(bed);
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
    connect(
        pictures_, &RunPicturesGui::finished, this,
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

// The pictures of an engine a Reset replaced, or of the closing window:
// deleted on their thread.
void MainWindow::drop_pictures() {
  if (!pictures_) return;
  // The pictures of a run not finished are not waited for (nor drawn); those
  // of a finished run (its files wait for them) are drawn to the end.
  if (run_files_.isEmpty()) pictures_->drop();
  run_files_.clear();
  disconnect(worker_, &EngineWorker::picture_due, pictures_, nullptr);
  pictures_->deleteLater();
  pictures_ = nullptr;
}

void MainWindow::outputs_done(const QString& dir, const QStringList& files) {
  run_files_.clear();
  // The count in the status bar (a list of pictures would push the step and
  // the inertial number out of it), the names in its tooltip.
  show_message(QString("run finished: %1 files written to %2").arg(files.size()).arg(dir));
  message_label_->setToolTip(files.join("\n"));
  emit outputs_written(dir);
}

void MainWindow::run() {
  if (running_ || refuse_while_invalid("run")) return;
  running_ = true;
  view_->set_running(true);
  update_run_actions();
  QMetaObject::invokeMethod(worker_, [w = worker_, ticket = worker_->next_run()] { w->run(-1, ticket); });
}

void MainWindow::step_n(int64_t n) {
  if (running_ || refuse_while_invalid("step")) return;
  running_ = true;
  view_->set_running(true);
  update_run_actions();
  QMetaObject::invokeMethod(worker_, [w = worker_, n, ticket = worker_->next_run()] { w->run(n, ticket); });
}

void MainWindow::pause() {
  if (worker_) worker_->request_pause();
}

void MainWindow::reset() {
  pause();
  if (refuse_while_invalid("reset")) return;
  try {
    scenario_ = doc_.resolve();
  } catch (const std::exception& e) {
    show_error("The scenario is not valid", e.what());
    return;
  }
  QString note;
  Scenario s;
  try {
    s = generated_ ? on_generated_structure(note) : *scenario_;
  } catch (const std::exception& e) {
    show_error("The process cannot be set up on the generated structure", e.what());
    return;
  }
  start_engine(s);
  show_message("reset to time 0" + note, !note.isEmpty());
}

std::string MainWindow::recipe_key() const {
  YAML::Emitter recipe;
  if (const YAML::Node e = doc_.root()["electrode"]) recipe << e;
  return std::string(recipe.c_str()) + "\nseed: " + std::to_string(scenario_->seed) +
         "\nbond law: " + (names_a_bond_law(*scenario_) ? "yes" : "no");
}

Scenario MainWindow::on_generated_structure(QString& note) const {
  Scenario s = *scenario_;
  if (!s.electrode || !s.particles.empty()) return s;  // no longer a recipe: the document's particles
  RunBed bed{generated_->particles, generated_->bonds, generated_->box_x};
  s.box_y = generated_->box_y;  // the box the particles were built in, whatever the recipe's is now
  // After an edit of the recipe the structure is kept, not dropped: the user
  // goes on seeing and running what they built (dropping it would leave an
  // empty box until Generate), and is told it is not the edited recipe's.
  if (recipe_key() != generated_recipe_)
    note = "; the structure was generated before the recipe was edited: Generate (Recipe tab) builds the edited "
           "recipe's";
  drop_bonds_without_a_law(s, bed);  // as caldem run does: the engine refuses bonds without a law
  if (bed.bonds_dropped) note += "; its binder bonds dropped: no contact entry names a bond law";
  place_on_bed(s, std::move(bed));
  return s;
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
    view_->show_snapshot(p.snapshot);
    if (fresh_view_) {  // the first of a new document: its camera, its clip extent
      fresh_view_ = false;
      apply_view_controls();
      view_->apply_camera_preset(view_->view().camera == CameraPreset::custom ? CameraPreset::iso
                                                                              : view_->view().camera);
    }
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
  if (st.running && st.steps_per_second > 0 && st.total_steps > st.step) {
    const double left = (st.total_steps - st.step) / st.steps_per_second;
    const bool process = scenario_ && scenario_->process.kind != ProcessSpec::Kind::none;
    eta_label_->setText(QString("%1%2 left").arg(process ? "at most " : "", duration_text(left)));
  } else if (!st.running) {
    eta_label_->clear();
  }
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

}  // namespace caldem::widgets
