#include "core/generate/size_distribution.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/generate/particle_counts.h"

namespace caldem {
namespace {

constexpr double um = 1e-6;

TEST(LogNormalFit, ReproducesGimenezC1QuantilesWithinOnePercent) {
  // gimenez2018 table 1, anode C1: x10,3 = 4.03, x50,3 = 5.99, x90,3 = 8.94 um.
  // Three quantiles over-determine two parameters; they are nearly consistent.
  const LogNormal d = fit_log_normal(4.03 * um, 5.99 * um, 8.94 * um);
  EXPECT_NEAR(d.quantile(0.1) / (4.03 * um), 1.0, 0.01);
  EXPECT_NEAR(d.quantile(0.5) / (5.99 * um), 1.0, 0.01);
  EXPECT_NEAR(d.quantile(0.9) / (8.94 * um), 1.0, 0.01);
}

TEST(LogNormalFit, ConsistentQuantilesAreExact) {
  const double x50 = 10 * um, ratio = 1.7;
  const LogNormal d = fit_log_normal(x50 / ratio, x50, x50 * ratio);
  EXPECT_NEAR(d.quantile(0.1), x50 / ratio, 1e-12 * x50);
  EXPECT_NEAR(d.quantile(0.5), x50, 1e-12 * x50);
  EXPECT_NEAR(d.quantile(0.9), x50 * ratio, 1e-12 * x50);
}

TEST(LogNormalFit, ClassesPreserveTheParticleNumber) {
  // Number per volume of the continuous q3 distribution: E[d^-3] = exp(-3 mu + 9 sigma^2 / 2).
  const LogNormal d = fit_log_normal(10.34 * um, 17.45 * um, 30.89 * um);  // gimenez2018 V1
  const std::vector<SizeClass> classes = discretise(d, 5);
  ASSERT_EQ(classes.size(), 5u);
  double sum = 0.0, fractions = 0.0;
  for (size_t k = 0; k < classes.size(); ++k) {
    if (k > 0) {
      EXPECT_GT(classes[k].diameter, classes[k - 1].diameter);
    }
    sum += classes[k].volume_fraction / std::pow(classes[k].diameter, 3);
    fractions += classes[k].volume_fraction;
  }
  EXPECT_NEAR(fractions, 1.0, 1e-12);
  const double expected = std::exp(-3.0 * d.mu + 4.5 * d.sigma * d.sigma);
  EXPECT_NEAR(sum / expected, 1.0, 1e-9);
  // The middle class sits at the median.
  EXPECT_NEAR(classes[2].diameter / d.quantile(0.5), 1.0, 0.05);
}

// A recipe that no log-normal passes through: ln(7/3) = 0.85, ln(14/7) = 0.69.
// The least-squares log-normal misses x50 by 5 %; the two-piece one is exact.
TEST(SplitLogNormal, PassesThroughThreeQuantilesNoLogNormalFits) {
  const LogNormal ls = fit_log_normal(3 * um, 7 * um, 14 * um);
  EXPECT_GT(std::abs(ls.quantile(0.5) / (7 * um) - 1.0), 0.04);
  const SplitLogNormal d = through_quantiles(3 * um, 7 * um, 14 * um);
  EXPECT_NEAR(d.quantile(0.1) / (3 * um), 1.0, 1e-9);
  EXPECT_NEAR(d.quantile(0.5) / (7 * um), 1.0, 1e-9);
  EXPECT_NEAR(d.quantile(0.9) / (14 * um), 1.0, 1e-9);
  EXPECT_LT(d.quantile(0.3), d.quantile(0.5));
  EXPECT_GT(d.quantile(0.7), d.quantile(0.5));
}

TEST(SplitLogNormal, IsTheLogNormalWhenTheQuantilesAreSymmetric) {
  const double x50 = 10 * um, ratio = 1.7;
  const LogNormal l = fit_log_normal(x50 / ratio, x50, x50 * ratio);
  const SplitLogNormal d = through_quantiles(x50 / ratio, x50, x50 * ratio);
  for (double p : {0.05, 0.3, 0.5, 0.77, 0.95}) EXPECT_NEAR(d.quantile(p) / l.quantile(p), 1.0, 1e-9);
  EXPECT_NEAR(d.mean_inverse_cube(0.0, 1.0) / std::exp(-3.0 * l.mu + 4.5 * l.sigma * l.sigma), 1.0, 1e-9);
}

// Five equal-volume classes at their volume medians sit on x10, x30, x50, x70,
// x90: the classes' own volume-weighted x10 / x50 / x90 are the recipe's.
TEST(SizeClasses, VolumeMedianClassesKeepTheRecipesQuantiles) {
  for (const QuantileSpec& q : {QuantileSpec{3 * um, 7 * um, 14 * um}, QuantileSpec{4.03 * um, 5.99 * um, 8.94 * um},
                                QuantileSpec{10.34 * um, 17.45 * um, 30.89 * um}}) {
    const std::vector<SizeClass> c =
        discretise(through_quantiles(q.x10, q.x50, q.x90), 5, QuantileSpec::ClassDiameter::volume_median);
    EXPECT_NEAR(class_volume_quantile(c, 0.1) / q.x10, 1.0, 1e-9);
    EXPECT_NEAR(class_volume_quantile(c, 0.5) / q.x50, 1.0, 1e-9);
    EXPECT_NEAR(class_volume_quantile(c, 0.9) / q.x90, 1.0, 1e-9);
    EXPECT_LT(quantile_misfit(c, q), 1e-9);
  }
}

// The number-preserving rule keeps the particle number per volume of the
// continuous distribution (also for the two-piece one) but its small class
// lies below x10: for 3 / 7 / 14 um by about a fifth (issue 38 item 8).
TEST(SizeClasses, NumberPreservingClassesKeepTheNumberAndMissX10) {
  const SplitLogNormal d = through_quantiles(3 * um, 7 * um, 14 * um);
  const std::vector<SizeClass> c = discretise(d, 5, QuantileSpec::ClassDiameter::number_preserving);
  double number = 0.0;
  for (const SizeClass& k : c) number += k.volume_fraction / std::pow(k.diameter, 3);
  EXPECT_NEAR(number / d.mean_inverse_cube(0.0, 1.0), 1.0, 1e-9);
  const double x10 = class_volume_quantile(c, 0.1);
  EXPECT_LT(x10 / (3 * um), 0.85);
  EXPECT_GT(x10 / (3 * um), 0.7);
}

ElectrodeRecipe recipe_of(const QuantileSpec& q) {
  ElectrodeRecipe r;
  PhaseRecipe p;
  p.name = "graphite";
  p.quantiles = q;
  p.classes = classes_of(q);
  r.phases = {p};
  return r;
}

TEST(SizeFit, WarnsWhenTheClassesMissAQuantileByMoreThanTwoPercent) {
  QuantileSpec q{3 * um, 7 * um, 14 * um};
  EXPECT_TRUE(size_fit_warnings(recipe_of(q)).empty());
  q.class_diameter = QuantileSpec::ClassDiameter::number_preserving;
  const std::vector<std::string> w = size_fit_warnings(recipe_of(q));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("phase graphite"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("class_diameter: number_preserving"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("misfit of"), std::string::npos) << w[0];
  // Ten volume-median classes put x10 on a class boundary: the 5 % median is what the spheres show.
  q.class_diameter = QuantileSpec::ClassDiameter::volume_median;
  q.classes = 10;
  EXPECT_EQ(size_fit_warnings(recipe_of(q)).size(), 1u);
  // A nearly log-normal recipe with number-preserving classes: gimenez2018 C1 misses x10 by more than 2 % too.
  QuantileSpec c1{4.03 * um, 5.99 * um, 8.94 * um, 5, QuantileSpec::ClassDiameter::number_preserving};
  EXPECT_EQ(size_fit_warnings(recipe_of(c1)).size(), 1u);
}

TEST(ParticleCounts, FillTheSolidVolumeToHalfASmallestParticle) {
  ElectrodeRecipe r;
  r.box_x = r.box_y = 150 * um;
  r.thickness = 76.5 * um;
  r.porosity = 0.45;
  PhaseRecipe am;
  am.name = "graphite";
  am.mass_fraction = 1.0;
  am.classes = discretise(fit_log_normal(4.03 * um, 5.99 * um, 8.94 * um), 5);
  r.phases = {am};
  const std::vector<Material> materials = {{"mcmb", 2200.0, 0.45e9, 0.3}};
  const CountPlan plan = plan_counts(r, materials, r.thickness);
  const double target = 150 * um * 150 * um * 76.5 * um * 0.55;
  EXPECT_NEAR(plan.particle_volume, target, 1e-9 * target);
  EXPECT_LE(std::abs(plan.counted_volume() - target), 0.5 * sphere_volume(plan.classes[0].diameter) + 1e-30);
  EXPECT_GT(plan.total(), 0);
}

TEST(ParticleCounts, NumberFractionsBecomeVolumeFractions) {
  const std::vector<SizeClass> c = classes_from_number_fractions({1 * um, 2 * um}, {0.5, 0.5});
  EXPECT_NEAR(c[0].volume_fraction, 1.0 / 9.0, 1e-12);
  EXPECT_NEAR(c[1].volume_fraction, 8.0 / 9.0, 1e-12);
}

}  // namespace
}  // namespace caldem
