#include "core/study/calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include <nlopt.hpp>

#include "core/io/units.h"
#include "core/study/figures.h"
#include "core/study/text_table.h"

namespace caldem {

namespace {

// "0.25 GPa" -> "GPa"; "3e9" -> "".
std::string unit_of(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  std::strtod(begin, &end);
  return trim(std::string(end));
}

bool is_bare_number(const std::string& text) {
  const std::string t = trim(text);
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return !t.empty() && end == t.c_str() + t.size();
}

double unit_scale(const std::string& unit) { return unit.empty() ? 1.0 : parse_quantity("1 " + unit).value; }

}  // namespace

double FreeParameter::value(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  if (log_scale) return std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo)));
  return lo + u * (hi - lo);
}

double FreeParameter::unit_coordinate(double v) const {
  if (log_scale) return (std::log(v) - std::log(lo)) / (std::log(hi) - std::log(lo));
  return (v - lo) / (hi - lo);
}

std::string FreeParameter::text(double v) const {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.8g", v);
  return unit.empty() ? std::string(buf) : std::string(buf) + " " + unit;
}

FreeParameter parse_free_argument(const std::string& argument) {
  const std::string arg = "--free " + argument;
  FreeParameter p;
  p.origin = arg;
  const size_t eq = argument.find('=');
  if (eq == std::string::npos) throw StudyError(arg, "expected KEY=[LO,HI] (no '=')");
  p.key_text = trim(argument.substr(0, eq));
  std::vector<std::string> texts;
  for (size_t from = 0;;) {
    const size_t comma = p.key_text.find(',', from);
    texts.push_back(trim(p.key_text.substr(from, comma == std::string::npos ? std::string::npos : comma - from)));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  for (size_t i = 0; i < texts.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      if (texts[i] == texts[j]) throw StudyError(arg, "the key " + texts[i] + " is given twice");
    try {
      p.keys.push_back(parse_key_path(texts[i]));
    } catch (const StudyError& e) {
      throw StudyError(arg, e.what());
    }
  }
  p.key_texts = std::move(texts);
  const std::string range = trim(argument.substr(eq + 1));
  if (range.size() < 2 || range.front() != '[' || range.back() != ']')
    throw StudyError(arg, "expected the bounds in brackets, [LO,HI], got '" + range + "'");
  const std::string inside = range.substr(1, range.size() - 2);
  const size_t comma = inside.find(',');
  if (trim(inside).empty()) throw StudyError(arg, "an empty range: give [LO,HI] with LO < HI");
  if (comma == std::string::npos || inside.find(',', comma + 1) != std::string::npos)
    throw StudyError(arg, "expected two bounds, [LO,HI]");
  const std::string lo_text = trim(inside.substr(0, comma)), hi_text = trim(inside.substr(comma + 1));
  Quantity lo, hi;
  try {
    lo = parse_quantity(lo_text);
    hi = parse_quantity(hi_text);
  } catch (const UnitError& e) {
    throw StudyError(arg, e.what());
  }
  const bool lo_bare = is_bare_number(lo_text), hi_bare = is_bare_number(hi_text);
  if (!lo_bare && !hi_bare && !(lo.dimension == hi.dimension))
    throw StudyError(arg, "the bounds have different units (" + describe(lo.dimension) + " and " +
                              describe(hi.dimension) + ")");
  p.unit = !lo_bare ? unit_of(lo_text) : unit_of(hi_text);
  const double scale = unit_scale(p.unit);
  // A bare bound beside one with a unit is SI, as everywhere in a scenario.
  p.lo = lo.value / scale;
  p.hi = hi.value / scale;
  if (!(p.lo < p.hi))
    throw StudyError(arg, "an empty range: the lower bound " + lo_text + " is not below the upper bound " + hi_text);
  p.log_scale = p.lo > 0.0;
  return p;
}

namespace {

std::optional<double> start_value_of(const FreeParameter& p, const KeyPath& key, const ScenarioTree& tree) {
  const std::optional<std::string> text = tree.get(key);
  if (!text) return std::nullopt;
  Quantity q;
  try {
    q = parse_quantity(*text);
  } catch (const UnitError& e) {
    throw StudyError(p.origin, "the scenario's value '" + *text + "' is not a number: " + e.what());
  }
  double v = q.value;
  if (!p.unit.empty()) {
    const Quantity u = parse_quantity("1 " + p.unit);
    if (!is_bare_number(*text) && !(q.dimension == u.dimension))
      throw StudyError(p.origin, "the scenario's value '" + *text + "' has units of " + describe(q.dimension) +
                                     ", the bounds " + describe(u.dimension));
    v = q.value / u.value;
  }
  if (v < p.lo || v > p.hi)
    throw StudyError(p.origin, "the scenario's value '" + *text + "' (the start of the search) is outside the bounds");
  return v;
}

}  // namespace

std::optional<double> start_value(const FreeParameter& p, const ScenarioTree& tree) {
  const std::optional<double> v = start_value_of(p, p.keys.front(), tree);
  for (size_t i = 1; i < p.keys.size(); ++i) {
    const std::optional<double> w = start_value_of(p, p.keys[i], tree);
    // Tied keys move together, so they must start together too.
    if (w.has_value() != v.has_value() || (v && std::abs(*w - *v) > 1e-12 * std::abs(*v)))
      throw StudyError(p.origin, "the tied keys start at different values in the scenario: give them one value");
  }
  return v;
}

std::vector<SweepAxis> free_axes(const std::vector<FreeParameter>& free) {
  std::vector<SweepAxis> axes;
  for (const FreeParameter& p : free)
    for (const KeyPath& k : p.keys) axes.push_back({p.key_text, k, {}, p.origin});
  return axes;
}

std::vector<std::string> axis_values(const std::vector<FreeParameter>& free, const std::vector<std::string>& values) {
  std::vector<std::string> out;
  for (size_t k = 0; k < free.size(); ++k) out.insert(out.end(), free[k].keys.size(), values.at(k));
  return out;
}

Target read_target(const std::string& file, const Scenario& scenario, const std::string& columns) {
  const std::string arg = "--target " + file;
  TextTable t;
  try {
    t = read_text_table(file);
  } catch (const std::exception& e) {
    throw StudyError(arg, e.what());
  }
  Target target;
  target.source = file;
  auto column_list = [&]() {
    std::string out;
    for (const std::string& c : t.columns) out += (out.empty() ? "" : ", ") + ("'" + c + "'");
    return out;
  };
  if (t.column("figure") >= 0) {
    const int fig = t.column("figure"), val = t.column("value"), weight = t.column("weight");
    if (val < 0)
      throw StudyError(arg, "a table of target figures needs the columns 'figure' and 'value' (it has " +
                                column_list() + ")");
    const std::vector<std::string> known = figure_names(scenario);
    for (size_t r = 0; r < t.rows.size(); ++r) {
      const std::string where = arg + ":" + std::to_string(t.lines[r]);
      FigureTarget f;
      f.figure = t.rows[r][fig];
      if (std::find(known.begin(), known.end(), f.figure) == known.end() && !is_json_figure(f.figure)) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        throw StudyError(where, "the run has no figure '" + f.figure + "' (it has: " + list + ")");
      }
      const std::string& cell = t.rows[r][val];
      try {
        const Quantity q = parse_quantity(cell);
        const FigureUnit u = figure_unit(f.figure);
        if (is_bare_number(cell)) {
          f.value = q.value;
        } else {
          if (!(q.dimension == u.dimension))
            throw StudyError(where, "the value '" + cell + "' has units of " + describe(q.dimension) + ", the figure " +
                                        f.figure + " " + describe(u.dimension));
          f.value = q.value / u.scale;
        }
      } catch (const UnitError& e) {
        throw StudyError(where, e.what());
      }
      if (f.value == 0.0)
        throw StudyError(where, "a target of 0 has no relative error; give a curve or another figure");
      if (weight >= 0) {
        f.weight = t.number(r, weight);
        if (!(f.weight >= 0.0)) throw StudyError(where, "the weight must be >= 0");
      }
      target.figures.push_back(f);
    }
    if (target.figures.empty()) throw StudyError(arg, "no target figures (the table has no rows)");
    return target;
  }
  std::string x_name, y_name;
  if (!columns.empty()) {
    const size_t comma = columns.find(',');
    if (comma == std::string::npos) throw StudyError("--columns " + columns, "expected X,Y");
    x_name = trim(columns.substr(0, comma));
    y_name = trim(columns.substr(comma + 1));
    for (const std::string& c : {x_name, y_name})
      if (t.column(c) < 0) throw StudyError(arg, "no column '" + c + "' (it has " + column_list() + ")");
  } else {
    if (t.columns.size() < 2)
      throw StudyError(arg, "a target curve needs two columns, x and y, named as in the run's files (it has " +
                                column_list() + "); a table of figures needs 'figure' and 'value'");
    x_name = t.columns[0];
    y_name = t.columns[1];
  }
  CurveTarget curve;
  for (const auto& [name, cols] : curve_files(scenario))
    if (std::find(cols.begin(), cols.end(), x_name) != cols.end() &&
        std::find(cols.begin(), cols.end(), y_name) != cols.end()) {
      curve.file = name;
      break;
    }
  if (curve.file.empty()) {
    std::string files;
    for (const auto& [name, cols] : curve_files(scenario)) {
      files += (files.empty() ? "" : "; ") + name + ":";
      for (const std::string& c : cols) files += " '" + c + "'";
    }
    throw StudyError(arg, "the columns '" + x_name + "' and '" + y_name +
                              "' are not both columns of a file the run writes (" + files + ")");
  }
  curve.x_column = x_name;
  curve.y_column = y_name;
  const int x = t.column(x_name), y = t.column(y_name), loading = t.column("loading");
  double y_max = 0.0;
  try {
    for (size_t r = 0; r < t.rows.size(); ++r) {
      if (loading >= 0 && !(t.number(r, loading) > 0.0)) continue;
      curve.x.push_back(t.number(r, x));
      curve.y.push_back(t.number(r, y));
      y_max = std::max(y_max, std::abs(curve.y.back()));
    }
  } catch (const std::runtime_error& e) {
    throw StudyError(arg, e.what());
  }
  if (curve.x.empty()) throw StudyError(arg, "no points on the target curve");
  if (!(y_max > 0.0)) throw StudyError(arg, "the target curve's " + y_name + " is 0 everywhere");
  target.curve = curve;
  return target;
}

