// caldem calibrate: free keys of a scenario fitted to target figures or a
// target curve by a derivative-free search (core/study/calibration.h). Every
// evaluation is a `caldem run` of a complete scenario file in its own folder,
// kept on disk; a second call with the same scenario answers the points it
// has already run from there, so an interrupted calibration resumes where it
// stopped and ends where the uninterrupted one would have.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <semaphore>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/child_runs.h"
#include "app/commands.h"
#include "app/study_plots.h"
#include "core/io/atomic_file.h"
#include "core/io/csv.h"
#include "core/io/units.h"
#include "core/study/calibration.h"
#include "core/study/figures.h"
#include "core/study/sweep.h"
#include "core/study/text_table.h"

namespace caldem::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

const char* kCalibrateHelp = R"(caldem calibrate SCENARIO --target FILE --free KEY=[LO,HI]... [--columns X,Y]
                 [--method M] [--lhs N] [--starts N] [--xtol X] [--stop-at J] [--seed N]
                 [--max-runs N] [--max-time T] [--jobs N] [--threads N] [--no-sensitivity]
                 [--check] --out DIR

Adjusts the free keys of SCENARIO (paths as in caldem sweep, bounds with units:
--free materials.am.youngs_modulus=[0.25 GPa,4 GPa]; keys that take one value
are tied by commas: --free "KEY1,KEY2=[LO,HI]") so that its run matches the
target, and writes a report.
  --target FILE   a table of figures, columns figure,value[,weight] (figure
                  names as in sweep_summary.csv: F_max [N], W_el/W_tot,
                  springback [%], porosity_at_300_bar, ...), minimising
                  sum w ((caldem - target) / target)^2; or a curve, two columns
                  named as in the run's files (depth [m],force [N] of
                  indentation.csv; compression [%],pressure [Pa] of
                  compaction.csv), minimising the RMS of caldem - target at the
                  target's x over the largest |target y|, on the loading branch
  --columns X,Y   the curve's columns in a wider target file
The search runs in the unit cube of the bounds, log-scaled where both bounds
are > 0: the scenario's own values and a Latin hypercube (--lhs N, default
2 d + 2 points; --seed) side by side, then NLopt's local method (--method
bobyqa (default), neldermead, cobyla or sbplx) from the best --starts points
(default 1) at once, until a step moves every scaled parameter by less than
--xtol (default 1e-3), the objective reaches --stop-at, or the budget is spent:
  --max-runs N    evaluations in all, including those answered from DIR (default 60)
  --max-time T    wall time of this call ("30 min", "2 h"; default none)
  --jobs N        runs side by side (default 1); --threads N per run
Then, unless --no-sensitivity, one run per parameter at 1.1 x its best value
(0.9 x where 1.1 x leaves the bounds), outside the budget.
  --check         load and check everything, run nothing, write nothing
Writes DIR/evaluations/eNNNN/ (scenario.yaml, the run, evaluation.json),
DIR/evaluations.csv, DIR/calibration_report.md, DIR/best_scenario.yaml and
DIR/plots/. Interrupted (Ctrl-C), it stops its runs; the same command resumes.
Exit code 0 when the search ended, 1 when no run succeeded, 130 when interrupted.
)";

std::atomic<bool> g_interrupted{false};

void on_interrupt(int) {
  g_interrupted = true;
  interrupt_children();
}

struct Options {
  std::string file, target, columns, out;
  std::vector<FreeParameter> free;
  SearchSettings settings;
  int threads = 0;
  bool sensitivity = true, check_only = false;
};

