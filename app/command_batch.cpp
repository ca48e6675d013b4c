// caldem batch: several scenarios headless, each in a child `caldem run`, so a
// crash or a failed run of one never stops the others.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/arguments.h"
#include "app/child_runs.h"
#include "app/commands.h"
#include "app/offscreen.h"
#include "app/study_plots.h"
#include "core/io/atomic_file.h"
#include "core/io/scenario_loader.h"
#include "scenes/plots.h"

extern char** environ;

namespace caldem::app {
namespace {

namespace fs = std::filesystem;

const char* kBatchHelp = R"(caldem batch SCENARIO... [--jobs N] [--threads N] --out DIR

Runs each scenario headless as its own `caldem run` (a child process) into
DIR/<scenario name>/, N at a time (default 1), with its log in
DIR/<name>/run.log. One progress line per scenario as it ends; a failing
scenario is reported and the others go on. At the end:
  DIR/batch_summary.csv   scenario, file, status, exit code, wall time,
                          particles, steps, contacts, kinetic energy, plate force
  DIR/plots/overview_<curve>.png   the same curve of every scenario on one plot
                          (time series and process curves: force-depth, ...)
Exit code 1 if any scenario failed.
  --threads N   OpenMP threads per run (default: cores / jobs)
)";

struct Job {
  std::string file, name, dir;
  pid_t pid = -1;
  int exit_code = -1;
  double seconds = 0.0;
  std::chrono::steady_clock::time_point start;
  std::string load_error;  // when the scenario does not even load
};

// Output folders named after the scenarios, made unique.
void name_jobs(std::vector<Job>& jobs, const std::string& out) {
  std::set<std::string> used;
  for (Job& j : jobs) {
    std::string name = fs::path(j.file).stem().string();
    try {
      name = load_scenario_file(j.file).name;
    } catch (const std::exception& e) {
      j.load_error = e.what();
    }
    std::string unique = name;
    for (int k = 2; used.count(unique); ++k) unique = name + "_" + std::to_string(k);
    used.insert(unique);
    j.name = unique;
    j.dir = (fs::path(out) / unique).string();
  }
}

pid_t start_run(const Job& j, int threads) {
  fs::create_directories(j.dir);
  return spawn_caldem({"run", j.file, "--out", j.dir, "--threads", std::to_string(threads)},
                      (fs::path(j.dir) / "run.log").string());
}

std::string last_line(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    // The progress line is rewritten with '\r'; keep its last state.
    const size_t cr = line.rfind('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  return last;
}

nlohmann::json read_summary(const Job& j) {
  std::ifstream in(fs::path(j.dir) / "summary.json");
  if (!in) return nlohmann::json::object();
  nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
  return s.is_object() ? s : nlohmann::json::object();
}

std::string csv_field(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string batch_summary_csv(const std::vector<Job>& jobs) {
  std::ostringstream out;
  out << "scenario,file,status,exit_code,wall_time [s],particles,steps,contacts,kinetic_energy [J],plate_force_z [N],"
         "out_dir\n";
  for (const Job& j : jobs) {
    const nlohmann::json s = read_summary(j);
    const std::string status = !j.load_error.empty() ? "invalid" : j.exit_code == 0 ? "finished" : "failed";
    double plate_force = 0.0;
    if (s.contains("final") && s["final"].contains("walls"))
      for (const auto& [name, w] : s["final"]["walls"].items())
        if (name == "plate") plate_force = w.value("force_z_N", 0.0);
    out << csv_field(j.name) << ',' << csv_field(j.file) << ',' << status << ',' << j.exit_code << ',' << j.seconds
        << ',' << s.value("particles", 0) << ',' << s.value("steps", 0) << ',' << s.value("contacts", 0) << ','
        << (s.contains("final") ? s["final"].value("kinetic_energy_J", 0.0) : 0.0) << ',' << plate_force << ','
        << csv_field(j.dir) << '\n';
  }
  return out.str();
}

}  // namespace

int command_batch(const Args& args) {
  if (wants_help(args) || args.empty()) {
    std::fputs(kBatchHelp, stdout);
    return args.empty() ? 2 : 0;
  }
  std::vector<Job> jobs;
  std::string out;
  int n_jobs = 1, threads = 0;
  for (size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--out" && k + 1 < args.size()) out = args[++k];
    else if ((args[k] == "--jobs" || args[k] == "--threads") && k + 1 < args.size()) {
      try {
        const int v = static_cast<int>(parse_whole(args[k], args[k + 1], 1, kMaxThreads));
        (args[k] == "--jobs" ? n_jobs : threads) = v;
        ++k;
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "caldem batch: %s\n", e.what());
        return 2;
      }
    } else if (!args[k].empty() && args[k][0] == '-') {
      std::fprintf(stderr, "caldem batch: unknown option '%s' (see caldem batch --help)\n", args[k].c_str());
      return 2;
    } else {
      Job j;
      j.file = args[k];
      jobs.push_back(j);
    }
  }
  if (out.empty() || jobs.empty()) {
    std::fprintf(stderr, "caldem batch: give scenarios and --out DIR (see caldem batch --help)\n");
    return 2;
  }
  if (threads == 0) threads = std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)) / n_jobs);
  ensure_directory(out);
  name_jobs(jobs, out);

  size_t next = 0, done = 0, running = 0, failed = 0;
  auto report = [&](Job& j) {
    ++done;
    const std::string log = (fs::path(j.dir) / "run.log").string();
    if (j.exit_code == 0) {
      std::printf("[%zu/%zu] %s: finished in %.1f s -> %s\n", done, jobs.size(), j.name.c_str(), j.seconds,
                  j.dir.c_str());
    } else {
      ++failed;
      const std::string why = !j.load_error.empty() ? j.load_error : last_line(log);
      std::printf("[%zu/%zu] %s: FAILED (exit %d) after %.1f s: %s\n", done, jobs.size(), j.name.c_str(), j.exit_code,
                  j.seconds, why.c_str());
    }
    std::fflush(stdout);
  };
  while (done < jobs.size()) {
    while (running < static_cast<size_t>(n_jobs) && next < jobs.size()) {
      Job& j = jobs[next++];
      j.start = std::chrono::steady_clock::now();
      if (!j.load_error.empty()) {
        j.exit_code = 1;
        report(j);
        continue;
      }
      j.pid = start_run(j, threads);
      if (j.pid < 0) {
        j.exit_code = 127;
        report(j);
        continue;
      }
      ++running;
    }
    if (running == 0) continue;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    for (Job& j : jobs) {
      if (j.pid != pid) continue;
      j.pid = -1;
      --running;
      j.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      j.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - j.start).count();
      report(j);
    }
  }
  write_file_atomically((fs::path(out) / "batch_summary.csv").string(), batch_summary_csv(jobs));
  std::printf("%zu of %zu scenarios finished; summary in %s\n", jobs.size() - failed, jobs.size(),
              (fs::path(out) / "batch_summary.csv").c_str());
  try {
    std::vector<LabelledRun> runs;
    for (const Job& j : jobs) runs.push_back({j.name, j.dir});
    for (const std::string& f : overlay_plots(runs, out, "overview_")) std::printf("  %s\n", f.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caldem batch: no overview plots: %s\n", e.what());
  }
  return failed ? 1 : 0;
}

}  // namespace caldem::app
