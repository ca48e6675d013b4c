// Calibration without runs: free parameters and their scaling, target files
// and their errors, the objective, the Latin hypercube, and the search on
// functions whose minimum is known.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>

#include "core/io/scenario_loader.h"
#include "core/study/calibration.h"
#include "core/study/figures.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

namespace fs = std::filesystem;

const std::string kLadder = std::string(CALDEM_RESOURCE_DIR) + "/scenarios/compaction_ladder.yaml";

using test::error_of;

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("caldem_cal_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(FreeParameter, BoundsWithUnitsAreLogScaled) {
  const FreeParameter p = parse_free_argument("materials.am.youngs_modulus=[0.25 GPa, 4 GPa]");
  EXPECT_EQ(p.key_text, "materials.am.youngs_modulus");
  EXPECT_EQ(p.unit, "GPa");
  EXPECT_DOUBLE_EQ(p.lo, 0.25);
  EXPECT_DOUBLE_EQ(p.hi, 4.0);
  EXPECT_TRUE(p.log_scale);
  EXPECT_NEAR(p.value(0.5), 1.0, 1e-12);  // the geometric middle
  EXPECT_NEAR(p.unit_coordinate(2.0), 0.75, 1e-12);
  EXPECT_EQ(p.text(1.0), "1 GPa");
  // A bare bound beside one with a unit is SI; a range through 0 is linear.
  EXPECT_DOUBLE_EQ(parse_free_argument("k=[5e8, 2 GPa]").lo, 0.5);
  const FreeParameter f = parse_free_argument("contacts[0].friction=[0, 0.8]");
  EXPECT_FALSE(f.log_scale);
  EXPECT_DOUBLE_EQ(f.value(0.25), 0.2);
}

TEST(FreeParameter, EmptyOrMalformedRangesAreErrorsNamingTheArgument) {
  EXPECT_EQ(error_of([] { parse_free_argument("a=[2 GPa, 1 GPa]"); }),
            "--free a=[2 GPa, 1 GPa]: an empty range: the lower bound 2 GPa is not below the upper bound 1 GPa");
  EXPECT_NE(error_of([] { parse_free_argument("a=[1,1]"); }).find("--free a=[1,1]: an empty range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_free_argument("a=[]"); }).find("--free a=[]: an empty range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_free_argument("a=1,2"); }).find("in brackets"), std::string::npos);
  EXPECT_NE(error_of([] { parse_free_argument("a=[1 GPa, 2 um]"); }).find("different units"), std::string::npos);
  EXPECT_NE(error_of([] { parse_free_argument("a=[1 furlong, 2]"); }).find("--free a=[1 furlong, 2]"),
            std::string::npos);
}

TEST(FreeParameter, StartsAtTheScenariosValue) {
  const ScenarioTree t = ScenarioTree::load_file(kLadder);
  EXPECT_DOUBLE_EQ(*start_value(parse_free_argument("materials.am.youngs_modulus=[0.25 GPa, 4 GPa]"), t), 1.0);
  EXPECT_DOUBLE_EQ(*start_value(parse_free_argument("materials.am.youngs_modulus=[1e8, 1e10]"), t), 1e9);
  EXPECT_FALSE(start_value(parse_free_argument("contacts[0].surface_energy=[0.1, 1]"), t));
  EXPECT_NE(error_of([&] {
              start_value(parse_free_argument("materials.am.youngs_modulus=[2 GPa, 4 GPa]"), t);
            }).find("outside the bounds"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              start_value(parse_free_argument("materials.am.youngs_modulus=[1 um, 4 um]"), t);
            }).find("has units of"),
            std::string::npos);
}

