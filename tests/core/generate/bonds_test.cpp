#include "core/generate/bonds.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/generate/random_insertion.h"

namespace caldem {
namespace {

constexpr double um = 1e-6;

ParticleInit ball(double x, double y, double z, double r) {
  ParticleInit p;
  p.position = {x, y, z};
  p.radius = r;
  return p;
}

// Unit spheres: B at a distance ratio 1.1 from A, C at 1.3 from A, D at 1.1
// from B (2.2 from A), E far from all.
std::vector<ParticleInit> cluster() {
  return {ball(10 * um, 10 * um, 20 * um, 1 * um), ball(12.2 * um, 10 * um, 20 * um, 1 * um),
          ball(10 * um, 12.6 * um, 20 * um, 1 * um), ball(14.4 * um, 10 * um, 20 * um, 1 * um),
          ball(60 * um, 60 * um, 60 * um, 2 * um)};
}

TEST(Bonds, GimenezCriterionMakesExactlyTheExpectedBonds) {
  const std::vector<ParticleInit> s = cluster();
  BondRecipe recipe;
  recipe.criterion = BondCriterion::gimenez2018;
  const auto candidates = close_pairs(s, 100 * um, 100 * um, 2.0);
  const std::vector<Bond> bonds = make_bonds(s, candidates, recipe, 0.24);  // L < 2.48 um
  ASSERT_EQ(bonds.size(), 2u);
  EXPECT_EQ(bonds[0].a, 0u);
  EXPECT_EQ(bonds[0].b, 1u);
  EXPECT_EQ(bonds[1].a, 1u);
  EXPECT_EQ(bonds[1].b, 3u);
  EXPECT_NEAR(bonds[0].radius, 0.5 * um, 1e-18);  // eq. 7: r r / 2 r
  EXPECT_NEAR(bonds[0].rest_length, 2.2 * um, 1e-15);
  // Volume over the surface gap of 0.2 um: pi (0.5 um)^2 0.2 um.
  EXPECT_NEAR(bonds[0].volume, std::numbers::pi * 0.25 * 0.2 * 1e-18, 1e-27);
  EXPECT_EQ(make_bonds(s, candidates, recipe, 0.31).size(), 3u);  // C joins at ratio 1.3
  EXPECT_TRUE(make_bonds(s, candidates, recipe, 0.0).empty());    // f_b = 0: no bonds without overlap
}

TEST(Bonds, GeCriterionUsesTheSmallerRadius) {
  const std::vector<ParticleInit> s = {ball(10 * um, 10 * um, 20 * um, 1 * um),
                                       ball(13.5 * um, 10 * um, 20 * um, 2 * um)};
  BondRecipe recipe;
  recipe.criterion = BondCriterion::ge2022;
  recipe.radius_multiplier = 0.5;
  const auto candidates = close_pairs(s, 100 * um, 100 * um, 2.0);
  EXPECT_TRUE(make_bonds(s, candidates, recipe, 1.1).empty());             // 3.5 um > 1.1 x 3 um
  const std::vector<Bond> bonds = make_bonds(s, candidates, recipe, 1.2);  // 3.5 um <= 3.6 um
  ASSERT_EQ(bonds.size(), 1u);
  EXPECT_NEAR(bonds[0].radius, 0.5 * um, 1e-18);  // eq. 28: 0.5 x min(1, 2) um
}

TEST(Bonds, TheRadiusRuleIsNamedApartFromTheCriterion) {
  // r = 1 and 2 um at 3.2 um: eq. 6 bonds them for f_b > 0.0667.
  const std::vector<ParticleInit> s = {ball(10 * um, 10 * um, 20 * um, 1 * um),
                                       ball(13.2 * um, 10 * um, 20 * um, 2 * um)};
  const auto candidates = close_pairs(s, 100 * um, 100 * um, 2.0);
  BondRecipe recipe;  // gimenez2018
  EXPECT_EQ(bond_radius_rule(recipe), BondRadius::reduced);
  EXPECT_NEAR(make_bonds(s, candidates, recipe, 0.1).at(0).radius, 2.0 / 3.0 * um, 1e-18);  // 1 x 2 / 3
  recipe.radius = BondRadius::lambda_min;
  recipe.radius_multiplier = 1.0;  // bond_gran's lambda = 1
  const std::vector<Bond> b = make_bonds(s, candidates, recipe, 0.1);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b[0].radius, 1.0 * um, 1e-18);
  // The volume goes with the radius: pi (1 um)^2 over the 0.2 um gap.
  EXPECT_NEAR(b[0].volume, std::numbers::pi * 0.2 * 1e-18, 1e-27);
  BondRecipe ge;
  ge.criterion = BondCriterion::ge2022;
  EXPECT_EQ(bond_radius_rule(ge), BondRadius::lambda_min);
  ge.radius = BondRadius::reduced;
  EXPECT_NEAR(make_bonds(s, candidates, ge, 1.1).at(0).radius, 2.0 / 3.0 * um, 1e-18);
}

TEST(Bonds, BondsAcrossThePeriodicEdge) {
  const std::vector<ParticleInit> s = {ball(0.5 * um, 50 * um, 20 * um, 1 * um),
                                       ball(98.4 * um, 50 * um, 20 * um, 1 * um)};
  BondRecipe recipe;
  const std::vector<Bond> bonds = make_bonds(s, close_pairs(s, 100 * um, 100 * um, 2.0), recipe, 0.1);
  ASSERT_EQ(bonds.size(), 1u);
  EXPECT_NEAR(bonds[0].rest_length, 2.1 * um, 1e-12);
}

TEST(Bonds, CalibrationHitsTheBinderVolumeWithinOnePercent) {
  InsertionSpec spec;
  spec.count = 700;
  spec.diameters = {6 * um, 8 * um, 10 * um};
  spec.number_fractions = {0.4, 0.4, 0.2};
  spec.z_max = 60 * um;
  spec.material = 0;
  const std::vector<ParticleInit> s = insert_randomly(spec, 100 * um, 100 * um, 42);
  for (BondCriterion criterion : {BondCriterion::gimenez2018, BondCriterion::ge2022}) {
    BondRecipe recipe;
    recipe.criterion = criterion;
    const auto candidates =
        close_pairs(s, 100 * um, 100 * um, bond_distance_ratio(criterion, max_bond_factor(criterion)));
    const double full = total_bond_volume(make_bonds(s, candidates, recipe, max_bond_factor(criterion)));
    const double target = 0.3 * full;
    const BondCalibration c = calibrate_bond_factor(s, candidates, recipe, target);
    EXPECT_TRUE(c.reached);
    EXPECT_NEAR(c.volume / target, 1.0, 0.01);
    EXPECT_NEAR(total_bond_volume(make_bonds(s, candidates, recipe, c.factor)), c.volume, 1e-30);
  }
}

TEST(Bonds, ProbabilityKeepsASubsetAndIsCalibrated) {
  InsertionSpec spec;
  spec.count = 700;
  spec.diameters = {6 * um, 8 * um, 10 * um};
  spec.number_fractions = {0.4, 0.4, 0.2};
  spec.z_max = 60 * um;
  const std::vector<ParticleInit> s = insert_randomly(spec, 100 * um, 100 * um, 43);
  BondRecipe recipe;
  const auto candidates = close_pairs(s, 100 * um, 100 * um, 1.5);
  const std::vector<Bond> all = make_bonds(s, candidates, recipe, 0.4, 1.0, 9);
  const std::vector<Bond> some = make_bonds(s, candidates, recipe, 0.4, 0.5, 9);
  EXPECT_LT(some.size(), all.size());
  EXPECT_GT(some.size(), 0u);
  EXPECT_EQ(some.size(), make_bonds(s, candidates, recipe, 0.4, 0.5, 9).size());
  const double target = 0.25 * total_bond_volume(all);
  const BondCalibration c = calibrate_bond_probability(s, candidates, recipe, 0.4, target, 0.01, 9);
  EXPECT_TRUE(c.reached);
  EXPECT_NEAR(c.volume / target, 1.0, 0.01);
}

TEST(Bonds, StatisticsCountUnbondedParticles) {
  const std::vector<Bond> bonds = {{0, 1, 1e-6, 2e-6, 0.0}, {1, 2, 1e-6, 2e-6, 0.0}};
  const BondStatistics s = bond_statistics(bonds, 5);
  EXPECT_EQ(s.bonds, 2);
  EXPECT_DOUBLE_EQ(s.bonds_per_particle, 0.8);
  EXPECT_EQ(s.unbonded, 2);
}

}  // namespace
}  // namespace caldem
