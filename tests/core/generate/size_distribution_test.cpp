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