TEST(FreeParameter, TiedKeysTakeOneValueAndMustStartTogether) {
  const std::string lattice = std::string(CALDEM_TEST_DATA) + "/calibration_lattice.yaml";
  const ScenarioTree t = ScenarioTree::load_file(lattice);
  const FreeParameter p =
      parse_free_argument("contacts[0].bond.normal_stiffness, contacts[0].bond.shear_stiffness=[1e12,1e14]");
  ASSERT_EQ(p.keys.size(), 2u);
  EXPECT_EQ(p.key_texts,
            (std::vector<std::string>{"contacts[0].bond.normal_stiffness", "contacts[0].bond.shear_stiffness"}));
  EXPECT_DOUBLE_EQ(*start_value(p, t), 5e12);
  // One value per parameter becomes one per key, and the variant has both.
  const FreeParameter e = parse_free_argument("materials.grain.youngs_modulus=[0.3 GPa,5 GPa]");
  const std::vector<SweepAxis> axes = free_axes({e, p});
  ASSERT_EQ(axes.size(), 3u);
  const std::vector<std::string> values = axis_values({e, p}, {"1 GPa", "2e13 N/m3"});
  EXPECT_EQ(values, (std::vector<std::string>{"1 GPa", "2e13 N/m3", "2e13 N/m3"}));
  const Variant v = make_variant(t, axes, values, "tied");
  EXPECT_EQ(*v.tree.get(p.keys[0]), "2e13 N/m3");
  EXPECT_EQ(*v.tree.get(p.keys[1]), "2e13 N/m3");
  // Keys that start apart would move from two starts at once: refused.
  ScenarioTree apart = t;
  apart.set(p.keys[1], "6e12 N/m3");
  EXPECT_NE(error_of([&] { start_value(p, apart); }).find("tied keys start at different values"), std::string::npos);
  EXPECT_NE(error_of([] { parse_free_argument("a.b,a.b=[1,2]"); }).find("the key a.b is given twice"),
            std::string::npos);
}

TEST(Target, FiguresTableIsCheckedAgainstTheRunsFigures) {
  const Scenario s = load_scenario_file(kLadder);
  const Target t = read_target(write_temp("ok.csv", "figure,value,weight\nspringback [%],6.2,1\n"
                                                    "max_pressure [Pa],55 bar,2\n"),
                               s);
  ASSERT_EQ(t.figures.size(), 2u);
  EXPECT_DOUBLE_EQ(t.figures[0].value, 6.2);  // a bare number is in the figure's unit
  EXPECT_DOUBLE_EQ(t.figures[1].value, 55e5);
  EXPECT_DOUBLE_EQ(t.figures[1].weight, 2.0);
  const std::string no_value = write_temp("novalue.csv", "figure,target\nspringback [%],6\n");
  EXPECT_NE(error_of([&] {
              read_target(no_value, s);
            }).find("--target " + no_value + ": a table of target figures needs"),
            std::string::npos);
  const std::string unknown = write_temp("unknown.csv", "figure,value\nF_max [N],1e-3\n");
  EXPECT_NE(error_of([&] { read_target(unknown, s); }).find(":2: the run has no figure 'F_max [N]'"),
            std::string::npos);
  const std::string wrong_unit = write_temp("unit.csv", "figure,value\nmax_pressure [Pa],3 um\n");
  EXPECT_NE(error_of([&] { read_target(wrong_unit, s); }).find("has units of m"), std::string::npos);
  const std::string zero = write_temp("zero.csv", "figure,value\nspringback [%],0\n");
  EXPECT_NE(error_of([&] { read_target(zero, s); }).find("a target of 0"), std::string::npos);
  EXPECT_NE(error_of([&] { read_target("/nonexistent/target.csv", s); }).find("--target /nonexistent/target.csv"),
            std::string::npos);
}