void parse(const Args& args, Options& o) {
  o.settings.max_runs = 60;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= args.size()) throw StudyError(a, "needs a value");
      return args[++k];
    };
    auto count = [&](long min) {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || n < min)
        throw StudyError(a + " " + v, "expected a whole number >= " + std::to_string(min));
      return n;
    };
    auto real = [&]() {
      const std::string v = value();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(x >= 0.0)) throw StudyError(a + " " + v, "expected a number >= 0");
      return x;
    };
    if (a == "--free") o.free.push_back(parse_free_argument(value()));
    else if (a == "--target") o.target = value();
    else if (a == "--columns") o.columns = value();
    else if (a == "--out") o.out = value();
    else if (a == "--method") o.settings.method = value();
    else if (a == "--lhs") o.settings.lhs_points = count(1);
    else if (a == "--starts") o.settings.starts = count(1);
    else if (a == "--xtol") o.settings.xtol = real();
    else if (a == "--stop-at") o.settings.stop_at = real();
    else if (a == "--seed") o.settings.seed = count(0);
    else if (a == "--max-runs") o.settings.max_runs = count(1);
    else if (a == "--max-time") {
      const std::string v = value();
      try {
        o.settings.max_seconds = parse_value(v, dim::time);
      } catch (const UnitError& e) {
        throw StudyError("--max-time " + v, e.what());
      }
    } else if (a == "--jobs") o.settings.jobs = static_cast<int>(count(1));
    else if (a == "--threads") o.threads = static_cast<int>(count(1));
    else if (a == "--no-sensitivity") o.sensitivity = false;
    else if (a == "--check") o.check_only = true;
    else if (!a.empty() && a[0] == '-') throw StudyError(a, "unknown option (see caldem calibrate --help)");
    else if (o.file.empty()) o.file = a;
    else throw StudyError(a, "one scenario at a time");
  }
  if (o.file.empty()) throw StudyError("SCENARIO", "give the scenario to calibrate (see caldem calibrate --help)");
  if (o.target.empty()) throw StudyError("--target", "give the target figures or curve");
  if (o.free.empty()) throw StudyError("--free", "give at least one free key, --free KEY=[LO,HI]");
  if (o.out.empty() && !o.check_only) throw StudyError("--out", "give the folder to keep the evaluations in");
  for (size_t i = 0; i < o.free.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      for (const std::string& a : o.free[i].key_texts)
        for (const std::string& b : o.free[j].key_texts)
          if (a == b) throw StudyError(o.free[i].origin, "the key " + a + " is free twice");
}

