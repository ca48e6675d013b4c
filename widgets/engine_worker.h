// The engine on its own thread. The worker owns the run (core/run/run_driver.h,
// the loop `caldem run` uses, so a GUI run records the same rows, saves the
// same states and writes the same files) and steps it; the GUI never touches
// it. Between steps it applies the queued parameter edits
// (RunDriver::set_contact), and at a steady rate (15 Hz) leaves the newest sample and status
// in a mailbox that the GUI empties when it is ready. A snapshot for the view
// (a copy of every particle and contact, serial work while the engine's other
// threads wait) goes with a publication only when the view asked for one
// (want_snapshot): the view asks when its frame budget lets it draw, so the
// engine copies as many snapshots as the view draws and no more, and a slow
// frame never queues work or slows the engine beyond the cost of its copy.
// With `pictures`, it also hands the snapshots due at the output rows
// (picture_due) to the pictures' thread (run_pictures_gui.h); the row at
// the start goes out when the engine first runs, so opening a file writes
// nothing.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <QObject>
#include <QString>
#include <QStringList>

#include "core/engine/engine.h"
#include "core/run/run_driver.h"
#include "scenes/snapshot.h"
#include "widgets/live_plots.h"
#include "widgets/run_pictures_gui.h"

namespace caldem::widgets {

struct WorkerStatus {
  bool ready = false;  // an engine exists
  bool running = false;
  int64_t step = 0, total_steps = 0;
  double time = 0.0;
  size_t particles = 0;
  double steps_per_second = 0.0;           // while running, over the last second
  double particle_steps_per_second = 0.0;  // over the run loops' wall time since Reset
  int64_t edits_applied = 0;
  double publish_ms = 0.0;        // cost of the last snapshot, ms
  uint64_t epoch = 0;             // of the Reset that made the engine
  double inertial_number = -1.0;  // of the bed under the plate (process/analysis.h); < 0: no loaded plate
  double quasi_static_limit = 1e-3;
  std::string message;  // the last error or note
};

struct Publication {
  std::shared_ptr<const scenes::SceneSnapshot> snapshot;
  std::vector<LiveSample> samples;  // since the last take, in order
  WorkerStatus status;
};

class EngineWorker : public QObject {
  Q_OBJECT
 public:
  explicit EngineWorker(QObject* parent = nullptr);
  ~EngineWorker() override;

  // Thread-safe, from the GUI. A pause stops every run queued before it,
  // also one the worker has not begun yet (Run, then at once Reset or Open).
  void request_pause() { paused_through_ = runs_queued_.load(); }
  // The ticket of the next run(), taken on the GUI thread as it queues it.
  uint64_t next_run() { return ++runs_queued_; }
  void queue_contact(const ContactSpec& spec);
  Publication take();  // what was published since the last take
  void set_publish_hz(double hz) { publish_interval_ms_ = 1000.0 / hz; }
  // The next publication while running carries a snapshot (paused, every one does).
  void want_snapshot() { snapshot_wanted_ = true; }
  int64_t snapshots_taken() const { return snapshots_taken_; }

  // Run on the worker thread (QMetaObject::invokeMethod).
  // epoch tags what it publishes, so the GUI can drop what an older engine sent.
  // A new engine for `scenario`; with `resume_from` (a saved state of a run of
  // this scenario, io/state_file.h) it adopts that state and continues it.
  void reset(const Scenario& scenario, const std::string& out_dir, uint64_t epoch, bool pictures = false,
             const std::string& resume_from = "");
  void run(int64_t steps, uint64_t ticket);  // steps < 0: to the end of the scenario's run
  void set_output_dir(const std::string& dir);

 signals:
  void published();  // the mailbox has something new
  void stopped();    // the run loop returned (paused, N steps done, end, error)
  void run_finished(const QString& out_dir, const QStringList& files);
  void failed(const QString& message);
  void picture_due(std::shared_ptr<const caldem::scenes::SceneSnapshot> snapshot,
                   caldem::widgets::PictureSchedule::Due due, quint64 epoch);

 private:
  std::unique_ptr<RunDriver> driver_;
  const Engine* engine_ = nullptr;  // the driver's
  // Runs are numbered as the GUI queues them; a run stops once a pause came after it was queued.
  std::atomic<uint64_t> runs_queued_{0}, paused_through_{0};
  uint64_t ticket_ = 0;  // of the run in progress
  std::atomic<bool> snapshot_wanted_{true};
  std::atomic<int64_t> snapshots_taken_{0};
  std::mutex edits_mutex_;
  std::vector<ContactSpec> edits_;
  int64_t edits_applied_ = 0;
  int64_t stepped_since_reset_ = 0;
  double publish_interval_ms_ = 1000.0 / 15.0;
  double last_publish_ms_ = 0.0;
  uint64_t epoch_ = 0;
  std::unique_ptr<PictureSchedule> pictures_;
  std::shared_ptr<const scenes::SceneSnapshot> first_picture_;  // the start's, until the engine runs
  PictureSchedule::Due first_due_;
  double mean_diameter_ = 0.0, mean_density_ = 0.0;  // of the particles, for the inertial number
  double inertial_number() const;

  std::mutex mailbox_mutex_;
  Publication mailbox_;
  std::vector<LiveSample> pending_samples_;
  bool mailbox_full_ = false;

  WorkerStatus status(bool running, double rate) const;
  void publish(bool running, double rate, bool with_snapshot = true);
  LiveSample live_sample() const;
  void apply_edits();
  void on_output_row(const Engine& engine);  // the pictures due at an output row
  bool between_steps(double& rate);          // after each step: edits, mailbox; true to stop
  struct LoopClock {
    std::chrono::steady_clock::time_point last_publish, rate_start;
    int64_t rate_steps = 0;
    double last_snapshot_ms = 0.0;
    std::chrono::steady_clock::time_point last_snapshot;
  };
  LoopClock loop_;
  void write_outputs();
};

}  // namespace caldem::widgets