TEST(Target, CurveColumnsMustBeThoseOfAFileTheRunWrites) {
  const Scenario s = load_scenario_file(kLadder);
  const Target t = read_target(write_temp("curve.csv", "compression [%],pressure [Pa],loading\n1,100,1\n2,300,1\n"
                                                       "3,200,0\n"),
                               s);
  ASSERT_TRUE(t.curve);
  EXPECT_EQ(t.curve->file, "compaction.csv");
  EXPECT_EQ(t.curve->x, (std::vector<double>{1, 2}));  // the unloading row is dropped
  const std::string missing = write_temp("missing.csv", "depth [m],force [N]\n1e-6,1e-3\n");
  const std::string e = error_of([&] { read_target(missing, s); });
  EXPECT_NE(e.find("the columns 'depth [m]' and 'force [N]' are not both columns of a file the run writes"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("compaction.csv: 'time [s]'"), std::string::npos) << e;
  const std::string one = write_temp("one.csv", "pressure [Pa]\n1\n");
  EXPECT_NE(error_of([&] { read_target(one, s); }).find("a target curve needs two columns"), std::string::npos);
  const std::string wide = write_temp("wide.csv", "time [s],porosity,pressure [Pa]\n0,0.5,10\n");
  EXPECT_EQ(read_target(wide, s, "porosity,pressure [Pa]").curve->y, std::vector<double>{10});
  EXPECT_NE(error_of([&] { read_target(wide, s, "porosity,stress"); }).find("no column 'stress'"), std::string::npos);
}

TEST(Objective, SumOfSquaredRelativeErrorsAndCurveRms) {
  Target figures;
  figures.figures = {{"a", 2.0, 1.0}, {"b", 10.0, 4.0}};
  // (0.2 / 2)^2 + 4 (1 / 10)^2 = 0.01 + 0.04
  EXPECT_NEAR(evaluate_run(figures, {{"a", 2.2}, {"b", 9.0}}, nullptr, nullptr).objective, 0.05, 1e-15);
  EXPECT_EQ(evaluate_run(figures, {{"a", 2.2}}, nullptr, nullptr).objective, kFailedObjective);
  EXPECT_EQ(evaluate_run(figures, {{"a", 2.2}, {"b", NAN}}, nullptr, nullptr).objective, kFailedObjective);
  Target curve;
  curve.curve = CurveTarget{"f.csv", "x", "y", {0.0, 1.0, 2.0}, {0.0, 2.0, 4.0}};
  const std::vector<double> x = {0.0, 2.0}, y = {1.0, 5.0};  // y = 1 + 2x: off by 1 everywhere
  const Evaluation e = evaluate_run(curve, {}, &x, &y);
  EXPECT_NEAR(e.objective, 1.0 / 4.0, 1e-15);  // RMS 1 over max |y| 4
  EXPECT_EQ(e.curve_y, (std::vector<double>{1.0, 3.0, 5.0}));
  EXPECT_EQ(evaluate_run(curve, {}, nullptr, nullptr).objective, kFailedObjective);
}

TEST(LatinHypercube, EachCoordinateFillsEveryStratumOnce) {
  const auto points = latin_hypercube(7, 3, 42);
  ASSERT_EQ(points.size(), 7u);
  for (size_t j = 0; j < 3; ++j) {
    std::set<int> strata;
    for (const auto& p : points) {
      EXPECT_GE(p[j], 0.0);
      EXPECT_LT(p[j], 1.0);
      strata.insert(static_cast<int>(p[j] * 7));
    }
    EXPECT_EQ(strata.size(), 7u);
  }
  EXPECT_EQ(latin_hypercube(7, 3, 42), points);
  EXPECT_NE(latin_hypercube(7, 3, 43), points);
}

// A smooth valley with its minimum at a known point of the unit cube.
double valley(const std::vector<double>& u) {
  const double a = u[0] - 0.3, b = u[1] - 0.7;
  return a * a + 4.0 * b * b + 0.5 * a * b;
}

class Search : public ::testing::TestWithParam<std::string> {};

TEST_P(Search, FindsTheMinimumOfASmoothValley) {
  SearchSettings settings;
  settings.method = GetParam();
  settings.max_runs = 300;
  settings.xtol = 1e-5;
  const SearchResult r = search(2, std::vector<double>{0.9, 0.1}, settings,
                                [](const std::vector<double>& u, const std::string&) { return valley(u); });
  EXPECT_NEAR(r.best_u[0], 0.3, 1e-3) << r.stop_reason;
  EXPECT_NEAR(r.best_u[1], 0.7, 1e-3) << r.stop_reason;
  EXPECT_FALSE(r.budget_spent) << r.stop_reason;
  EXPECT_EQ(r.path.size(), r.path.back().index);
  EXPECT_EQ(r.path.front().phase, "start");
}

INSTANTIATE_TEST_SUITE_P(Methods, Search, ::testing::Values("bobyqa", "neldermead", "cobyla", "sbplx"));

TEST(SearchBudget, StopsAtMaxRunsAndSaysSo) {
  SearchSettings settings;
  settings.max_runs = 9;
  const SearchResult r =
      search(2, std::nullopt, settings, [](const std::vector<double>& u, const std::string&) { return valley(u); });
  EXPECT_EQ(r.path.size(), 9u);
  EXPECT_TRUE(r.budget_spent);
  EXPECT_EQ(r.stop_reason, "the budget of 9 runs (--max-runs) is spent");
}

TEST(SearchBudget, AnInterruptStopsTheSearch) {
  SearchSettings settings;
  std::atomic<bool> interrupt{false};
  size_t calls = 0;
  const SearchResult r = search(
      2, std::nullopt, settings,
      [&](const std::vector<double>& u, const std::string&) {
        if (++calls == 8) interrupt = true;
        return valley(u);
      },
      &interrupt);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.path.size(), 8u);
  EXPECT_NE(r.stop_reason.find("interrupted"), std::string::npos);
}