// FNV-1a: the scenario a folder of evaluations belongs to.
std::string fingerprint(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

// One evaluation as kept on disk.
struct Record {
  size_t number = 0;
  std::string phase;
  std::vector<std::string> values;  // texts as written into the scenario
  int exit_code = -1;
  double seconds = 0.0;
  Evaluation evaluation;
  std::string dir;  // relative to DIR
  bool cached = false;
};

class Calibration {
 public:
  Calibration(const Options& o, const ScenarioTree& tree, const Scenario& base, const Target& target)
      : o_(o), tree_(tree), base_(base), target_(target), slots_(o.settings.jobs) {
    axes_ = free_axes(o.free);
    threads_ = o.threads > 0 ? o.threads : threads_per_job(o.settings.jobs);
  }

  // Reads the evaluations a previous call kept; removes folders of runs that
  // did not end (no evaluation.json), whose outputs are partial.
  void load_kept() {
    const fs::path dir = fs::path(o_.out) / "evaluations";
    if (!fs::exists(dir)) return;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (!entry.is_directory() || entry.path().filename().string().rfind('e', 0) != 0) continue;
      const fs::path json_file = entry.path() / "evaluation.json";
      const size_t number = std::strtoul(entry.path().filename().string().c_str() + 1, nullptr, 10);
      next_number_ = std::max(next_number_, number + 1);
      if (!fs::exists(json_file)) {
        fs::remove_all(entry.path());
        continue;
      }
      std::ifstream in(json_file);
      const ordered_json j = ordered_json::parse(in, nullptr, false);
      if (j.is_discarded() || !j.contains("values")) continue;
      Record r;
      r.number = number;
      r.phase = j.value("phase", "");
      r.exit_code = j.value("exit_code", -1);
      r.seconds = j.value("wall_time_s", 0.0);
      r.dir = (fs::path("evaluations") / entry.path().filename()).string();
      std::vector<std::string> keys;
      for (const auto& [key, value] : j["values"].items()) {
        keys.push_back(key);
        r.values.push_back(value.get<std::string>());
      }
      bool same_keys = keys.size() == o_.free.size();
      for (size_t k = 0; same_keys && k < keys.size(); ++k) same_keys = keys[k] == o_.free[k].key_text;
      if (!same_keys) continue;  // another choice of free keys: its points are not this search's
      // The objective again from the run's files: the target may have changed.
      r.evaluation = score(fs::path(o_.out) / r.dir, r.exit_code);
      r.cached = true;
      kept_[cache_key(r.values)] = r;
    }
    kept_on_start_ = kept_.size();
  }

  double evaluate_unit(const std::vector<double>& u, const std::string& phase) {
    std::vector<std::string> values;
    for (size_t k = 0; k < o_.free.size(); ++k) values.push_back(o_.free[k].text(o_.free[k].value(u[k])));
    return evaluate(values, phase).evaluation.objective;
  }

  Record evaluate(const std::vector<std::string>& values, const std::string& phase) {
    const std::string key = cache_key(values);
    size_t number = 0;
    {
      std::lock_guard<std::mutex> g(lock_);
      const auto it = kept_.find(key);
      if (it != kept_.end()) {
        Record r = it->second;
        r.cached = true;
        r.phase = phase;  // as asked this time; evaluation.json keeps where it was first run
        path_.push_back(r);
        report_line(r);
        return r;
      }
      number = next_number_++;
    }
    Record r;
    r.number = number;
    r.phase = phase;
    r.values = values;
    char name[32];
    std::snprintf(name, sizeof name, "e%04zu", number);
    r.dir = (fs::path("evaluations") / name).string();
    const fs::path dir = fs::path(o_.out) / r.dir;
    std::string text;
    {
      // yaml-cpp promises nothing for one tree read from several threads.
      std::lock_guard<std::mutex> g(tree_lock_);
      Variant v = make_variant(tree_, axes_, axis_values(o_.free, values), name);
      // No pictures: the report draws what it needs from the runs' files.
      YAML::Node render(YAML::NodeType::Map);
      render["plots"] = "false";
      v.tree.set_section("render", render);
      text = v.tree.text();
    }
    ensure_directory(dir.string());
    write_file_atomically((dir / "scenario.yaml").string(),
                          "# Evaluation " + std::string(name) + " of caldem calibrate (" + phase + ")\n" + text);
    slots_.acquire();
    const auto t0 = std::chrono::steady_clock::now();
    r.exit_code = run_caldem({"run", (dir / "scenario.yaml").string(), "--out", dir.string(), "--threads",
                              std::to_string(threads_)},
                             (dir / "run.log").string());
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    slots_.release();
    r.evaluation = score(dir, r.exit_code);
    // A run stopped by Ctrl-C or a signal says nothing of its point: not kept.
    const bool killed = r.exit_code >= 128 || g_interrupted;
    if (!killed) {
      ordered_json j;
      j["evaluation"] = name;
      j["phase"] = phase;
      j["values"] = ordered_json::object();
      for (size_t k = 0; k < values.size(); ++k) j["values"][o_.free[k].key_text] = values[k];
      j["exit_code"] = r.exit_code;
      j["wall_time_s"] = r.seconds;
      j["objective"] = r.evaluation.objective;
      j["figures"] = ordered_json::object();
      for (const auto& [f, x] : r.evaluation.figures)
        if (std::isfinite(x)) j["figures"][f] = x;
      write_file_atomically((dir / "evaluation.json").string(), j.dump(2) + "\n");
    }
    std::lock_guard<std::mutex> g(lock_);
    if (!killed) kept_[key] = r;
    path_.push_back(r);
    report_line(r);
    return r;
  }

  Evaluation score(const fs::path& dir, int exit_code) const {
    Evaluation none;
    if (exit_code != 0 && exit_code != 3) return none;
    try {
      std::vector<std::string> extra;
      for (const FigureTarget& f : target_.figures) extra.push_back(f.figure);
      const std::map<std::string, double> figures = read_figures(dir, base_, extra);
      if (!target_.curve) return evaluate_run(target_, figures, nullptr, nullptr);
      const RunCurve c = read_curve(dir, target_.curve->file, target_.curve->x_column, target_.curve->y_column, true);
      return evaluate_run(target_, figures, &c.x, &c.y);
    } catch (const std::exception&) {
      return none;
    }
  }

  const std::vector<Record>& path() const { return path_; }
  size_t kept_on_start() const { return kept_on_start_; }
  std::vector<Record> all_kept() const {
    std::vector<Record> out;
    for (const auto& [k, r] : kept_) out.push_back(r);
    std::sort(out.begin(), out.end(), [](const Record& a, const Record& b) { return a.number < b.number; });
    return out;
  }

 private:
  static std::string cache_key(const std::vector<std::string>& values) {
    std::string k;
    for (const std::string& v : values) k += v + "\x1f";
    return k;
  }

  void report_line(const Record& r) {
    if (r.exit_code >= 128 || (g_interrupted && !r.cached)) {
      std::printf("[%zu/%zu] %s %s: interrupted (run exit %d), not kept\n", path_.size(), o_.settings.max_runs,
                  fs::path(r.dir).filename().c_str(), r.phase.c_str(), r.exit_code);
      std::fflush(stdout);
      return;
    }
    best_ = std::min(best_, r.evaluation.objective);
    std::string values;
    for (size_t k = 0; k < r.values.size(); ++k) values += (k ? ", " : "") + o_.free[k].key_text + " = " + r.values[k];
    std::printf("[%zu/%zu] %s %s (%s): objective %.4g (best %.4g)%s\n", path_.size(), o_.settings.max_runs,
                fs::path(r.dir).filename().c_str(), r.phase.c_str(), values.c_str(), r.evaluation.objective, best_,
                r.cached ? ", answered from its folder"
                         : (" in " + clock_text(r.seconds) +
                            (r.exit_code == 0 ? "" : ", run exit " + std::to_string(r.exit_code)))
                               .c_str());
    std::fflush(stdout);
  }

  const Options& o_;
  const ScenarioTree& tree_;
  const Scenario& base_;
  const Target& target_;
  std::vector<SweepAxis> axes_;
  std::counting_semaphore<1024> slots_;
  int threads_ = 1;
  std::mutex lock_, tree_lock_;
  std::map<std::string, Record> kept_;
  std::vector<Record> path_;
  size_t next_number_ = 1, kept_on_start_ = 0;
  double best_ = kFailedObjective;
};

