// Growth packing and the whole recipe-to-structure path on a small electrode.
#include <algorithm>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "core/engine/engine.h"
#include "core/generate/electrode_builder.h"
#include "core/io/scenario_loader.h"
#include "core/io/yaml_reader.h"
#include "core/run/prepare.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

constexpr double um = 1e-6;

const char* kRecipe = R"(
caldem: 1
name: small-electrode
seed: 5
materials:
  graphite: {density: 2.2 g/cm3, youngs_modulus: 0.45 GPa, poisson_ratio: 0.3}
electrode:
  box: {x: 40 um, y: 40 um}
  thickness: 30 um
  porosity: 0.55
  phases:
    - name: graphite
      material: graphite
      mass_fraction: 0.96
      size: {diameters: [5 um, 8 um], volume_fractions: [0.4, 0.6]}
    - name: binder
      mass_fraction: 0.04
      density: 1.2 g/cm3
      implicit: true
  growth: {steps: 1500}
  bonds: {criterion: gimenez2018}
  measure: {monte_carlo_points: 200000, slices: 4, grid_spacing: 0.5 um}
contacts:
  - {between: [graphite, graphite], model: hertz_mindlin, restitution: 0.25}
run: {steps: 10}
)";

Scenario small() { return load_scenario_text(kRecipe, "small.yaml", "."); }

TEST(ElectrodeRecipe, LoadsWithoutParticles) {
  const Scenario s = small();
  ASSERT_TRUE(s.electrode.has_value());
  EXPECT_TRUE(s.particles.empty());
  EXPECT_DOUBLE_EQ(s.box_x, 40 * um);
  EXPECT_EQ(s.electrode->phases.size(), 2u);
  EXPECT_TRUE(s.electrode->phases[1].implicit_in_bonds);
}

TEST(ElectrodeRecipe, BadFractionNamesTheKey) {
  std::string text = kRecipe;
  test::replace_once(text, "mass_fraction: 0.96", "mass_fraction: 0.90");
  try {
    load_scenario_text(text, "small.yaml", ".");
    FAIL() << "expected an error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("electrode.phases"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sum to 1"), std::string::npos) << e.what();
  }
}

