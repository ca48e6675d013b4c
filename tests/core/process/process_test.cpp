// Processes (process/) against cases with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "core/engine/engine.h"
#include "core/geometry/tools.h"
#include "core/io/scenario_loader.h"
#include "core/io/yaml_reader.h"
#include "core/process/analysis.h"
#include "core/process/process.h"
#include "core/run/runner.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

constexpr double kR = 5e-6;
const double kEStar = 1e9 / (2.0 * (1.0 - 0.09));  // grain on grain walls

double hertz_force(double R_star, double overlap) {
  return 4.0 / 3.0 * kEStar * std::sqrt(R_star) * std::pow(overlap, 1.5);
}

TEST(Compaction, PlateOnOneSphereMatchesHertz) {
  // A sphere between the collector and a plate brought to a gap g and held:
  // in equilibrium both wall contacts carry the same force, so each overlaps
  // by (2r - g) / 2 and F = 4/3 E* sqrt(r) ((2r - g)/2)^(3/2).
  Scenario s = test::bare(0.3, 0.0);
  s.walls = {test::floor_wall(), {"plate", 2 * kR + 0.01e-6, 0, -1, {}}};
  s.particles = {test::sphere({200e-6, 200e-6, kR + 0.005e-6}, kR)};
  const double gap = 2 * kR - 0.2e-6;
  s.process.kind = ProcessSpec::Kind::compaction;
  s.process.compaction.speed = 0.02;
  // Hold long enough (about 50 contact times) for the bounce to die out.
  s.process.compaction.stages = {{CompactionStage::Kind::gap, gap}, {CompactionStage::Kind::hold, 20e-6}};
  set_up_process(s.process, s);
  Engine engine(s);
  // The forces at the end of the hold, before the release lifts the plate.
  double plate = 0.0, collector = 0.0;
  while (engine.state().walls[1].stage < 2) {
    plate = engine.state().walls[1].force.z;
    collector = engine.state().walls[0].force.z;
    engine.step();
  }
  EXPECT_NEAR(plate / hertz_force(kR, 0.5 * (2 * kR - gap)), 1.0, 0.01);
  EXPECT_NEAR(collector / plate, -1.0, 1e-6);
}

TEST(Indentation, PunchOnALatticeCarriesTheContactsUnderIt) {
  // A monolayer square lattice (pitch 10.5 um) of 5 um spheres on the
  // collector under a 36 um punch pressed 0.3 um into it. Each sphere under
  // the face is squeezed between punch and collector (two equal Hertz
  // contacts), so F = N_under * 4/3 E* sqrt(r) (0.15 um)^(3/2).
  Scenario s = test::bare(0.3, 0.0, 105e-6);
  s.walls = {test::floor_wall()};
  s.time_step.rayleigh_fraction = 0.1;
  int under = 0;
  for (int ix = 0; ix < 10; ++ix)
    for (int iy = 0; iy < 10; ++iy) {
      const double x = (ix + 0.5) * 10.5e-6, y = (iy + 0.5) * 10.5e-6;
      s.particles.push_back(test::sphere({x, y, kR}, kR));
      // Centres within the punch radius meet the face; the others must clear the rim.
      const double rho = std::hypot(x - 52.5e-6, y - 52.5e-6);
      if (rho > 18e-6) {
        ASSERT_GT(std::hypot(rho - 18e-6, kR - 0.3e-6), kR + 1e-6) << "a sphere touches the rim";
      }
      under += rho < 18e-6;
    }
  s.process.kind = ProcessSpec::Kind::indentation;
  s.process.indentation = {36e-6, 0.3e-6, 0.0, 0.01, "grain"};
  set_up_process(s.process, s);
  Engine engine(s);
  // Down to the depth, then let the lattice settle under the punch held there.
  while (engine.state().tools[0].stage < 1) engine.step();
  s.tool_stages[0] = {};
  for (int k = 0; k < 20000; ++k) {
    engine.step();
    if (engine.state().tools[0].stage >= 1 && engine.state().tools[0].velocity > 0) break;
  }
  EXPECT_EQ(under, 12);
  const double expected = under * hertz_force(kR, 0.15e-6);
  // The punch rises at the end of its stage; compare while it still presses.
  EXPECT_GT(engine.state().tools[0].force.z, 0.0);
  EXPECT_NEAR(engine.state().tools[0].force.z / expected, 1.0, 0.05);
}