std::string number_text(double v) {
  if (!std::isfinite(v)) return "—";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string evaluations_csv(const Options& o, const std::vector<Record>& records,
                            const std::vector<std::string>& figs) {
  std::ostringstream out;
  out << "evaluation,phase";
  for (const FreeParameter& p : o.free) out << ',' << csv_field(p.key_text);
  out << ",objective,exit_code,wall_time [s]";
  for (const std::string& f : figs) out << ',' << csv_field(f);
  out << ",dir\n";
  for (const Record& r : records) {
    out << fs::path(r.dir).filename().string() << ',' << csv_field(r.phase);
    for (const std::string& v : r.values) out << ',' << csv_field(v);
    out << ',' << csv_number(r.evaluation.objective) << ',' << r.exit_code << ',' << csv_number(r.seconds);
    for (const std::string& f : figs) {
      const auto it = r.evaluation.figures.find(f);
      out << ',' << (it == r.evaluation.figures.end() || !std::isfinite(it->second) ? "" : csv_number(it->second));
    }
    out << ',' << r.dir << '\n';
  }
  return out.str();
}

// Each parameter 10 % up from the best point (down where up leaves the
// bounds), the others held.
struct Sensitivity {
  std::vector<double> step_percent;  // +10 or -10 per parameter
  std::vector<Record> runs;
};

Sensitivity sensitivity_runs(const Options& o, Calibration& c, const std::vector<double>& best) {
  Sensitivity s;
  s.runs.resize(o.free.size());
  s.step_percent.resize(o.free.size());
  std::vector<std::vector<std::string>> points(o.free.size());
  for (size_t k = 0; k < o.free.size(); ++k) {
    const bool up = best[k] * 1.1 <= o.free[k].hi || best[k] < 0.0;
    s.step_percent[k] = up ? 10.0 : -10.0;
    for (size_t j = 0; j < o.free.size(); ++j)
      points[k].push_back(o.free[j].text(j == k ? best[j] * (up ? 1.1 : 0.9) : best[j]));
  }
  for_each_parallel(
      o.free.size(), o.settings.jobs,
      [&](size_t k) { s.runs[k] = c.evaluate(points[k], "sensitivity " + std::to_string(k + 1)); }, [](size_t) {});
  return s;
}

scenes::Curve points_curve(const std::string& label) {
  scenes::Curve c;
  c.label = label;
  c.line = false;
  c.markers = true;
  return c;
}

std::vector<std::pair<std::string, scenes::Plot>> calibration_plots(const Options& o, const Target& target,
                                                                    const SearchResult& result, const Record& best,
                                                                    const Record* start) {
  std::vector<std::pair<std::string, scenes::Plot>> plots;
  scenes::Plot obj{"objective of each evaluation", "evaluation", "log10 objective", {}};
  scenes::Curve all = points_curve("evaluations"), so_far;
  so_far.label = "best so far";
  double running = kFailedObjective;
  for (size_t k = 0; k < result.path.size(); ++k) {
    const double f = std::max(result.path[k].objective, 1e-300);
    all.x.push_back(k + 1);
    all.y.push_back(std::log10(f));
    running = std::min(running, f);
    so_far.x.push_back(k + 1);
    so_far.y.push_back(std::log10(running));
  }
  obj.curves = {all, so_far};
  plots.emplace_back("objective", obj);
  for (size_t p = 0; p < o.free.size(); ++p) {
    const FreeParameter& fp = o.free[p];
    scenes::Plot pl{fp.key_text + " along the search",
                    "evaluation",
                    fp.key_text + (fp.unit.empty() ? "" : " [" + fp.unit + "]"),
                    {}};
    scenes::Curve pts = points_curve("evaluations");
    for (size_t k = 0; k < result.path.size(); ++k) {
      pts.x.push_back(k + 1);
      pts.y.push_back(fp.value(result.path[k].u[p]));
    }
    pl.curves = {pts};
    plots.emplace_back("path_" + file_stem(fp.key_text), pl);
  }
  if (target.curve) {
    const CurveTarget& t = *target.curve;
    scenes::Plot fit{"fit: " + t.y_column + " against " + t.x_column, t.x_column, t.y_column, {}};
    // At most some 60 markers: a dense target would hide the curves.
    scenes::Curve tc = points_curve("target");
    const size_t stride = std::max<size_t>(1, t.x.size() / 60);
    for (size_t k = 0; k < t.x.size(); k += stride) {
      tc.x.push_back(t.x[k]);
      tc.y.push_back(t.y[k]);
    }
    tc.color = std::array<double, 3>{0.85, 0.2, 0.1};
    fit.curves.push_back(tc);
    for (const auto& [label, rec] : {std::pair<std::string, const Record*>{"caldem, best", &best},
                                     std::pair<std::string, const Record*>{"caldem, start", start}}) {
      if (!rec) continue;
      try {
        const RunCurve c = read_curve(fs::path(o.out) / rec->dir, t.file, t.x_column, t.y_column, true);
        scenes::Curve cc;
        cc.label = label;
        cc.x = c.x;
        cc.y = c.y;
        cc.dashed = rec != &best;
        fit.curves.push_back(cc);
      } catch (const std::exception&) {
      }
    }
    plots.emplace_back("fit", fit);
  } else {
    std::string names;
    for (size_t k = 0; k < target.figures.size(); ++k)
      names += (k ? ", " : "") + std::to_string(k + 1) + ": " + target.figures[k].figure;
    scenes::Plot fit{"fit: caldem / target per figure", "figure (" + names + ")", "caldem / target", {}};
    scenes::Curve one;
    one.label = "target";
    one.x = {0.5, target.figures.size() + 0.5};
    one.y = {1.0, 1.0};
    one.color = std::array<double, 3>{0.85, 0.2, 0.1};
    one.dashed = true;
    fit.curves.push_back(one);
    for (const auto& [label, rec] : {std::pair<std::string, const Record*>{"caldem, best", &best},
                                     std::pair<std::string, const Record*>{"caldem, start", start}}) {
      if (!rec) continue;
      scenes::Curve c = points_curve(label);
      for (size_t k = 0; k < target.figures.size(); ++k) {
        const auto it = rec->evaluation.figures.find(target.figures[k].figure);
        if (it == rec->evaluation.figures.end() || !std::isfinite(it->second)) continue;
        c.x.push_back(k + 1);
        c.y.push_back(it->second / target.figures[k].value);
      }
      fit.curves.push_back(c);
    }
    plots.emplace_back("fit", fit);
  }
  return plots;
}

std::string report_md(const Options& o, const Target& target, const SearchResult& result, Calibration& c,
                      const Record& best, const Record* start, const std::optional<Sensitivity>& sens,
                      const std::vector<std::string>& plot_files, double seconds) {
  std::ostringstream md;
  md << "# Calibration of `" << fs::path(o.file).filename().string() << "`\n\n";
  md << "Scenario: `" << fs::absolute(o.file).lexically_normal().string() << "`  \n";
  md << "Target: `" << o.target << "`, "
     << (target.curve ? "a curve of " + std::to_string(target.curve->x.size()) + " points, " + target.curve->y_column +
                            " against " + target.curve->x_column + " (`" + target.curve->file + "`)"
                      : std::to_string(target.figures.size()) + " figures")
     << "  \n";
  md << "Objective: " << objective_statement(target) << "; a run that stops or lacks a figure scores "
     << kFailedObjective << ".\n\n";
  md << "| free key | lower | upper | scaling | start |\n|---|---|---|---|---|\n";
  for (const FreeParameter& p : o.free)
    md << "| `" << p.key_text << "` | " << p.text(p.lo) << " | " << p.text(p.hi) << " | "
       << (p.log_scale ? "log" : "linear") << " | " << (start ? start->values[&p - o.free.data()] : "middle") << " |\n";
  const size_t d = o.free.size();
  md << "\nMethod: the start design (" << (start ? "the scenario's values and " : "")
     << (o.settings.lhs_points ? o.settings.lhs_points : 2 * d + 2) << " Latin-hypercube points, seed "
     << o.settings.seed << "), then NLopt `" << o.settings.method << "` from the best " << o.settings.starts
     << (o.settings.starts == 1 ? " point" : " points") << ", initial step " << o.settings.initial_step
     << " and --xtol " << o.settings.xtol << " of the scaled range"
     << (o.settings.stop_at >= 0.0 ? ", --stop-at " + number_text(o.settings.stop_at) : std::string()) << ".  \n";
  md << "Budget: --max-runs " << o.settings.max_runs
     << (o.settings.max_seconds > 0 ? ", --max-time " + clock_text(o.settings.max_seconds) : std::string())
     << "; this call: " << result.path.size() << " evaluations";
  size_t cached = 0;
  for (const Record& r : c.path()) cached += r.cached;
  md << " (" << cached << " answered from the evaluations kept in `" << o.out << "`), " << clock_text(seconds)
     << ", --jobs " << o.settings.jobs << ".  \n";
  md << "**Stop reason: " << result.stop_reason << ".**\n\n";

  md << "## Best\n\nObjective **" << number_text(best.evaluation.objective) << "** at `" << best.dir << "`"
     << (start ? ", from " + number_text(start->evaluation.objective) + " at the start" : std::string()) << ".\n\n";
  md << "| free key | best | start |\n|---|---|---|\n";
  for (size_t k = 0; k < d; ++k)
    md << "| `" << o.free[k].key_text << "` | " << best.values[k] << " | " << (start ? start->values[k] : "—")
       << " |\n";
  if (!target.curve) {
    md << "\n| figure | target | caldem, best | caldem, start |\n|---|---|---|---|\n";
    for (const FigureTarget& f : target.figures) {
      auto get = [&](const Record* r) {
        if (!r) return std::string("—");
        const auto it = r->evaluation.figures.find(f.figure);
        return it == r->evaluation.figures.end() ? std::string("—") : number_text(it->second);
      };
      md << "| " << f.figure << " | " << number_text(f.value) << " | " << get(&best) << " | " << get(start) << " |\n";
    }
  }
  md << "\n`best_scenario.yaml` is the scenario with these values (a complete file).\n\n";

  if (sens) {
    md << "## Sensitivity\n\nChange of each figure, in % of its value at the best point, when one parameter is "
          "10 % higher (or lower, where marked) and the others are held; one run per parameter, outside the "
          "budget.\n\n";
    std::vector<std::string> figs;
    if (!target.curve)
      for (const FigureTarget& f : target.figures) figs.push_back(f.figure);
    else
      for (const auto& [f, v] : best.evaluation.figures)
        if (std::isfinite(v) && v != 0.0) figs.push_back(f);
    md << "| parameter | objective |";
    for (const std::string& f : figs) md << ' ' << f << " |";
    md << "\n|---|---|";
    for (size_t k = 0; k < figs.size(); ++k) md << "---|";
    md << '\n';
    for (size_t k = 0; k < d; ++k) {
      const Record& r = sens->runs[k];
      md << "| `" << o.free[k].key_text << "` " << (sens->step_percent[k] > 0 ? "+10 %" : "−10 %") << " | "
         << number_text(r.evaluation.objective) << " |";
      for (const std::string& f : figs) {
        const auto a = best.evaluation.figures.find(f), b = r.evaluation.figures.find(f);
        if (a == best.evaluation.figures.end() || b == r.evaluation.figures.end() || !std::isfinite(b->second)) {
          md << " — |";
          continue;
        }
        char buf[32];
        std::snprintf(buf, sizeof buf, " %+.3g %% |", 100.0 * (b->second - a->second) / std::abs(a->second));
        md << buf;
      }
      md << '\n';
    }
    md << '\n';
  }

  md << "## Path of the search\n\nIn the order the evaluations ended (`evaluations.csv` has every evaluation kept "
        "in the folder, with its figures).\n\n| # | evaluation | phase |";
  for (const FreeParameter& p : o.free) md << " `" << p.key_text << "` |";
  md << " objective | best so far |\n|---|---|---|";
  for (size_t k = 0; k < d; ++k) md << "---|";
  md << "---|---|\n";
  double running = kFailedObjective;
  const std::vector<Record>& path = c.path();
  for (size_t k = 0; k < path.size(); ++k) {
    const Record& r = path[k];
    if (r.phase.rfind("sensitivity", 0) == 0) continue;
    running = std::min(running, r.evaluation.objective);
    md << "| " << k + 1 << " | " << fs::path(r.dir).filename().string() << (r.cached ? " (on disk)" : "") << " | "
       << r.phase << " |";
    for (const std::string& v : r.values) md << ' ' << v << " |";
    md << ' ' << number_text(r.evaluation.objective) << " | " << number_text(running) << " |\n";
  }
  md << '\n';
  for (const std::string& f : plot_files) md << "![" << fs::path(f).stem().string() << "](" << f << ")\n";
  return md.str();
}

// What a script needs of the outcome: the stop reason, the best point in the
// parameters' units and in SI, and how many runs this call made.
ordered_json result_json(const Options& o, const SearchResult& result, const Calibration& c, const Record& best) {
  ordered_json j;
  j["stop_reason"] = result.stop_reason;
  j["budget_spent"] = result.budget_spent;
  j["interrupted"] = result.interrupted;
  j["objective"] = best.evaluation.objective;
  j["evaluation"] = best.dir;
  j["best"] = ordered_json::object();
  for (size_t k = 0; k < o.free.size(); ++k) {
    const double v = o.free[k].value(result.best_u[k]);
    const double scale = o.free[k].unit.empty() ? 1.0 : parse_quantity("1 " + o.free[k].unit).value;
    j["best"][o.free[k].key_text] = {{"text", best.values[k]},
                                     {"value", v},
                                     {"unit", o.free[k].unit},
                                     {"si", v * scale}};
  }
  size_t runs = 0, answered = 0;
  for (const Record& r : c.path()) (r.cached ? answered : runs) += 1;
  j["evaluations"] = result.path.size();
  j["runs_this_call"] = runs;
  j["answered_from_disk"] = answered;
  return j;
}

}  // namespace

