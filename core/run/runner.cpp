#include "core/run/runner.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <omp.h>
#include <ostream>

#include "core/io/atomic_file.h"
#include "core/io/state_file.h"
#include "core/process/process.h"

namespace caldem {

namespace {

std::string clock_text(double seconds) {
  char buf[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

void write_outputs(const Engine& engine, const TimeSeries& series, RunStats stats, const ProcessRecorder* process,
                   const std::string& dir, std::vector<std::string>& files) {
  namespace fs = std::filesystem;
  files = {"timeseries.csv", "particles_final.csv", "summary.json"};
  stats.overlaps_json = series.overlaps_json(engine);
  if (const std::string w = series.overlap_warning(engine); !w.empty()) stats.warnings.push_back(w);
  if (process) {
    for (const std::string& f : process->write(dir, stats.process_json)) files.push_back(f);
    for (const std::string& w : process->warnings()) stats.warnings.push_back(w);
  }
  write_file_atomically((fs::path(dir) / "timeseries.csv").string(), series.csv());
  write_file_atomically((fs::path(dir) / "particles_final.csv").string(), particles_csv(engine));
  write_file_atomically((fs::path(dir) / "summary.json").string(), summary_json(engine, stats));
  if (engine.state().bonds.size() > 0) {
    write_file_atomically((fs::path(dir) / "bonds_broken.csv").string(), broken_bonds_csv(engine));
    files.push_back("bonds_broken.csv");
  }
}

// gimenez2018 eq. 12 applies the bond damping alpha once per time step
// (phi = alpha phi' + dphi, as the dissipate factor of LIGGGHTS's granular
// bond): a bond's load then relaxes as alpha^steps, with the time constant
// dt / (1 - alpha). Over a run much longer than that the bonds are dashpots
// that carry no static load, and the result depends on the time step. Users
// who take alpha from a paper need to know.
}  // namespace

std::vector<std::string> bond_damping_warnings(const Scenario& s, double dt, int64_t steps) {
  std::vector<std::string> out;
  for (const ContactSpec& c : s.contacts) {
    if (c.bond_model.empty()) continue;
    const auto it = c.bond_params.find("damping");
    if (it == c.bond_params.end() || !(it->second < 1.0)) continue;
    const double relax_steps = 1.0 / (1.0 - it->second);
    if (steps < 100 * relax_steps) continue;
    char line[400];
    std::snprintf(line, sizeof line,
                  "bond damping %g between %s and %s (gimenez2018 eq. 12, applied every step) relaxes bond loads "
                  "with a time constant of %.3g steps = %.3g s, against a run of up to %lld steps: the bonds act as "
                  "dashpots that carry no static load, and results depend on the time step (damping 1 keeps them "
                  "elastic)",
                  it->second, s.materials[c.material_a].name.c_str(), s.materials[c.material_b].name.c_str(),
                  relax_steps, relax_steps * dt, static_cast<long long>(steps));
    out.push_back(line);
  }
  return out;
}

namespace {

Engine make_engine(const Scenario& scenario, const std::string& resume_from) {
  if (resume_from.empty()) return Engine(scenario);
  SavedState saved = read_state_file(resume_from);
  if (!saved.continuation)
    throw std::runtime_error(resume_from + ": a version 1 state file, which cannot be resumed (it lacks the neighbour "
                             "list's reference state); save states with this caldem to resume them");
  if (saved.box_x != scenario.box_x || saved.box_y != scenario.box_y)
    throw std::runtime_error(resume_from + ": saved in a box of another size than the scenario's");
  try {
    return Engine(scenario, std::move(saved.state), *saved.continuation);
  } catch (const SimulationError& e) {
    throw std::runtime_error(resume_from + ": " + e.what());
  }
}

}  // namespace

RunResult run_scenario(const Scenario& scenario, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  ensure_directory(options.out_dir);
  RunResult result;
  result.out_dir = options.out_dir;
  result.stats.threads = omp_get_max_threads();

  Engine engine = make_engine(scenario, options.resume_from);
  result.stats.first_step = engine.state().step;
  result.stats.resumed_from = options.resume_from;
  result.stats.warnings = bond_damping_warnings(engine.scenario(), engine.time_step(), engine.total_steps());
  TimeSeries series(engine);
  const int64_t total = engine.total_steps();
  const int64_t every = std::max<int64_t>(1, scenario.output.every);
  std::unique_ptr<ProcessRecorder> process = make_recorder(scenario.process, engine);
  auto record = [&]() {
    series.record(engine);
    if (process) process->sample(engine);
    if (options.on_output) options.on_output(engine);
  };
  record();

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last_progress = start;
  const size_t n = engine.state().particles.size();
  try {
    for (int64_t k = engine.state().step; k < total; ++k) {
      // The pairs' results are kept for the steps whose outputs read them
      // (snapshots' force chains, state files; the step that ends a process
      // keeps them on its own, Engine::keep_pair_results). After a
      // SimulationError at another step the outputs have no pair forces.
      const int64_t next = k + 1;
      engine.keep_pair_results(next % every == 0 || next == total ||
                               (scenario.output.state_every > 0 && next % scenario.output.state_every == 0));
      engine.step();
      // A process ends the run when its motion is complete; run.steps caps it.
      const bool last = k + 1 == total || (process && process_done(scenario.process, engine));
      if ((k + 1) % every == 0 || last) record();
      if (scenario.output.state_every > 0 && engine.state().step % scenario.output.state_every == 0) {
        char name[48];
        std::snprintf(name, sizeof name, "state_%09lld.cdst", static_cast<long long>(engine.state().step));
        const std::string states = (std::filesystem::path(options.out_dir) / "states").string();
        ensure_directory(states);
        const EngineContinuation continuation = engine.continuation();
        write_state_file((std::filesystem::path(states) / name).string(), engine.state(), scenario.box_x, scenario.box_y,
                         &continuation);
      }
      const auto now = clock::now();
      if (options.progress && (std::chrono::duration<double>(now - last_progress).count() > 0.5 || last)) {
        last_progress = now;
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const double rate = (k + 1 - result.stats.first_step) / std::max(elapsed, 1e-9);
        char line[200];
        std::snprintf(line, sizeof line, "\r%s: step %lld/%lld  t = %.4g s  %.0f steps/s  %.3g particle-steps/s  left %s   ",
                      scenario.name.c_str(), static_cast<long long>(k + 1), static_cast<long long>(total),
                      engine.state().time, rate, rate * n, clock_text((total - k - 1) / rate).c_str());
        *options.progress << line << std::flush;
      }
      if (last) break;
    }
  } catch (const SimulationError& e) {
    result.stats.steps = engine.state().step;
    result.stats.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
    result.stats.error = e.what();
    record();
    write_outputs(engine, series, result.stats, process.get(), options.out_dir, result.files);
    if (options.progress) *options.progress << '\n';
    throw;
  }
  if (options.progress) *options.progress << '\n';
  result.stats.steps = engine.state().step;
  result.stats.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
  write_outputs(engine, series, result.stats, process.get(), options.out_dir, result.files);
  if (const std::string w = series.overlap_warning(engine); !w.empty()) result.stats.warnings.push_back(w);
  if (process)
    for (const std::string& w : process->warnings()) result.stats.warnings.push_back(w);
  if (options.progress)
    for (const std::string& w : result.stats.warnings) *options.progress << "warning: " << w << '\n';
  return result;
}

}  // namespace caldem
