// Calibration: free keys of a scenario adjusted until its run matches target
// figures or a target curve. The pieces that do not run anything live here
// and are tested on their own: the free parameters and their scaling, the
// target files, the objective, the Latin hypercube, and the search (NLopt's
// derivative-free local methods started from the best points of a Latin
// hypercube, several at once); `caldem calibrate` (app/) runs the scenario
// for each evaluation and keeps it on disk.
//
// The search works in the unit cube: each parameter maps [0, 1] onto its
// bounds, logarithmically when both bounds are > 0 (a stiffness, a modulus:
// a factor matters, not a difference), linearly otherwise.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/model/scenario.h"
#include "core/study/scenario_tree.h"
#include "core/study/sweep.h"

namespace caldem {

struct FreeParameter {
  std::string key_text;  // as written: one key, or several tied ones "A,B"
  // Every key the value goes into (more than one when tied: gimenez2018's one
  // S_b for S_n and S_t), and each as written.
  std::vector<KeyPath> keys;
  std::vector<std::string> key_texts;
  std::string origin;         // the --free argument as given
  double lo = 0.0, hi = 0.0;  // in `unit`
  std::string unit;           // as written ("GPa"); empty for bare numbers
  bool log_scale = true;

  double value(double u) const;  // u in [0, 1] -> a value in `unit`
  double unit_coordinate(double value) const;
  // A value as the scenario file gets it: 8 significant digits and the unit.
  std::string text(double value) const;
};

// "KEY=[LO,HI]" (units allowed: "[0.25 GPa, 4 GPa]"), or "KEY1,KEY2=[LO,HI]"
// for keys that take one value. Throws StudyError naming the argument on a
// missing bracket, an empty range (LO >= HI), bounds of different
// dimensions, a malformed key or a key given twice.
FreeParameter parse_free_argument(const std::string& argument);

// The parameter's value in the scenario, in its unit: the search starts
// there. nullopt when the file does not write the key; throws StudyError
// when the value is of another dimension or outside the bounds, or when tied
// keys start at different values.
std::optional<double> start_value(const FreeParameter& p, const ScenarioTree& tree);

// The free parameters as sweep axes, one per key (tied keys each get one),
// and the values of one point spread onto those axes.
std::vector<SweepAxis> free_axes(const std::vector<FreeParameter>& free);
std::vector<std::string> axis_values(const std::vector<FreeParameter>& free, const std::vector<std::string>& values);

struct FigureTarget {
  std::string figure;  // as in figure_names ("F_max [N]")
  double value = 0.0;  // in the figure's unit
  double weight = 1.0;
};

struct CurveTarget {
  std::string file;  // the run's file the curve is read from
  std::string x_column, y_column;
  std::vector<double> x, y;  // the target's points
};

struct Target {
  std::string source;                 // the target file
  std::vector<FigureTarget> figures;  // a figures target, or
  std::optional<CurveTarget> curve;   // a curve target
};

// A target file: either a table of figures with columns `figure,value`
// (optional `weight`; values in the figure's unit or with a unit of the same
// dimension), or a curve whose first two columns (or the two named in
// `columns`, "X,Y") are columns of one of the files the run writes
// (figures.h curve_files); rows with loading = 0 are dropped when it has a
// `loading` column. Throws StudyError naming the file for a missing column,
// an unknown figure, a value of the wrong unit, a target of 0 or no rows.
Target read_target(const std::string& file, const Scenario& scenario, const std::string& columns = "");

// What the search minimises, in words for the report.
std::string objective_statement(const Target& t);

// The objective of one run: for figures sum_i w_i ((f_i - t_i) / t_i)^2; for
// a curve the RMS of y_caldem(x_i) - y_i over the target's points divided by
// max |y_i| (y_caldem by linear interpolation of the run's loading branch,
// its end values beyond its range). A run without a needed figure or curve
// scores kFailedObjective.
inline constexpr double kFailedObjective = 1e3;
struct Evaluation {
  double objective = kFailedObjective;
  std::map<std::string, double> figures;
  std::vector<double> curve_y;  // the run's y at the target's x
};
Evaluation evaluate_run(const Target& t, const std::map<std::string, double>& figures, const std::vector<double>* run_x,
                        const std::vector<double>* run_y);

// n points of a Latin hypercube in [0, 1]^d: each coordinate takes one value
// in each of n equal strata. The same seed gives the same points anywhere.
std::vector<std::vector<double>> latin_hypercube(size_t n, size_t d, uint64_t seed);

struct SearchSettings {
  std::string method = "bobyqa";  // bobyqa, neldermead, cobyla, sbplx (NLopt LN_*)
  size_t lhs_points = 0;          // 0: 2 d + 2
  size_t starts = 1;              // local searches from the best distinct start points
  double initial_step = 0.1;      // of the unit cube
  double xtol = 1e-3;             // stop when a step moves every coordinate less than this
  double stop_at = -1.0;          // stop when the objective reaches it (< 0: never)
  size_t max_runs = 100;          // evaluations, cached or not
  double max_seconds = 0.0;       // wall time of this search; 0: no limit
  uint64_t seed = 1;
  int jobs = 1;  // evaluations of the start design side by side
};

// Runs one evaluation at a point of the unit cube; `phase` is "start",
// "lhs", "search 1", ... Must be safe to call from several threads.
using Evaluator = std::function<double(const std::vector<double>& u, const std::string& phase)>;

struct SearchStep {
  size_t index = 0;  // in the order the evaluations ended
  std::string phase;
  std::vector<double> u;
  double objective = 0.0;
};

struct SearchResult {
  std::vector<double> best_u;
  double best = kFailedObjective;
  std::vector<SearchStep> path;
  std::string stop_reason;
  std::vector<std::string> search_reasons;  // per local search
  bool budget_spent = false, interrupted = false;
};

// Throws std::invalid_argument naming the methods when `method` is not one.
void check_search_method(const std::string& method);

// The start design (`start`, when given, and the Latin hypercube), then the
// local searches from its best points. Stops on the budget, the tolerance,
// stop_at, or `*interrupt` turning true. Throws std::invalid_argument for an
// unknown method.
SearchResult search(size_t dimensions, const std::optional<std::vector<double>>& start, const SearchSettings& settings,
                    const Evaluator& evaluate, const std::atomic<bool>* interrupt = nullptr);

}  // namespace caldem