int command_calibrate(const Args& args) {
  if (wants_help(args) || args.empty()) {
    std::fputs(kCalibrateHelp, stdout);
    return args.empty() ? 2 : 0;
  }
  Options o;
  ScenarioTree tree;
  Scenario base;
  Target target;
  std::optional<std::vector<double>> start;
  std::string scenario_text;
  try {
    parse(args, o);
    tree = ScenarioTree::load_file(o.file);
    base = tree.load(o.file);
    std::vector<double> start_values;
    for (const FreeParameter& p : o.free) {
      const std::optional<double> v = start_value(p, tree);
      start_values.push_back(v ? *v : p.value(0.5));
      if (!v)
        std::printf("caldem calibrate: %s is not in %s: the start takes the middle of its range\n", p.key_text.c_str(),
                    o.file.c_str());
    }
    std::vector<double> u;
    for (size_t k = 0; k < o.free.size(); ++k) u.push_back(o.free[k].unit_coordinate(start_values[k]));
    start = u;
    target = read_target(o.target, base, o.columns);
    // Both corners of the bounds load: a unit or range the scenario rejects
    // is reported now, not after a run.
    const std::vector<SweepAxis> axes = free_axes(o.free);
    for (const bool upper : {false, true}) {
      std::vector<std::string> values;
      for (const FreeParameter& p : o.free) values.push_back(p.text(upper ? p.hi : p.lo));
      make_variant(tree, axes, axis_values(o.free, values), upper ? "upper bounds" : "lower bounds");
    }
    try {
      check_search_method(o.settings.method);
    } catch (const std::invalid_argument& e) {
      throw StudyError("--method " + o.settings.method, e.what());
    }
    scenario_text = read_text(o.file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caldem calibrate: %s\n(nothing was run)\n", e.what());
    return 2;
  }
  std::printf("caldem calibrate: %zu free keys of %s; objective: %s\n", o.free.size(), o.file.c_str(),
              objective_statement(target).c_str());
  if (o.check_only) return 0;

  // The folder belongs to one scenario: its evaluations answer only for it.
  const fs::path record = fs::path(o.out) / "calibration.json";
  try {
    ensure_directory(o.out);
    if (fs::exists(record)) {
      std::ifstream in(record);
      const ordered_json j = ordered_json::parse(in, nullptr, false);
      if (j.is_discarded() || j.value("scenario_fingerprint", "") != fingerprint(scenario_text)) {
        std::fprintf(stderr,
                     "caldem calibrate: %s holds the evaluations of another scenario (or of %s before it changed); "
                     "give another --out\n(nothing was run)\n",
                     o.out.c_str(), o.file.c_str());
        return 2;
      }
    } else {
      ordered_json j;
      j["scenario"] = fs::absolute(o.file).lexically_normal().string();
      j["scenario_fingerprint"] = fingerprint(scenario_text);
      write_file_atomically(record.string(), j.dump(2) + "\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caldem calibrate: %s\n", e.what());
    return 1;
  }

  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  Calibration c(o, tree, base, target);
  c.load_kept();
  if (c.kept_on_start() > 0)
    std::printf("caldem calibrate: %zu evaluations kept in %s answer for their points\n", c.kept_on_start(),
                o.out.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  const SearchResult result = search(
      o.free.size(), start, o.settings,
      [&](const std::vector<double>& u, const std::string& phase) { return c.evaluate_unit(u, phase); },
      &g_interrupted);
  std::printf("caldem calibrate: %s\n", result.stop_reason.c_str());

  // The best and the start as records (their runs' folders).
  const std::vector<Record> path = c.path();
  const Record* best = nullptr;
  const Record* start_record = nullptr;
  for (const Record& r : path) {
    if (!best || r.evaluation.objective < best->evaluation.objective) best = &r;
    if (r.phase == "start" && !start_record) start_record = &r;
  }
  if (!best) {
    std::fprintf(stderr, "caldem calibrate: no evaluation ended\n");
    return g_interrupted ? 130 : 1;
  }
  std::vector<double> best_values;
  for (size_t k = 0; k < o.free.size(); ++k) best_values.push_back(o.free[k].value(result.best_u[k]));
  std::optional<Sensitivity> sens;
  if (o.sensitivity && !g_interrupted && best->evaluation.objective < kFailedObjective)
    sens = sensitivity_runs(o, c, best_values);
  // `best` and `start_record` point into `path`, a copy taken before the sensitivity runs.
  std::vector<std::string> figs;
  for (const std::string& f : figure_names(base)) figs.push_back(f);
  for (const FigureTarget& f : target.figures)
    if (std::find(figs.begin(), figs.end(), f.figure) == figs.end()) figs.push_back(f.figure);
  try {
    write_file_atomically((fs::path(o.out) / "evaluations.csv").string(), evaluations_csv(o, c.all_kept(), figs));
    const Variant bv = make_variant(tree, free_axes(o.free), axis_values(o.free, best->values), "best");
    write_file_atomically((fs::path(o.out) / "best_scenario.yaml").string(),
                          "# The best point of caldem calibrate (" + best->dir + ")\n" + bv.tree.text());
    std::vector<std::string> plot_files;
    try {
      plot_files = render_plots(calibration_plots(o, target, result, *best, start_record), o.out);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "caldem calibrate: no plots: %s\n", e.what());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_file_atomically((fs::path(o.out) / "calibration_result.json").string(),
                          result_json(o, result, c, *best).dump(2) + "\n");
    write_file_atomically((fs::path(o.out) / "calibration_report.md").string(),
                          report_md(o, target, result, c, *best, start_record, sens, plot_files, seconds));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caldem calibrate: %s\n", e.what());
    return 1;
  }
  std::printf("best objective %.4g at %s:", best->evaluation.objective, best->dir.c_str());
  for (size_t k = 0; k < o.free.size(); ++k)
    std::printf(" %s = %s", o.free[k].key_text.c_str(), best->values[k].c_str());
  std::printf("\nreport in %s\n", (fs::path(o.out) / "calibration_report.md").c_str());
  if (g_interrupted) return 130;
  return best->evaluation.objective < kFailedObjective ? 0 : 1;
}

}  // namespace caldem::app