TEST(Indentation, WorkFromASyntheticCurve) {
  // Loading F = k h^2 to h_max = 1, unloading linear to h_f = 0.6:
  // W_tot = k/3, W_el = F_max (h_max - h_f) / 2 = 0.2 k.
  std::vector<double> h, f;
  const double k = 2.0;
  for (int i = 0; i <= 1000; ++i) {
    h.push_back(i / 1000.0);
    f.push_back(k * h.back() * h.back());
  }
  for (int i = 1; i <= 500; ++i) {
    h.push_back(1.0 - 0.5 * i / 500.0);
    f.push_back(std::max(k * (h.back() - 0.6) / 0.4, -0.1));
  }
  const IndentationWork w = indentation_work(h, f);
  EXPECT_NEAR(w.f_max, 2.0, 1e-12);
  EXPECT_NEAR(w.h_f, 0.6, 1e-9);
  EXPECT_NEAR(w.w_tot, k / 3.0, 1e-6);
  EXPECT_NEAR(w.w_el, 0.2 * k, 1e-9);
  EXPECT_NEAR(w.w_pl, k / 3.0 - 0.2 * k, 1e-6);
  EXPECT_NEAR(w.el_ratio, 0.6, 1e-5);
}

TEST(Kawakita, RecoversTheParametersOfSyntheticData) {
  const double a = 0.42, b = 35e6;
  std::vector<double> P, C;
  for (int i = 1; i <= 40; ++i) {
    P.push_back(i * 5e6);
    C.push_back(a * P.back() / (b + P.back()) * (1.0 + 0.002 * std::sin(i)));  // 0.2% noise
  }
  const KawakitaFit fit = fit_kawakita(P, C);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.a / a, 1.0, 0.01);
  EXPECT_NEAR(fit.b / b, 1.0, 0.03);
  EXPECT_GT(fit.r_squared, 0.999);
}

TEST(InertialNumber, OfAKnownState) {
  // I = (v/h) d sqrt(rho/P) = (1 / 1e-4) 1e-5 sqrt(2000 / 1e5).
  EXPECT_NEAR(inertial_number(1.0, 1e-4, 1e-5, 2000.0, 1e5), 0.1 * std::sqrt(0.02), 1e-15);
  EXPECT_EQ(inertial_number(1.0, 1e-4, 1e-5, 2000.0, 0.0), 0.0);
}

TEST(Roll, ContactGeometryOfTheCylinder) {
  ToolSpec roll;
  roll.kind = ToolSpec::Kind::roll;
  roll.radius = 0.4;
  ToolState st;
  st.z = 8e-6;  // the gap
  // A sphere right under the axis, top at 10 um: overlap 2 um, normal up.
  ToolContact c = roll_contact(roll, st, {0, 0, 5e-6}, 5e-6, 0.0);
  EXPECT_NEAR(c.overlap, 2e-6, 1e-15);
  EXPECT_NEAR(c.normal.z, 1.0, 1e-12);
  // 1 mm ahead of the axis: r minus the distance from the centre to the
  // cylinder surface along the line to the axis.
  c = roll_contact(roll, st, {0, 0, 5e-6}, 5e-6, 1e-3);
  const double axis_z = 8e-6 + 0.4;
  EXPECT_NEAR(c.overlap, 5e-6 - (std::hypot(1e-3, axis_z - 5e-6) - 0.4), 1e-15);
  EXPECT_LT(c.overlap, 2e-6 - (0.4 - std::sqrt(0.16 - 1e-6)) + 1e-8);
}