std::string objective_statement(const Target& t) {
  if (t.curve)
    return "RMS over the " + std::to_string(t.curve->x.size()) + " target points of (" + t.curve->y_column +
           " of caldem - target) at the target's " + t.curve->x_column + ", divided by the largest |target " +
           t.curve->y_column + "|; caldem's curve is the loading branch of " + t.curve->file +
           ", interpolated linearly (its end values beyond its range)";
  std::string out = "sum over the target figures of weight x ((caldem - target) / target)^2 (";
  for (size_t k = 0; k < t.figures.size(); ++k) out += (k ? ", " : "") + t.figures[k].figure;
  return out + ")";
}

Evaluation evaluate_run(const Target& t, const std::map<std::string, double>& figures, const std::vector<double>* run_x,
                        const std::vector<double>* run_y) {
  Evaluation e;
  e.figures = figures;
  if (t.curve) {
    if (!run_x || !run_y || run_x->empty()) return e;
    RunCurve c;
    c.x = *run_x;
    c.y = *run_y;
    double sum = 0.0, y_max = 0.0;
    for (size_t k = 0; k < t.curve->x.size(); ++k) {
      const double y = c.at(t.curve->x[k]);
      e.curve_y.push_back(y);
      sum += (y - t.curve->y[k]) * (y - t.curve->y[k]);
      y_max = std::max(y_max, std::abs(t.curve->y[k]));
    }
    const double rms = std::sqrt(sum / t.curve->x.size()) / y_max;
    if (std::isfinite(rms)) e.objective = rms;
    return e;
  }
  double sum = 0.0;
  for (const FigureTarget& f : t.figures) {
    const auto it = figures.find(f.figure);
    if (it == figures.end() || !std::isfinite(it->second)) return e;
    const double r = (it->second - f.value) / f.value;
    sum += f.weight * r * r;
  }
  e.objective = sum;
  return e;
}

