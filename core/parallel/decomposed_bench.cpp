// The peer bench under MPI (decomposed_run.h): stages of the decomposed run
// timed between barriers, with what the ranks sent and waited.
#include <mpi.h>
#include <sys/resource.h>

#include "core/parallel/collectives.h"
#include "core/parallel/decomposed.h"
#include "core/parallel/decomposed_run.h"

namespace caldem {

using decomposed_detail::Decomposed;
using decomposed_detail::traffic_of_rank;

DecomposedBench bench_decomposed(const Scenario& scenario, const std::vector<int64_t>& stage_steps, size_t wall) {
  int on = 0;
  MPI_Initialized(&on);
  if (!on) MPI_Init(nullptr, nullptr);
  MPI_Comm comm = MPI_COMM_WORLD;
  DecomposedBench out;
  MPI_Comm_size(comm, &out.ranks);
  Decomposed run(scenario, comm);
  if (wall >= run.walls().size()) throw std::invalid_argument("bench_decomposed: no wall " + std::to_string(wall));
  const double n = static_cast<double>(run.particles());
  State st;
  Diagnostics d;
  for (const int64_t steps : stage_steps) {
    MPI_Barrier(comm);
    const decomposed_detail::Traffic before = traffic_of_rank;
    const double t0 = MPI_Wtime();
    for (int64_t k = 0; k < steps && !run.at_end(); ++k) run.step();
    MPI_Barrier(comm);
    DecomposedStage s;
    s.seconds = MPI_Wtime() - t0;
    // Per rank: bytes, seconds and calls per step; their sums and maxima over the ranks.
    double mine[3] = {static_cast<double>(traffic_of_rank.bytes - before.bytes) / steps,
                      (traffic_of_rank.seconds - before.seconds) / steps,
                      static_cast<double>(traffic_of_rank.calls - before.calls) / steps};
    double sum[3], most[3];
    MPI_Allreduce(mine, sum, 3, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(mine, most, 3, MPI_DOUBLE, MPI_MAX, comm);
    s.bytes_per_step = sum[0] / out.ranks, s.most_bytes_per_step = most[0];
    s.mpi_seconds_per_step = sum[1] / out.ranks, s.most_mpi_seconds_per_step = most[1];
    s.calls_per_step = sum[2] / out.ranks;
    run.gathered(st, d);  // after the clock: rank 0's diagnostics, then shared
    double bed[3] = {2.0 * static_cast<double>(d.contact_count) / n, run.walls()[wall].force.z, run.walls()[wall].z};
    MPI_Bcast(bed, 3, MPI_DOUBLE, 0, comm);
    s.coordination = bed[0], s.wall_force = bed[1], s.wall_z = bed[2];
    out.stages.push_back(s);
  }
  double pairs = static_cast<double>(st.pairs.size()) / n;
  MPI_Bcast(&pairs, 1, MPI_DOUBLE, 0, comm);
  out.pairs_per_particle = pairs;
  out.rebuilds = run.rebuilds();
  const decomposed_detail::DecompositionStats t = run.traffic();
  out.migrations = t.migrations, out.most_ghosts = t.most_ghosts;
  out.recuts = t.recuts, out.most_imbalance = t.most_imbalance;
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  long peak = usage.ru_maxrss;
  MPI_Allreduce(MPI_IN_PLACE, &peak, 1, MPI_LONG, MPI_MAX, comm);
  out.most_peak_kb = peak;
  return out;
}

}  // namespace caldem