TEST(Tools, PunchMeetsTheNearestImageTheRollTheUnwrappedParticle) {
  const double lx = 100e-6, ly = 100e-6, r = 5e-6;
  ToolSpec punch;
  punch.radius = 20e-6;
  punch.axis_x = 50e-6;
  punch.axis_y = 50e-6;
  const ToolState ps = tool_state_at(punch, 12e-6);  // the face at z = 12 um
  EXPECT_DOUBLE_EQ(ps.x, 50e-6);
  EXPECT_DOUBLE_EQ(ps.z, 12e-6);
  // A sphere at x = 140 um is the image at 40 um: 10 um off the axis, under
  // the face, 3 um into it. Its image count does not matter to the punch.
  double dx = 0.0;
  ToolContact c = tool_contact(punch, ps, {140e-6, 50e-6, 10e-6}, r, 3, lx, ly, &dx);
  EXPECT_NEAR(dx, -10e-6, 1e-18);
  EXPECT_NEAR(c.overlap, 3e-6, 1e-15);
  EXPECT_DOUBLE_EQ(c.normal.z, 1.0);
  const Vec3 v = tool_surface_velocity(punch, ps, -0.02, c, {140e-6, 50e-6, 10e-6}, dx);
  EXPECT_EQ(v.x, 0.0);
  EXPECT_EQ(v.z, -0.02);
  // The roll at x = 1 mm meets a sphere at x = 50 um with 10 images, i.e. at
  // 1.05 mm unwrapped: 50 um ahead of its axis.
  ToolSpec roll;
  roll.kind = ToolSpec::Kind::roll;
  roll.radius = 0.2;
  roll.z = 8e-6;
  roll.angular_velocity = 150.0;
  const ToolState rs = tool_state_at(roll, 1e-3);
  EXPECT_DOUBLE_EQ(rs.x, 1e-3);
  EXPECT_DOUBLE_EQ(rs.z, 8e-6);
  c = tool_contact(roll, rs, {50e-6, 50e-6, 5e-6}, r, 10, lx, ly, &dx);
  EXPECT_NEAR(dx, 50e-6, 1e-18);
  EXPECT_NEAR(c.overlap, r - (std::hypot(50e-6, 8e-6 + 0.2 - 5e-6) - 0.2), 1e-15);
  // Its surface moves at the line speed plus omega x arm; at 30 m/s and
  // 150 rad/s of a 0.2 m radius the lowest point is at rest (no slip): at the
  // contact, 50 um ahead, u_x = 30 - 150 (0.2 - ...) ~ 0 and u_z = -150 * 50 um.
  const Vec3 u = tool_surface_velocity(roll, rs, 30.0, c, {50e-6, 50e-6, 5e-6}, dx);
  const double arm_x = dx + (c.point.x - 50e-6), arm_z = c.point.z - (8e-6 + 0.2);
  EXPECT_NEAR(u.x, 30.0 + 150.0 * arm_z, 1e-12);
  EXPECT_NEAR(u.z, -150.0 * arm_x, 1e-12);
  EXPECT_NEAR(u.x, 0.0, 1e-3);
  EXPECT_NEAR(u.z, -150.0 * 50e-6, 1e-5);
}

// A row of nine spheres 11 um apart on the floor of the 100 um cell of `s`,
// under a 1 mm roll of the particles' material set up at `gap` and `speed`.
Scenario roll_over_a_row(Scenario s, double gap, double speed) {
  s.time_step.rayleigh_fraction = 0.2;
  s.walls = {test::floor_wall()};
  for (int ix = 0; ix < 9; ++ix) s.particles.push_back(test::sphere({(ix + 0.5) * 11e-6, 50e-6, kR}, kR));
  s.process.kind = ProcessSpec::Kind::roll;
  s.process.roll.radius = 1e-3;
  s.process.roll.gap = gap;
  s.process.roll.line_speed = speed;
  s.process.roll.material = "grain";
  set_up_process(s.process, s);
  return s;
}