TEST(ElectrodeRecipe, BondRadiusIsNamedAndItsMultiplierNeedsTheMinRule) {
  std::string text = kRecipe;
  test::replace_once(text, "bonds: {criterion: gimenez2018}",
                     "bonds: {criterion: gimenez2018, radius: min, radius_multiplier: 1}");
  const Scenario s = load_scenario_text(text, "small.yaml", ".");
  EXPECT_EQ(s.electrode->bonds->radius, BondRadius::lambda_min);
  EXPECT_DOUBLE_EQ(s.electrode->bonds->radius_multiplier, 1.0);
  for (const char* bad :
       {"bonds: {criterion: gimenez2018, radius_multiplier: 1}", "bonds: {criterion: gimenez2018, radius: harmonic}"}) {
    std::string t = kRecipe;
    test::replace_once(t, "bonds: {criterion: gimenez2018}", bad);
    try {
      load_scenario_text(t, "small.yaml", ".");
      ADD_FAILURE() << "expected an error for " << bad;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("small.yaml:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(
                    std::string(bad).find("harmonic") != std::string::npos ? "radius" : "radius_multiplier"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(ElectrodeGeneration, HitsPorosityAndThicknessAndIsDeterministic) {
  const Scenario s = small();
  const ElectrodeStructure a = build_electrode(s);
  const StructureMeasurements& m = a.measurements;
  EXPECT_NEAR(m.exact.porosity, 0.55, 0.005);
  EXPECT_NEAR(m.grid.porosity, m.exact.porosity, 0.01);
  EXPECT_NEAR(m.monte_carlo.porosity, m.exact.porosity, 4.0 * m.monte_carlo.standard_error + 1e-3);
  EXPECT_LE(m.thickness_max_top, 30 * um * 1.001);
  EXPECT_GT(m.thickness_max_top, 29 * um);
  ASSERT_TRUE(a.calibration.has_value());
  EXPECT_TRUE(a.calibration->reached);
  EXPECT_LT(a.growth->final_max_overlap, 0.01);

  const ElectrodeStructure b = build_electrode(s);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (size_t k = 0; k < a.particles.size(); ++k) {
    EXPECT_EQ(a.particles[k].position.x, b.particles[k].position.x);
    EXPECT_EQ(a.particles[k].position.z, b.particles[k].position.z);
  }
  EXPECT_EQ(a.bonds.size(), b.bonds.size());
}

// Volume-weighted quantile of built spheres: the smallest diameter at which
// the cumulative sphere volume reaches p (laser diffraction's x_p,3 of the set).
double built_quantile(const std::vector<ParticleInit>& particles, double p) {
  std::vector<double> d;
  for (const ParticleInit& q : particles) d.push_back(2.0 * q.radius);
  std::sort(d.begin(), d.end());
  double total = 0.0, cumulative = 0.0;
  for (double x : d) total += x * x * x;
  for (double x : d) {
    cumulative += x * x * x;
    if (cumulative >= p * total) return x;
  }
  return d.back();
}

// The built structure's x10,3 / x50,3 / x90,3 are the recipe's within 2 %, for
// a nearly log-normal recipe (gimenez2018 C1), a broad log-normal one and one
// that no log-normal passes through (3 / 7 / 14 um).
TEST(ElectrodeGeneration, BuiltStructureHasTheRecipesVolumeQuantiles) {
  for (const char* size :
       {"{x10: 4.03 um, x50: 5.99 um, x90: 8.94 um, classes: 5}", "{x10: 2 um, x50: 5 um, x90: 12.5 um, classes: 5}",
        "{x10: 3 um, x50: 7 um, x90: 14 um, classes: 5}"}) {
    std::string text = kRecipe;
    test::replace_once(text, "{diameters: [5 um, 8 um], volume_fractions: [0.4, 0.6]}", size);
    test::replace_once(text, "box: {x: 40 um, y: 40 um}", "box: {x: 50 um, y: 50 um}");
    test::replace_once(text, "monte_carlo_points: 200000, slices: 4, grid_spacing: 0.5 um",
                       "monte_carlo_points: 20000, slices: 2, grid_spacing: 2 um");  // the sizes are the claim
    const Scenario s = load_scenario_text(text, "small.yaml", ".");
    const QuantileSpec& q = *s.electrode->phases[0].quantiles;
    const ElectrodeStructure e = build_electrode(s);
    ASSERT_GT(e.particles.size(), 50u) << size;
    EXPECT_NEAR(built_quantile(e.particles, 0.1) / q.x10, 1.0, 0.02) << size;
    EXPECT_NEAR(built_quantile(e.particles, 0.5) / q.x50, 1.0, 0.02) << size;
    EXPECT_NEAR(built_quantile(e.particles, 0.9) / q.x90, 1.0, 0.02) << size;
  }
}

TEST(ElectrodeGeneration, ReportsARisingFractionThatEndsAtOne) {
  std::vector<double> seen;
  BuildProgress progress;
  progress.fraction = [&](double done) { seen.push_back(done); };
  const ElectrodeStructure e = build_electrode(small(), progress);
  EXPECT_FALSE(e.particles.empty());
  ASSERT_GT(seen.size(), 10u);  // the growth reports as it goes, not only at the end
  for (size_t k = 1; k < seen.size(); ++k) EXPECT_GE(seen[k], seen[k - 1]);
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
}

TEST(ElectrodeGeneration, CancelStopsTheBuildDuringTheGrowth) {
  double last = 0.0;
  int polls_after_cancel = 0;
  bool cancel = false;
  BuildProgress progress;
  progress.fraction = [&](double done) {
    last = done;
    cancel = cancel || done > 0.2;
  };
  progress.cancelled = [&] {
    polls_after_cancel += cancel;
    return cancel;
  };
  EXPECT_THROW(build_electrode(small(), progress), BuildCancelled);
  // Stopped at the first step after the request, well before the growth ends.
  EXPECT_EQ(polls_after_cancel, 1);
  EXPECT_LT(last, 0.3);
}

TEST(ElectrodeGeneration, CutoffRemovesParticlesAboveTheThickness) {
  std::string text = kRecipe;
  text.replace(text.find("  growth:"), 0, "  finish: cutoff\n");
  const Scenario s = load_scenario_text(text, "small.yaml", ".");
  const ElectrodeStructure e = build_electrode(s);
  EXPECT_GT(e.removed_by_cutoff, 0);
  for (const ParticleInit& p : e.particles) EXPECT_LT(p.position.z + 0.5 * p.radius, 30 * um);
}

}  // namespace
}  // namespace caldem

namespace caldem {
namespace {

TEST(ElectrodeImport, CropsToTheBoxAndMeasures) {
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream csv(dir + "/measured.csv");
    csv << "x,y,z,diameter,phase\n";
    // A simple cubic lattice of 10 um spheres from (5, 5, 5) with pitch 10 um,
    // shifted by the origin (100, 200, 0) um; one row outside the crop box.
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) csv << 105 + 10 * i << ',' << 205 + 10 * j << ',' << 5 + 10 * k << ",10,nmc\n";
    csv << "500,500,5,10,nmc\n";
  }
  const std::string text = std::string(R"(
caldem: 1
materials:
  nmc: {density: 4.7 g/cm3, youngs_modulus: 10 GPa, poisson_ratio: 0.3}
electrode:
  box: {x: 40 um, y: 40 um}
  thickness: 40 um
  phases:
    - {name: nmc, material: nmc, mass_fraction: 0.9}
    - {name: binder, mass_fraction: 0.1, density: 1.7 g/cm3, implicit: true}
  import: {csv: measured.csv, length_unit: 1 um, origin: [100 um, 200 um, 0 um]}
  bonds: {criterion: gimenez2018, factor: 0.05}
  measure: {monte_carlo_points: 100000, slices: 4, grid_spacing: 0.5 um}
contacts:
  - {between: [nmc, nmc], model: hertz_mindlin}
run: {steps: 1}
)");
  const Scenario s = load_scenario_text(text, dir + "/import.yaml", dir);
  const ElectrodeStructure e = build_electrode(s);
  EXPECT_TRUE(e.imported);
  EXPECT_EQ(e.particles.size(), 64u);
  EXPECT_EQ(e.removed_by_crop, 1);
  EXPECT_NEAR(e.measurements.exact.porosity, 1.0 - std::numbers::pi / 6.0, 1e-9);
  EXPECT_NEAR(e.measurements.thickness_max_top, 40 * um, 1e-12);
  // Touching neighbours (centre distance = radius sum) are within f_b = 0.05:
  // 64 bonds along x and 64 along y (periodic), 48 along z (bounded). Their
  // surface gap is zero, so is their volume: no probability reaches the binder.
  ASSERT_TRUE(e.calibration.has_value());
  EXPECT_FALSE(e.calibration->reached);
  EXPECT_DOUBLE_EQ(e.bond_probability, 1.0);
  EXPECT_EQ(e.bonds.size(), 176u);
}

}  // namespace
}  // namespace caldem

