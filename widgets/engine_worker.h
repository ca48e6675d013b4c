// The engine on its own thread. The worker owns the Engine and steps it; the
// GUI never touches it. Between steps it applies the queued parameter edits
// (Engine::set_contact), records the time series at the scenario's output
// interval, and at a steady rate (15 Hz, or slower when a snapshot is costly:
// snapshots take at most a tenth of the worker's time) leaves the newest snapshot, sample
// and status in a mailbox that the GUI empties when it is ready: a slow frame
// never queues work or slows the engine beyond the cost of the copy.
// A run that reaches the end of the scenario writes the files `caldem run`
// writes (run/outputs.h and the process's files), with the same values: rows
// are recorded at the same steps and the run ends where the runner's does.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <QObject>
#include <QString>
#include <QStringList>

#include "core/engine/engine.h"
#include "core/process/process.h"
#include "core/run/outputs.h"
#include "scenes/snapshot.h"
#include "widgets/live_plots.h"

namespace caldem::widgets {

struct WorkerStatus {
  bool ready = false;    // an engine exists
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
  std::string message;            // the last error or note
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

  // Thread-safe, from the GUI.
  void request_pause() { pause_requested_ = true; }
  void queue_contact(const ContactSpec& spec);
  Publication take();  // what was published since the last take
  void set_publish_hz(double hz) { publish_interval_ms_ = 1000.0 / hz; }

  // Run on the worker thread (QMetaObject::invokeMethod).
  // epoch tags what it publishes, so the GUI can drop what an older engine sent.
  void reset(const Scenario& scenario, const std::string& out_dir, uint64_t epoch);
  void run(int64_t steps);  // < 0: to the end of the scenario's run
  void set_output_dir(const std::string& dir) { out_dir_ = dir; }

 signals:
  void published();  // the mailbox has something new
  void stopped();    // the run loop returned (paused, N steps done, end, error)
  void run_finished(const QString& out_dir, const QStringList& files);
  void failed(const QString& message);

 private:
  std::unique_ptr<Engine> engine_;
  std::unique_ptr<TimeSeries> series_;
  std::unique_ptr<ProcessRecorder> process_;  // the process's curves, as the runner records them
  std::string out_dir_;
  std::atomic<bool> pause_requested_{false};
  std::mutex edits_mutex_;
  std::vector<ContactSpec> edits_;
  int64_t edits_applied_ = 0;
  double stepping_seconds_ = 0.0;
  int64_t stepped_since_reset_ = 0;
  double publish_interval_ms_ = 1000.0 / 15.0;
  double last_publish_ms_ = 0.0;
  bool finished_ = false;
  uint64_t epoch_ = 0;
  double mean_diameter_ = 0.0, mean_density_ = 0.0;  // of the particles, for the inertial number
  double inertial_number() const;

  std::mutex mailbox_mutex_;
  Publication mailbox_;
  std::vector<LiveSample> pending_samples_;
  bool mailbox_full_ = false;

  WorkerStatus status(bool running, double rate) const;
  void publish(bool running, double rate);
  void apply_edits();
  void record();  // an output row: time series and process, as run/runner.cpp does
  bool at_end() const;
  void write_outputs(const std::string& error);
};

}  // namespace caldem::widgets