TEST(Roll, RigidMonolayerSqueezedToTheGap) {
  // Stiff spheres in a row under a roll with a gap 0.1 um below their tops,
  // held by friction and rolling friction on the floor: each sphere under the
  // roll sits between two equal contacts, so its largest overlap is close to
  // half the interference, 0.05 um. (Frictionless spheres on a frictionless
  // floor are pushed ahead of the nip, the whole periodic row with them, and
  // never squeezed.)
  Scenario stiff = test::bare(0.3, 0.5, 100e-6, 0.5);
  stiff.materials[0].youngs_modulus = 1e10;
  const Scenario s = roll_over_a_row(stiff, 2 * kR - 0.1e-6, 0.2);
  Engine engine(s);
  double max_overlap = 0.0, max_force = 0.0;
  while (!process_done(s.process, engine)) {
    engine.step();
    max_overlap = std::max(max_overlap, engine.diagnostics().max_overlap);
    max_force = std::max(max_force, engine.state().tools[0].force.z);
  }
  EXPECT_NEAR(max_overlap / 0.05e-6, 1.0, 0.1);
  EXPECT_GT(max_force, 0.0);
}

TEST(Roll, StartsClearOfTheBedAndHasNoPeriodicImage) {
  // A row of spheres across the whole periodic cell and a roll whose nip
  // reach sqrt(2 R (top - gap)) = 44.7 um is less than the cell: the roll
  // starts just clear of the bed, so it carries no force at step 0, and
  // nothing stops the run (an image of the roll one cell ahead would sit
  // inside the bed and blow it up).
  const Scenario s = roll_over_a_row(test::bare(0.3, 0.0, 100e-6), 2 * kR - 1e-6, 1.0);
  Engine engine(s);
  EXPECT_EQ(engine.state().tools[0].force.z, 0.0);
  double max_force = 0.0;
  for (int step = 0; step < 3000 && !process_done(s.process, engine); ++step) {
    ASSERT_NO_THROW(engine.step());
    max_force = std::max(max_force, engine.state().tools[0].force.z);
  }
  EXPECT_GT(max_force, 0.0);
  // By default the axis ends over 0.8 of the cell.
  EXPECT_NEAR(s.tool_stages[0][0].target, 0.8 * 100e-6, 1e-12);
}