namespace caldem {
namespace {

// Distance of two particles across the nearest periodic image in x and y.
double image_distance(const Vec3& a, const Vec3& b, double box_x, double box_y) {
  Vec3 d = b - a;
  d.x -= box_x * std::round(d.x / box_x);
  d.y -= box_y * std::round(d.y / box_y);
  return norm(d);
}

// A volume element repeated along x (schreiner2023 §5.2) keeps every bond at
// the length it had in the element, also the bonds across its x boundary,
// which now join neighbouring copies.
TEST(ElectrodeRepeat, CopiesAlongXKeepEveryBondLength) {
  std::string text = kRecipe;
  text.replace(text.find("  growth:"), 0, "  repeat_x: 3\n");
  test::replace_once(text, "restitution: 0.25}",
                     "restitution: 0.25, bond: {model: hertzian_bond, normal_stiffness: 1e10 N/m3, "
                     "shear_stiffness: 1e10 N/m3}}");
  Scenario element = load_scenario_text(text, "small.yaml", ".");
  Scenario bed = element;
  element.electrode->repeat_x = 1;
  ASSERT_TRUE(prepare_scenario(element, static_cast<std::ostream*>(nullptr)));
  ASSERT_TRUE(prepare_scenario(bed, static_cast<std::ostream*>(nullptr)));
  const size_t n = element.particles.size(), m = element.bonds.size();
  ASSERT_GT(m, 0u);
  EXPECT_DOUBLE_EQ(bed.box_x, 3 * element.box_x);
  ASSERT_EQ(bed.particles.size(), 3 * n);
  ASSERT_EQ(bed.bonds.size(), 3 * m);
  int crossing = 0;
  for (size_t k = 0; k < 3 * m; ++k) {
    const BondInit& b = bed.bonds[k];
    const BondInit& original = element.bonds[k % m];
    EXPECT_EQ(b.a % n, original.a);
    EXPECT_EQ(b.b % n, original.b);
    const double in_element = image_distance(element.particles[original.a].position,
                                             element.particles[original.b].position, element.box_x, element.box_y);
    EXPECT_NEAR(image_distance(bed.particles[b.a].position, bed.particles[b.b].position, bed.box_x, bed.box_y),
                in_element, 1e-12);
    crossing += b.a / n != b.b / n;
  }
  EXPECT_GT(crossing, 0);  // some bonds cross the element's boundary and join two copies
  EXPECT_NO_THROW(Engine engine(bed));
}

}  // namespace
}  // namespace caldem