// Resuming replays the evaluations kept so far (answered from the cache)
// and goes on exactly as the search that was never stopped.
TEST(SearchBudget, ResumedSearchFollowsTheUninterruptedPath) {
  SearchSettings settings;
  settings.max_runs = 400;  // both searches converge within it: the path does not depend on their timing
  settings.starts = 2;
  settings.jobs = 2;
  std::mutex lock;
  std::map<std::vector<double>, double> kept;
  size_t computed = 0;
  auto cached = [&](const std::vector<double>& u, const std::string&) {
    std::lock_guard<std::mutex> g(lock);
    auto it = kept.find(u);
    if (it != kept.end()) return it->second;
    ++computed;
    return kept[u] = valley(u);
  };
  const SearchResult whole = search(2, std::vector<double>{0.9, 0.1}, settings, cached);
  const size_t whole_computed = computed;
  kept.clear();
  computed = 0;
  settings.max_runs = 15;
  search(2, std::vector<double>{0.9, 0.1}, settings, cached);
  const size_t first_part = computed;
  computed = 0;
  settings.max_runs = 400;
  const SearchResult resumed = search(2, std::vector<double>{0.9, 0.1}, settings, cached);
  EXPECT_EQ(resumed.best_u, whole.best_u);
  EXPECT_EQ(resumed.best, whole.best);
  EXPECT_FALSE(whole.budget_spent);
  EXPECT_LE(first_part, 15u);  // 15 requests; a point asked twice is computed once
  // Nothing of the first part was computed again, and nothing else was.
  EXPECT_EQ(first_part + computed, whole_computed);
}

TEST(SearchBudget, UnknownMethodFailsBeforeAnyEvaluation) {
  SearchSettings settings;
  settings.method = "simulated-annealing";
  size_t calls = 0;
  EXPECT_THROW(search(2, std::nullopt, settings,
                      [&](const std::vector<double>& u, const std::string&) {
                        ++calls;
                        return valley(u);
                      }),
               std::invalid_argument);
  EXPECT_EQ(calls, 0u);
}

}  // namespace
}  // namespace caldem