namespace {

// splitmix64 (Steele, Lea and Flood 2014): the same numbers on every platform.
uint64_t next_random(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double uniform(uint64_t& state) { return static_cast<double>(next_random(state) >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<std::vector<double>> latin_hypercube(size_t n, size_t d, uint64_t seed) {
  std::vector<std::vector<double>> points(n, std::vector<double>(d));
  uint64_t state = seed;
  for (size_t j = 0; j < d; ++j) {
    std::vector<size_t> strata(n);
    for (size_t i = 0; i < n; ++i) strata[i] = i;
    for (size_t i = n; i > 1; --i) std::swap(strata[i - 1], strata[next_random(state) % i]);  // Fisher-Yates
    for (size_t i = 0; i < n; ++i) points[i][j] = (strata[i] + uniform(state)) / n;
  }
  return points;
}

namespace {

nlopt::algorithm algorithm_of(const std::string& method, size_t d) {
  // NLopt's BOBYQA needs two or more parameters; for one, Nelder-Mead.
  if (method == "bobyqa") return d >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_NELDERMEAD;
  if (method == "neldermead") return nlopt::LN_NELDERMEAD;
  if (method == "cobyla") return nlopt::LN_COBYLA;
  if (method == "sbplx") return nlopt::LN_SBPLX;
  throw std::invalid_argument("unknown method '" + method + "' (bobyqa, neldermead, cobyla, sbplx)");
}

std::string result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "converged";
    case nlopt::STOPVAL_REACHED: return "the objective reached --stop-at";
    case nlopt::FTOL_REACHED: return "the objective changed by less than its tolerance";
    case nlopt::XTOL_REACHED: return "the parameters changed by less than --xtol of their scaled range";
    case nlopt::MAXEVAL_REACHED: return "the evaluation limit was reached";
    case nlopt::MAXTIME_REACHED: return "the time limit was reached";
    default: return "NLopt result " + std::to_string(static_cast<int>(r));
  }
}

struct SearchState {
  std::mutex lock;
  const SearchSettings* settings = nullptr;
  const Evaluator* evaluate = nullptr;
  const std::atomic<bool>* interrupt = nullptr;
  std::chrono::steady_clock::time_point start;
  size_t requested = 0;
  SearchResult result;
  std::string budget_reason;

  // One evaluation within the budget; throws nlopt::forced_stop past it.
  double operator()(const std::vector<double>& u, const std::string& phase) {
    {
      std::lock_guard<std::mutex> g(lock);
      if (interrupt && interrupt->load()) {
        result.interrupted = true;
        throw nlopt::forced_stop();
      }
      if (requested >= settings->max_runs) {
        result.budget_spent = true;
        budget_reason = "the budget of " + std::to_string(settings->max_runs) + " runs (--max-runs) is spent";
        throw nlopt::forced_stop();
      }
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (settings->max_seconds > 0.0 && elapsed >= settings->max_seconds) {
        result.budget_spent = true;
        char buf[160];
        std::snprintf(buf, sizeof buf, "the time budget of %.0f s (--max-time) is spent after %.0f s",
                      settings->max_seconds, elapsed);
        budget_reason = buf;
        throw nlopt::forced_stop();
      }
      ++requested;
    }
    const double f = (*evaluate)(u, phase);
    std::lock_guard<std::mutex> g(lock);
    result.path.push_back({result.path.size() + 1, phase, u, f});
    if (f < result.best || result.best_u.empty()) {
      result.best = f;
      result.best_u = u;
    }
    if (interrupt && interrupt->load()) result.interrupted = true;
    return f;
  }
};

double nlopt_objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* ctx = static_cast<std::pair<SearchState*, std::string>*>(data);
  return (*ctx->first)(x, ctx->second);
}

}  // namespace

void check_search_method(const std::string& method) { algorithm_of(method, 2); }

SearchResult search(size_t d, const std::optional<std::vector<double>>& start, const SearchSettings& settings,
                    const Evaluator& evaluate, const std::atomic<bool>* interrupt) {
  algorithm_of(settings.method, d);  // an unknown method fails before any run
  SearchState state;
  state.settings = &settings;
  state.evaluate = &evaluate;
  state.interrupt = interrupt;
  state.start = std::chrono::steady_clock::now();

  // The start design, side by side.
  std::vector<std::pair<std::vector<double>, std::string>> design;
  if (start) design.emplace_back(*start, "start");
  const size_t n_lhs = settings.lhs_points > 0 ? settings.lhs_points : 2 * d + 2;
  for (const auto& u : latin_hypercube(n_lhs, d, settings.seed)) design.emplace_back(u, "lhs");
  std::vector<double> design_f(design.size(), kFailedObjective);
  std::vector<bool> design_done(design.size(), false);
  {
    std::atomic<size_t> next{0};
    auto worker = [&]() {
      for (size_t k = next++; k < design.size(); k = next++) {
        try {
          design_f[k] = state(design[k].first, design[k].second);
          design_done[k] = true;
        } catch (const nlopt::forced_stop&) {
          return;
        }
      }
    };
    std::vector<std::thread> threads;
    for (int j = 0; j < std::max(1, settings.jobs); ++j) threads.emplace_back(worker);
    for (std::thread& t : threads) t.join();
  }

  // Local searches from the best distinct points of the design.
  std::vector<size_t> order;
  for (size_t k = 0; k < design.size(); ++k)
    if (design_done[k]) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return design_f[a] < design_f[b]; });
  std::vector<std::vector<double>> starts;
  for (size_t k : order) {
    if (starts.size() >= std::max<size_t>(1, settings.starts)) break;
    if (std::find(starts.begin(), starts.end(), design[k].first) == starts.end()) starts.push_back(design[k].first);
  }
  state.result.search_reasons.assign(starts.size(), "");
  if (!state.result.budget_spent && !state.result.interrupted) {
    std::vector<std::thread> threads;
    for (size_t s = 0; s < starts.size(); ++s)
      threads.emplace_back([&, s]() {
        std::pair<SearchState*, std::string> ctx{&state, "search " + std::to_string(s + 1)};
        std::string reason;
        try {
          nlopt::opt opt(algorithm_of(settings.method, d), static_cast<unsigned>(d));
          opt.set_lower_bounds(std::vector<double>(d, 0.0));
          opt.set_upper_bounds(std::vector<double>(d, 1.0));
          opt.set_xtol_abs(std::vector<double>(d, settings.xtol));
          opt.set_initial_step(std::vector<double>(d, settings.initial_step));
          if (settings.stop_at >= 0.0) opt.set_stopval(settings.stop_at);
          opt.set_min_objective(nlopt_objective, &ctx);
          std::vector<double> x = starts[s];
          double f = 0.0;
          reason = result_text(opt.optimize(x, f));
        } catch (const nlopt::forced_stop&) {
          reason = "stopped";
        } catch (const nlopt::roundoff_limited&) {
          reason = "round-off limited: the objective no longer changes at the steps NLopt takes";
        } catch (const std::exception& e) {
          reason = std::string("NLopt: ") + e.what();
        }
        std::lock_guard<std::mutex> g(state.lock);
        state.result.search_reasons[s] = reason;
      });
    for (std::thread& t : threads) t.join();
  }

  SearchResult& r = state.result;
  if (r.interrupted) {
    r.stop_reason = "interrupted; the same command resumes from the evaluations kept on disk";
  } else if (r.budget_spent) {
    r.stop_reason = state.budget_reason;
  } else {
    r.stop_reason = starts.size() == 1 ? "the local search stopped: " : "every local search stopped: ";
    for (size_t s = 0; s < starts.size(); ++s)
      r.stop_reason +=
          (s ? "; " : "") + (starts.size() > 1 ? "search " + std::to_string(s + 1) + ": " : "") + r.search_reasons[s];
  }
  return r;
}

}  // namespace caldem
