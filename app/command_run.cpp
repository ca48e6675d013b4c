#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "app/offscreen.h"
#include "core/engine/engine.h"
#include "core/generate/size_distribution.h"
#include "core/io/scenario_loader.h"
#include "core/io/yaml_reader.h"
#include "core/run/prepare.h"
#include "core/run/runner.h"

namespace caldem::app {

int parse_scenario_args(const Args& args, const char* command, const char* more, ScenarioArgs& parsed) {
  for (size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--out" && k + 1 < args.size()) parsed.out = args[++k];
    else if (args[k] == "--threads" && k + 1 < args.size()) parsed.threads = std::stoi(args[++k]);
    else if (!args[k].empty() && args[k][0] == '-') {
      std::fprintf(stderr, "caldem %s: unknown option '%s' (see caldem %s --help)\n", command, args[k].c_str(), command);
      return 2;
    } else if (parsed.file.empty()) parsed.file = args[k];
    else {
      std::fprintf(stderr, "caldem %s: one scenario at a time%s\n", command, more);
      return 2;
    }
  }
  return 0;
}

bool wants_help(const Args& args) {
  for (const std::string& a : args)
    if (a == "-h" || a == "--help") return true;
  return false;
}

namespace {

const char* kRunHelp = R"(caldem run [SCENARIO] [--out DIR] [--threads N] [--resume STATE]

Runs SCENARIO (a YAML file; the built-in default when omitted) headless and
writes into DIR (default: caldem-out/<scenario name>):
  timeseries.csv       time, step, kinetic energy, contacts, max overlap,
                       max normal force, position and force of each wall
  particles_final.csv  id, phase, x, y, z, radius, vx, vy, vz, wx, wy, wz
  summary.json         counts, steps, wall time, particle-steps/s, final values
  plots/*.png          the curves of timeseries.csv and of the process
and the process curves, snapshots and ParaView files the scenario asks for.
Each file is written to a temporary name and renamed, so earlier outputs are
never left half-written. A progress line goes to stderr. When the run stops
with an error (NaN, runaway overlap) the exit code is 3, and the outputs of
the last state and the plots of the curves so far are written.
  --threads N   OpenMP threads (results are identical for any N)
  --resume STATE
                continue from a state file that a run of the same SCENARIO
                saved (output: {state_every: N}, DIR/states/*.cdst) to the
                scenario's end; the result is the same, bit for bit, as the
                run that was not stopped (same thread count). The curves in DIR
                start at the state's step. A scenario that generates its
                electrode generates it again (the same structure, same seed).
)";

const char* kCheckHelp = R"(caldem check SCENARIO...

Loads and validates each scenario (keys, types, units, ranges, files, models,
the time step) without running it. Prints "ok" with the particle count, or the
error with file, line, column and key. Exit code 1 if any file is bad.
)";

// A run stopped by a SimulationError has written the outputs of its last
// state (run/runner.h); the plots of the curves so far are drawn from them.
// The stop is what the user must see: a failure to draw is reported after
// it and keeps the exit code of the stop.
int report_stopped_run(const SimulationError& stop, RunRendering& rendering, const std::string& out_dir) {
  std::string plot_error;
  try {
    const std::vector<std::string> files = rendering.finish();
    if (!files.empty()) std::printf("pictures in %s:\n", std::filesystem::absolute(out_dir).c_str());
    for (const std::string& f : files) std::printf("  %s\n", f.c_str());
  } catch (const std::exception& e) {
    plot_error = e.what();
  }
  std::fprintf(stderr, "caldem run: the run stopped: %s\n(outputs of the last state were written)\n", stop.what());
  if (!plot_error.empty()) std::fprintf(stderr, "caldem run: and the plots could not be drawn: %s\n", plot_error.c_str());
  return 3;
}

}  // namespace

int command_run(const Args& args) {
  if (wants_help(args)) {
    std::fputs(kRunHelp, stdout);
    return 0;
  }
  Args rest;
  std::string resume;
  for (size_t k = 0; k < args.size(); ++k) {
    if (args[k] != "--resume") rest.push_back(args[k]);
    else if (k + 1 < args.size()) resume = args[++k];
    else {
      std::fprintf(stderr, "caldem run: --resume needs a state file\n");
      return 2;
    }
  }
  ScenarioArgs parsed;
  if (const int rc = parse_scenario_args(rest, "run", " (caldem batch runs several)", parsed)) return rc;
  const std::string& file = parsed.file;
  const std::string& out = parsed.out;
  const int threads = parsed.threads;
  try {
    Scenario scenario = file.empty() ? load_default_scenario() : load_scenario_file(file);
    if (prepare_scenario(scenario, &std::cerr))
      std::fprintf(stderr, "caldem run: generated the electrode: %zu particles, %zu bonds\n", scenario.particles.size(),
                   scenario.bonds.size());
    RunOptions options;
    options.out_dir = out.empty() ? (std::filesystem::path("caldem-out") / scenario.name).string() : out;
    options.threads = threads;
    options.progress = &std::cerr;
    options.resume_from = resume;
    std::fprintf(stderr, "caldem run: %s, %zu particles -> %s\n", scenario.name.c_str(), scenario.particles.size(),
                 options.out_dir.c_str());
    RunRendering rendering(scenario, options.out_dir);  // snapshots, plots, ParaView (render:)
    rendering.attach(options);
    RunResult r;
    try {
      r = run_scenario(scenario, options);
    } catch (const SimulationError& e) {
      return report_stopped_run(e, rendering, options.out_dir);
    }
    std::printf("outputs in %s:\n", std::filesystem::absolute(r.out_dir).c_str());
    for (const std::string& f : r.files) std::printf("  %s\n", f.c_str());
    for (const std::string& f : rendering.finish()) std::printf("  %s\n", f.c_str());
    std::printf("%lld steps in %.2f s (%.3g particle-steps/s, %d threads)\n", static_cast<long long>(r.stats.steps),
                r.stats.wall_seconds,
                r.stats.wall_seconds > 0 ? scenario.particles.size() * (r.stats.steps - r.stats.first_step) / r.stats.wall_seconds
                                         : 0.0,
                r.stats.threads);
    return 0;
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "caldem run: %s\n", e.what());
    return 1;
  } catch (const SimulationError& e) {  // while generating the electrode, before the run
    std::fprintf(stderr, "caldem run: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caldem run: %s\n", e.what());
    return 1;
  }
}

int command_check(const Args& args) {
  if (wants_help(args) || args.empty()) {
    std::fputs(kCheckHelp, stdout);
    return args.empty() ? 2 : 0;
  }
  int bad = 0;
  for (const std::string& file : args) {
    try {
      const Scenario s = load_scenario_file(file);
      std::printf("%s: ok (%s, %zu particles, %zu walls)\n", file.c_str(), s.name.c_str(), s.particles.size(),
                  s.walls.size());
      if (s.electrode)
        for (const std::string& w : size_fit_warnings(*s.electrode)) std::printf("%s: warning: %s\n", file.c_str(), w.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      ++bad;
    }
  }
  return bad ? 1 : 0;
}

}  // namespace caldem::app
