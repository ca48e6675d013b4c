// The files a run writes: timeseries.csv, particles_final.csv, summary.json.
// One header row per CSV, units in the header; every file written atomically.
#pragma once

#include <string>
#include <vector>

#include "core/analysis/overlaps.h"
#include "core/engine/engine.h"

namespace caldem {

class TimeSeries {
 public:
  // The columns of the engine's scenario: its walls, bonds and heat; with
  // checks.on_overlap: warn, the overlap census of each row (analysis/overlaps.h).
  explicit TimeSeries(const Engine& engine);
  TimeSeries(const Scenario& scenario, bool with_bonds);
  void record(const Engine& engine);
  // A row from diagnostics worked out elsewhere (the decomposed run,
  // parallel/); not with the overlap census, which needs the engine.
  void record(const Diagnostics& d, const State& state);
  std::string csv() const;
  // summary.json's "overlaps" (checks.on_overlap: warn), else empty.
  std::string overlaps_json(const Engine& engine) const;
  std::string overlap_warning(const Engine& engine) const;
  size_t rows() const { return rows_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& data() const { return rows_; }

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  bool with_bonds_ = false, with_heat_ = false, with_overlaps_ = false;
  OverlapCensus deepest_, last_;
  std::vector<double> row_of(const Diagnostics& d, const State& state) const;
};

std::string particles_csv(const Engine& engine);
std::string particles_csv(const Scenario& scenario, const ParticleArrays& particles);
// Every bond that broke: time, step, ends, tensile or shear, where, stresses.
std::string broken_bonds_csv(const Engine& engine);
std::string broken_bonds_csv(const std::vector<BrokenBond>& broken);

struct RunStats {
  int64_t steps = 0;         // the step the run ended at
  int64_t first_step = 0;    // the step it started from (a resumed run's state)
  std::string resumed_from;  // the state file it resumed from, or empty
  double wall_seconds = 0.0;
  int threads = 1;
  int ranks = 1;                               // MPI ranks of a decomposed run (parallel/)
  int64_t migrations = 0, most_ghosts = 0;     // its particles that changed rank, the most ghosts on a rank
  int64_t recuts = 0;                          // rebuilds that moved its cuts to follow the work
  double most_imbalance = 1.0;                 // the most loaded rank's work over the mean, the largest at a rebuild
  std::vector<double> mpi_seconds, mpi_bytes;  // per rank: in MPI calls (waits included), handed to MPI for others
  std::string error;                           // empty when the run finished
  bool interrupted = false;                    // stopped by SIGINT or SIGTERM after a whole step (run/interrupt.h)
  std::string process_json;                    // the process's numbers (process/process.h), a JSON object
  std::string overlaps_json;                   // TimeSeries::overlaps_json
  std::vector<std::string> warnings;
};

std::string summary_json(const Engine& engine, const RunStats& stats);
std::string summary_json(const Scenario& scenario, const State& state, const Diagnostics& d, double time_step,
                         int64_t neighbor_rebuilds, const RunStats& stats);

}  // namespace caldem