TEST(ProcessFiles, CompactionRunWritesItsCurveAndFit) {
  namespace fs = std::filesystem;
  std::string text = default_scenario_text();
  // The default bed, compacted by the process instead of the plate's stages.
  text += R"(
process:
  compaction:
    plate: plate
    speed: 1 m/s
    stages: [{pressure: 2 bar}, {hold: 1 us}]
)";
  test::replace_once(text, "run: {steps: 6000}", "run: {steps: 40000}");
  // A quarter of the default footprint keeps this test quick.
  test::replace_once(text, "count: 1800", "count: 450");
  test::replace_once(text, "box: {x: 160 um, y: 160 um}", "box: {x: 80 um, y: 80 um}");
  const Scenario s = load_scenario_text(text, "compaction-test", ".");
  RunOptions options;
  options.out_dir = (fs::temp_directory_path() / ("caldem_proc_" + std::to_string(::getpid()))).string();
  // Every output has its pairs' results (the runner keeps them at output
  // steps only, Engine::keep_pair_results), the one at the step the process
  // ended, which no output interval foresees, too.
  size_t outputs = 0, without_results = 0;
  int64_t last_output = -1;
  options.on_output = [&](const Engine& e) {
    ++outputs;
    without_results += !e.state().pairs.has_results();
    last_output = e.state().step;
  };
  const RunResult r = run_scenario(s, options);
  EXPECT_LT(r.stats.steps, 40000);  // the process ended the run
  EXPECT_GT(outputs, 2u);
  EXPECT_EQ(without_results, 0u);
  EXPECT_EQ(last_output, r.stats.steps);
  EXPECT_NE(r.stats.steps % std::max<int64_t>(1, s.output.every), 0);  // not an output interval's step
  std::ifstream in(fs::path(options.out_dir) / "compaction.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "time [s],plate_z [m],pressure [Pa],thickness [m],compression [%],porosity,inertial_number,loading");
  std::ifstream summary(fs::path(options.out_dir) / "summary.json");
  const std::string json((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(json.find("\"kawakita\""), std::string::npos);
  EXPECT_NE(json.find("\"springback_percent\""), std::string::npos);
  fs::remove_all(options.out_dir);
}

// The process's part of summary.json of a run of `text` with rows every `every` steps.
nlohmann::json process_summary(std::string text, const std::string& every, const std::string& tag) {
  namespace fs = std::filesystem;
  test::replace_once(text, "output: {every: 1000}", "output: {every: " + every + "}");
  const Scenario s = load_scenario_text(text, "ladder-" + every + ".yaml", ".");
  RunOptions options;
  options.out_dir = (fs::temp_directory_path() / ("caldem_ladder_" + tag + std::to_string(::getpid()))).string();
  run_scenario(s, options);
  std::ifstream in(fs::path(options.out_dir) / "summary.json");
  nlohmann::json j = nlohmann::json::parse(in)["process"];
  std::ifstream csv(fs::path(options.out_dir) / "compaction.csv");
  std::string line;
  size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  j["rows"] = rows - 1;
  fs::remove_all(options.out_dir);
  return j;
}

std::string ladder_text() {
  std::ifstream in(std::string(CALDEM_SCENARIOS) + "/compaction_ladder.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  if (text.empty()) throw std::runtime_error("cannot read compaction_ladder.yaml");
  return text;
}

TEST(ProcessFiles, CompactionFiguresDoNotDependOnTheOutputInterval) {
  // compaction_ladder.yaml on a quarter of its footprint. The recorder follows
  // every step, and the engine's numbers do not depend on the output interval,
  // so rows every 1000 steps and every 7 give the same figures to the last bit;
  // the largest pressure reaches the last stage's 60 bar (the plate stops at
  // the first step at or past it, so at most a step's load increase above).
  std::string text = ladder_text();
  test::replace_once(text, "count: 800", "count: 200");
  test::replace_once(text, "box: {x: 120 um, y: 120 um}", "box: {x: 60 um, y: 60 um}");
  const nlohmann::json sparse = process_summary(text, "1000", "a"), dense = process_summary(text, "7", "b");
  EXPECT_GE(sparse["max_pressure_Pa"].get<double>(), 60e5);
  EXPECT_LT(sparse["max_pressure_Pa"].get<double>(), 60e5 * 1.01);
  for (const char* key :
       {"max_pressure_Pa", "smallest_gap_m", "thickness_after_release_m", "springback_percent", "max_inertial_number"})
    EXPECT_DOUBLE_EQ(sparse[key].get<double>(), dense[key].get<double>()) << key;
  EXPECT_TRUE(sparse["kawakita"]["ok"].get<bool>());
  EXPECT_DOUBLE_EQ(sparse["kawakita"]["b_Pa"].get<double>(), dense["kawakita"]["b_Pa"].get<double>());
  EXPECT_DOUBLE_EQ(sparse["kawakita"]["a"].get<double>(), dense["kawakita"]["a"].get<double>());
  // Six stages and the release: a row at the start, at each stage's end and at the end.
  EXPECT_GE(sparse["rows"].get<size_t>(), 8u);
}

TEST(LoadingBranch, BinsOfItsFinalSpacingFromTheStart) {
  // A noisy loading curve of ten thousand steps with a hold and a reload in
  // it: the thinned branch has the bins of its final spacing kept from the
  // first step (sums to rounding), at most kMaxPoints of them; the reload
  // below the compression reached adds nothing, and each point is the mean of
  // its bin's steps.
  LoadingBranch thinned;
  std::vector<std::pair<double, double>> curve;
  for (int k = 0; k < 10000; ++k) {
    const double c = k < 5000 ? 2e-5 * k : 2e-5 * (k - 1000);  // back by 1000 steps' compression at k = 5000
    const double p = 1e9 * c * c * (1.0 + 0.05 * std::sin(0.37 * k));
    curve.push_back({p, c});
    thinned.add(p, c);
  }
  EXPECT_LE(thinned.points(), LoadingBranch::kMaxPoints);
  EXPECT_GT(thinned.points(), LoadingBranch::kMaxPoints / 4);
  LoadingBranch direct(thinned.delta());
  for (const auto& [p, c] : curve) direct.add(p, c);
  ASSERT_EQ(direct.points(), thinned.points());
  const std::vector<double> pd = direct.pressure(), pt = thinned.pressure();
  const std::vector<double> cd = direct.compression(), ct = thinned.compression();
  for (size_t k = 0; k < pd.size(); ++k) {
    EXPECT_NEAR(pt[k] / pd[k], 1.0, 1e-12);
    EXPECT_NEAR(ct[k] / cd[k], 1.0, 1e-12);
  }
  // The last bin by hand: the steps of the first pass and of the reload whose
  // compression lies in it beyond the largest before them.
  const double delta = thinned.delta(), lo = std::floor(ct.back() / delta) * delta;
  double sum = 0.0, n = 0.0, c_max = 0.0;
  for (const auto& [p, c] : curve) {
    if (!(c > c_max)) continue;
    c_max = c;
    if (c >= lo) sum += p, n += 1.0;
  }
  EXPECT_NEAR(pt.back() / (sum / n), 1.0, 1e-12);
}

TEST(Indentation, WorkStreamGivesTheWorkOfTheWholeCurve) {
  // Loading, a shallower dip and a deeper second peak, then unloading through
  // zero: the stream, point by point, gives what the whole curve gives, and
  // the work of the synthetic curve of WorkFromASyntheticCurve.
  std::vector<double> h, f;
  for (int i = 0; i <= 400; ++i) h.push_back(0.5 * i / 400.0), f.push_back(2.0 * h.back() * h.back());
  for (int i = 1; i <= 50; ++i) h.push_back(0.5 - 0.05 * i / 50.0), f.push_back(0.5 - 2.0 * (0.5 - h.back()));
  for (int i = 1; i <= 600; ++i) h.push_back(0.45 + 0.55 * i / 600.0), f.push_back(2.0 * h.back() * h.back());
  for (int i = 1; i <= 500; ++i)
    h.push_back(1.0 - 0.5 * i / 500.0), f.push_back(std::max(2.0 * (h.back() - 0.6) / 0.4, -0.1));
  IndentationWorkStream stream;
  for (size_t k = 0; k < h.size(); ++k) stream.add(h[k], f[k]);
  const IndentationWork a = stream.result(), b = indentation_work(h, f);
  EXPECT_EQ(a.h_max, 1.0);
  EXPECT_NEAR(a.f_max, 2.0, 1e-12);
  EXPECT_NEAR(a.h_f, 0.6, 1e-9);
  EXPECT_NEAR(a.w_el, 0.4, 1e-9);
  EXPECT_EQ(a.w_tot, b.w_tot);
  EXPECT_EQ(a.w_el, b.w_el);
  EXPECT_EQ(a.h_f, b.h_f);
}

TEST(LoadedMaximum, CountsOnlyLoadsNearTheLargest) {
  // Loads 1..100 with a share of 0.5: the load 50 always counts, loads below
  // 50 / 2^(1/8) = 45.9 never do, whatever their value.
  LoadedMaximum m;
  for (int load = 1; load <= 100; ++load) m.add(load, load <= 45 ? 1000.0 : load == 50 ? 2.0 : 1.0 / load);
  EXPECT_DOUBLE_EQ(m.result(0.5), 2.0);
  EXPECT_DOUBLE_EQ(m.result(0.01), 1000.0);
}

}  // namespace
}  // namespace caldem
