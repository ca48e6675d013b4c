// One run of a scenario, as every front end drives it: `caldem run`, `batch`,
// `sweep`, `calibrate` (through run_scenario, runner.h) and the GUI's worker
// thread (widgets/engine_worker.h) all step the engine here, so a scenario
// writes the same files whichever started it. The driver owns the loop's
// bookkeeping: the engine (new, or continuing a saved state), the output rows
// at the scenario's interval, the process's curves, the states it saves, the
// warnings, and the outputs at the end (or after an error). Front ends add
// only what is theirs through hooks: pictures after a row, a progress line,
// and the work between steps (the GUI's edits and mailbox).
#pragma once

#include <chrono>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "core/engine/engine.h"
#include "core/io/atomic_file.h"
#include "core/process/process.h"
#include "core/run/outputs.h"

namespace caldem {

class RunDriver {
 public:
  struct Options {
    std::string out_dir = "caldem-out";
    // A state file saved by a run of the same scenario (output.state_every):
    // the run continues from it, bit for bit; the curves start at its step.
    std::string resume_from;
    std::ostream* progress = nullptr;  // a progress line, rewritten in place
    // Called after each output row (pictures, the GUI's due snapshots).
    std::function<void(const Engine&)> on_output;
    // Every step keeps its pairs' results (the GUI's live force chains read
    // them at any step); otherwise only the steps whose outputs read them.
    bool keep_all_pair_results = false;
    // The output folder is made (and so tested) when the driver is made;
    // false: when advance() first steps (the GUI: opening a file writes nothing).
    bool make_out_dir_at_start = true;
  };

  // Makes the engine and records the first row. Throws before any file is
  // written: std::runtime_error when the output folder cannot be made or the
  // state is not of this scenario, SimulationError when the scenario cannot
  // be set up.
  RunDriver(const Scenario& scenario, Options options);
  ~RunDriver();

  enum class Stop { end, steps, asked };
  // Steps until the end of the run, `max_steps` steps (< 0: no limit), or
  // until `between` (called after every step) returns true. A SimulationError
  // is recorded, the outputs of the last state are written, and it is
  // rethrown. A SIGINT or SIGTERM (run/interrupt.h, once catch_interrupts()
  // was called) ends the run after its step: outputs, a state file in
  // states/, status "interrupted", then Interrupted is thrown.
  Stop advance(int64_t max_steps = -1, const std::function<bool()>& between = {});

  // The run's end: the scenario's run length, or its process's motion done.
  bool at_end() const;
  // Writes timeseries.csv, particles_final.csv, summary.json, the process's
  // files and bonds_broken.csv (once; later calls return the same list) and
  // returns their names relative to the output folder. `extra_warnings` go
  // into summary.json with the driver's own.
  const std::vector<std::string>& finish(const std::vector<std::string>& extra_warnings = {});
  bool finished() const { return finished_; }

  // Replaces the contact entry of its pair of materials between steps (a new
  // Model, engine.h); the outputs describe the run with it from then on.
  void set_contact(const ContactSpec& spec);

  const Engine& engine() const { return *engine_; }
  const Scenario& scenario() const { return engine_->scenario(); }
  const TimeSeries& series() const { return *series_; }
  const ProcessRecorder* process() const { return process_.get(); }
  const RunStats& stats() const { return stats_; }
  const std::vector<std::string>& warnings() const { return stats_.warnings; }
  const std::string& out_dir() const { return options_.out_dir; }
  // Another output folder for what the run writes from now on.
  void set_out_dir(const std::string& dir);
  // Lets go of the output folder's lock (.caldem.lock) once its outputs are
  // written, for a driver that lives on (the GUI's); a later write takes it again.
  void release_out_dir();
  // Wall-clock seconds spent in advance() so far.
  double stepping_seconds() const { return stepping_seconds_; }

 private:
  Options options_;
  std::unique_ptr<Engine> engine_;
  std::unique_ptr<TimeSeries> series_;
  std::unique_ptr<ProcessRecorder> process_;
  std::vector<ContactSpec> contacts_;  // the engine's contact entries, with the edits applied
  RunStats stats_;
  std::vector<std::string> files_;
  bool finished_ = false;
  bool out_dir_made_ = false;
  std::unique_ptr<OutputFolderLock> folder_;  // held while the run writes into it
  double stepping_seconds_ = 0.0;
  std::chrono::steady_clock::time_point last_progress_{};

  void record();
  void save_state_if_due(bool now = false);
  void take_out_dir();
  void progress_line(bool last);
  void write_outputs();
};

// Warnings for bond laws whose damping (gimenez2018 eq. 12, per step) relaxes
// the bond loads within a small part of a run of `steps` steps of `dt`; they
// go into summary.json with the process's warnings.
std::vector<std::string> bond_damping_warnings(const Scenario& scenario, double dt, int64_t steps);

}  // namespace caldem
