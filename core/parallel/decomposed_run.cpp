// The decomposed run's driver (decomposed_run.h, docs/parallel.md): MPI set
// up, the scenarios it refuses, the run's loop of steps, recorder rows and
// saved states, and the outputs that rank 0 writes.
#include "core/parallel/decomposed_run.h"

#include <mpi.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/engine/engine.h"
#include "core/io/atomic_file.h"
#include "core/io/state_file.h"
#include "core/parallel/decomposed.h"
#include "core/process/process.h"
#include "core/run/outputs.h"
#include "core/run/run_driver.h"

namespace caldem {

namespace {

namespace fs = std::filesystem;
using decomposed_detail::Decomposed;

// What the decomposed run does not do yet: refused by name before any step.
void refuse_unsupported(const Scenario& s) {
  auto refuse = [](const std::string& what) {
    throw DecompositionRefused("caldem under MPI does not support " + what +
                               " yet; run it as a single process (without mpirun)");
  };
  if (s.process.kind == ProcessSpec::Kind::nip) refuse("the nip process");
  if (s.thermal.enabled) refuse("heat conduction");
  if (s.checks.on_overlap == CheckSpec::OnOverlap::warn) refuse("checks.on_overlap: warn (the overlap census)");
  if (s.render.snapshot_every > 0 || s.render.snapshot_strain > 0.0 || s.render.snapshot_travel > 0.0 ||
      s.render.paraview_every > 0)
    refuse("snapshots and ParaView files during the run (render.snapshot_*, render.paraview_every)");
  for (const WallSpec& w : s.walls)
    if (w.surface_velocity_x != 0.0) refuse("walls with a surface velocity (a nip element)");
}

}  // namespace

int mpi_rank() {
  int on = 0;
  MPI_Initialized(&on);
  if (!on) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

void finalize_mpi() {
  int on = 0, off = 0;
  MPI_Initialized(&on);
  MPI_Finalized(&off);
  if (on && !off) MPI_Finalize();
}

RunResult run_decomposed(const Scenario& scenario, const RunOptions& options) {
  int on = 0;
  MPI_Initialized(&on);
  if (!on) MPI_Init(nullptr, nullptr);
  MPI_Comm comm = MPI_COMM_WORLD;
  int me = 0, P = 1;
  MPI_Comm_rank(comm, &me);
  MPI_Comm_size(comm, &P);
  if (options.threads > 0) omp_set_num_threads(options.threads);  // rank 0's engine for a process's recorder
  refuse_unsupported(scenario);
  // A saved state: every rank reads the file (each takes its part of it).
  std::unique_ptr<SavedState> saved;
  if (!options.resume_from.empty()) {
    saved = std::make_unique<SavedState>(read_state_file(options.resume_from));
    if (!saved->state.has_continuation())
      throw std::runtime_error(options.resume_from + ": a version 1 state file, which cannot be resumed");
    if (saved->box_x != scenario.box_x || saved->box_y != scenario.box_y)
      throw std::runtime_error(options.resume_from + ": saved in a box of another size than the scenario's");
  }
  const auto start = std::chrono::steady_clock::now();
  Decomposed run(scenario, comm, saved.get());  // throws DecompositionRefused on every rank for too many ranks
  // The output folder, made and locked by rank 0; every rank learns whether it could.
  std::unique_ptr<OutputFolderLock> folder;
  std::string folder_error;
  if (me == 0) try {
      folder = std::make_unique<OutputFolderLock>(options.out_dir);
    } catch (const std::exception& e) {
      folder_error = e.what();
    }
  int folder_ok = folder_error.empty() ? 1 : 0;
  MPI_Bcast(&folder_ok, 1, MPI_INT, 0, comm);
  if (!folder_ok) throw std::runtime_error(me == 0 ? folder_error : "rank 0 could not take the output folder");
  const bool with_bonds = !scenario.bonds.empty();
  TimeSeries series(scenario, with_bonds);
  State st;
  Diagnostics d;
  // A process's recorder reads an Engine: rank 0 keeps one set up from the
  // scenario as the single process is, and gives it the gathered state (the
  // walls alone between rows, which every rank has). Its own stepping is
  // never used.
  std::unique_ptr<Engine> mirror;
  std::unique_ptr<ProcessRecorder> process;
  const bool with_process = scenario.process.kind != ProcessSpec::Kind::none;
  if (with_process && me == 0) {
    mirror = saved ? std::make_unique<Engine>(scenario, saved->state) : std::make_unique<Engine>(scenario);
    process = make_recorder(scenario.process, *mirror);
  }
  saved.reset();
  auto show_walls = [&] {
    State& m = mirror->mutable_state();
    for (size_t w = 0; w < run.walls().size(); ++w) {
      const WallState& x = run.walls()[w];
      WallState& y = w < m.walls.size() ? m.walls[w] : m.tools[w - m.walls.size()];
      y.z = x.z, y.velocity = x.velocity, y.stage = x.stage;
      y.stage_start_step = x.stage_start_step, y.stage_start_time = x.stage_start_time;
      y.force = x.force;
    }
    m.time = run.time();
    m.step = run.steps_done();
  };
  auto record = [&] {
    run.gathered(st, d);
    if (me != 0) return;
    series.record(d, st);
    if (process) {
      mirror->mutable_state() = st;
      process->sample(*mirror);
    }
  };
  if (process) {
    mirror->mutable_state() = State{};
    run.gathered(mirror->mutable_state(), d);
    process->track(*mirror);
  } else if (with_process) {
    run.gathered(st, d);  // collective: rank 0's gather above
  }
  record();
  // RunDriver::at_end: the run's length, or the process's motion done (rank 0 asks its recorder's engine).
  auto at_end = [&] {
    int done = run.at_end() ? 1 : 0;
    if (with_process) {
      if (me == 0 && !done) done = process_done(scenario.process, *mirror) ? 1 : 0;
      MPI_Bcast(&done, 1, MPI_INT, 0, comm);
    }
    return done != 0;
  };
  const int64_t every = std::max<int64_t>(1, scenario.output.every);
  RunResult result;
  result.out_dir = options.out_dir;
  result.stats.threads = 1;  // each rank steps its particles on one thread (docs/parallel.md, open)
  result.stats.ranks = P;
  result.stats.first_step = run.steps_done();
  result.stats.resumed_from = options.resume_from;
  // RunDriver::save_state_if_due: states/state_<step>.cdst every state_every steps.
  auto save_if_due = [&] {
    const int64_t each = scenario.output.state_every;
    if (each <= 0 || run.steps_done() % each != 0) return;
    char name[48];
    std::snprintf(name, sizeof name, "state_%09lld.cdst", static_cast<long long>(run.steps_done()));
    const std::string states = (fs::path(options.out_dir) / "states").string();
    if (me == 0) ensure_directory(states);
    run.save((fs::path(states) / name).string());
  };
  auto write = [&] {
    const decomposed_detail::DecompositionStats traffic = run.traffic();
    result.stats.migrations = traffic.migrations;
    result.stats.most_ghosts = traffic.most_ghosts;
    result.stats.recuts = traffic.recuts;
    result.stats.most_imbalance = traffic.most_imbalance;
    result.stats.mpi_seconds = traffic.mpi_seconds;
    result.stats.mpi_bytes = traffic.mpi_bytes;
    result.stats.steps = run.steps_done();
    result.stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (me != 0) return;
    result.files = {"timeseries.csv", "particles_final.csv", "summary.json"};
    const std::string& dir = options.out_dir;
    write_file_atomically((fs::path(dir) / "timeseries.csv").string(), series.csv());
    write_file_atomically((fs::path(dir) / "particles_final.csv").string(), particles_csv(scenario, st.particles));
    if (process) {
      for (const std::string& f : process->write(dir, result.stats.process_json)) result.files.push_back(f);
      for (const std::string& w : process->warnings()) result.stats.warnings.push_back(w);
    }
    write_file_atomically((fs::path(dir) / "summary.json").string(),
                          summary_json(scenario, st, d, run.time_step(), run.rebuilds(), result.stats));
    if (with_bonds) {
      write_file_atomically((fs::path(dir) / "bonds_broken.csv").string(), broken_bonds_csv(st.broken_bonds));
      result.files.push_back("bonds_broken.csv");
    }
  };
  try {
    std::vector<size_t> stages;
    for (const WallState& w : run.walls()) stages.push_back(w.stage);
    while (!at_end()) {
      run.step();
      if (with_process) {
        // A recorder writes a row when a stage ends (ProcessRecorder::track):
        // then it needs the whole state, which every rank sees coming.
        bool stage_ended = false;
        for (size_t w = 0; w < stages.size(); ++w)
          if (run.walls()[w].stage != stages[w]) stage_ended = true, stages[w] = run.walls()[w].stage;
        if (stage_ended) {
          State full;
          run.gathered(full, d);
          if (me == 0) mirror->mutable_state() = std::move(full);
        }
        if (me == 0) {
          show_walls();
          process->track(*mirror);
        }
      }
      if (run.steps_done() % every == 0 || at_end()) record();
      save_if_due();
      if (me == 0 && options.progress && run.steps_done() % 500 == 0)
        *options.progress << "\r" << scenario.name << ": step " << run.steps_done() << "/" << run.total_steps()
                          << " on " << P << " ranks   " << std::flush;
    }
  } catch (const SimulationError& e) {
    result.stats.error = e.what();
    record();
    write();
    throw;
  }
  if (me == 0 && options.progress) *options.progress << '\n';
  write();
  return result;
}

}  // namespace caldem
