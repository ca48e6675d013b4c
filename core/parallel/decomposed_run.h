// A run decomposed over MPI ranks: slabs of the neighbour grid's cell
// columns in x, each rank owning the particles of its slab, with ghost copies
// of the columns its particles' pairs reach; the same bits as a single
// process (docs/parallel.md says how, and what is not supported yet).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/model/scenario.h"
#include "core/run/runner.h"

namespace caldem {

// A scenario that the decomposed run cannot run yet, or more ranks than its
// box can be cut into: refused on every rank before any step or file.
struct DecompositionRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// MPI_Init (when not yet initialised), the run, the outputs (rank 0 writes
// timeseries.csv, particles_final.csv and summary.json into options.out_dir,
// the same files as run_scenario), MPI_Finalize is the caller's
// (finalize_mpi). Every rank returns the same stats; only rank 0's `files`
// are written.
RunResult run_decomposed(const Scenario& scenario, const RunOptions& options);
// One stage of bench_decomposed: its wall time (between barriers), the bed at
// its end, and per step the payload a rank handed to MPI for the others and
// the time it spent in MPI calls (waiting for the others included): the mean
// over the ranks and the most of one.
struct DecomposedStage {
  double seconds = 0.0, coordination = 0.0, wall_force = 0.0, wall_z = 0.0;
  double bytes_per_step = 0.0, most_bytes_per_step = 0.0;
  double mpi_seconds_per_step = 0.0, most_mpi_seconds_per_step = 0.0;
  double calls_per_step = 0.0;
};
struct DecomposedBench {
  std::vector<DecomposedStage> stages;
  int64_t rebuilds = 0, migrations = 0, most_ghosts = 0, recuts = 0;
  double most_imbalance = 1.0;  // the most loaded rank's work over the mean, at a rebuild
  double pairs_per_particle = 0.0;
  long most_peak_kb = 0;  // the largest peak resident memory of a rank
  int ranks = 1;
};
// The peer bench under MPI (`mpirun -np N caldem bench`): the scenario
// stepped in stages of the given lengths by the decomposed run, no outputs.
// `wall` is the wall whose force and height each stage reports. Collective;
// every rank returns the same figures.
DecomposedBench bench_decomposed(const Scenario& scenario, const std::vector<int64_t>& stage_steps, size_t wall);

int mpi_rank();  // 0 before MPI_Init
void finalize_mpi();

}  // namespace caldem
