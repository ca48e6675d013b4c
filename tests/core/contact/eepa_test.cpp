// EEPA (contact/eepa.h) against its own equations: plastic overlap, loop
// energy, pull-off, the elastic limit, and a bounce through the engine.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/contact/eepa.h"
#include "core/engine/engine.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

EepaParams params(double n, double lambda_p, double f0 = 0.0, double surface_energy = 0.0, double X = 1.5) {
  EepaInput in;
  in.exponent = n;
  in.plasticity_ratio = lambda_p;
  in.pull_off_force = f0;
  in.surface_energy = surface_energy;
  in.tensile_exponent = X;
  in.restitution = 0.5;
  return derive_eepa(test::grain(), test::grain(), in);
}

constexpr double kR = 2.5e-6;  // R* of two 5 um spheres

struct Loop {
  double plastic_overlap_n = 0.0, work_in = 0.0, work_out = 0.0, min_force = 0.0;
};

// Loads to delta_max and unloads to zero in small steps, integrating f d(delta).
Loop cycle(const EepaParams& p, double delta_max, int steps = 200000) {
  Loop l;
  double dp = 0.0, k_adh = 0.0, prev = 0.0;
  double f_prev = eepa_hysteretic_force(p, kR, 0.0, dp, k_adh);
  for (int k = 1; k <= steps; ++k) {
    const double d = delta_max * k / steps;
    const double f = eepa_hysteretic_force(p, kR, d, dp, k_adh);
    l.work_in += 0.5 * (f + f_prev) * (d - prev);
    prev = d;
    f_prev = f;
  }
  l.plastic_overlap_n = dp;
  for (int k = steps - 1; k >= 0; --k) {
    const double d = delta_max * k / steps;
    const double f = eepa_hysteretic_force(p, kR, d, dp, k_adh);
    l.work_out += 0.5 * (f + f_prev) * (prev - d);
    l.min_force = std::min(l.min_force, f);
    prev = d;
    f_prev = f;
  }
  return l;
}

TEST(Eepa, CycleLeavesThePredictedPlasticOverlap) {
  for (double n : {1.0, 1.5}) {
    const double lambda_p = 0.6, delta_max = 50e-9;
    const Loop l = cycle(params(n, lambda_p), delta_max);
    // On the loading curve delta_p^n = lambda_p delta^n (eqs. 4 and 6).
    EXPECT_NEAR(l.plastic_overlap_n / (lambda_p * std::pow(delta_max, n)), 1.0, 1e-12) << n;
  }
}

TEST(Eepa, LoopEnclosesTheExpectedEnergy) {
  const double n = 1.5, lambda_p = 0.6, delta_max = 50e-9;
  const EepaParams p = params(n, lambda_p);
  const Loop l = cycle(p, delta_max);
  const double k1 = eepa_k1(p, kR), k2 = k1 / (1 - lambda_p);
  const double dp = std::pow(lambda_p, 1 / n) * delta_max;
  const double w_load = k1 * std::pow(delta_max, n + 1) / (n + 1);
  const double w_unload =
      k2 * ((std::pow(delta_max, n + 1) - std::pow(dp, n + 1)) / (n + 1) - std::pow(dp, n) * (delta_max - dp));
  EXPECT_NEAR(l.work_in / w_load, 1.0, 1e-6);
  EXPECT_NEAR(l.work_out / w_unload, 1.0, 1e-4);  // the kink at delta_p costs one interval
  EXPECT_GT(w_load - w_unload, 0.3 * w_load);     // a real hysteresis
}

TEST(Eepa, ZeroPlasticityIsTheElasticLoadingCurve) {
  const EepaParams p = params(1.5, 0.0);
  double dp = 0.0, k_adh = 0.0;
  const double k1 = eepa_k1(p, kR);
  EXPECT_DOUBLE_EQ(eepa_hysteretic_force(p, kR, 40e-9, dp, k_adh), k1 * std::pow(40e-9, 1.5));
  // Unloading retraces it.
  EXPECT_NEAR(eepa_hysteretic_force(p, kR, 20e-9, dp, k_adh), k1 * std::pow(20e-9, 1.5), 1e-18);
  // And it is Hertz: 4/3 E* sqrt(R*) delta^1.5 (ge2022 eq. 5, n > 1).
  EXPECT_NEAR(k1, 4.0 / 3.0 * p.E_star * std::sqrt(kR), 1e-6 * k1);
}

TEST(Eepa, PullOffForceIsReachedOnSeparation) {
  const double dgamma = 0.5, f0 = -1e-7;  // J/m2, N
  const Loop l = cycle(params(1.5, 0.8, f0, dgamma, 1.5), 60e-9);
  const double f_min = f0 - 1.5 * std::numbers::pi * dgamma * kR;
  EXPECT_NEAR(l.min_force / f_min, 1.0, 1e-3);
}

TEST(Eepa, PlasticBounceLosesMoreThanItsDashpot) {
  // A sphere dropped on a wall: with lambda_p > 0 the rebound is slower than
  // the viscous restitution alone gives, and the wall keeps a plastic dent history.
  auto rebound = [](double lambda_p) {
    Scenario s = test::bare(0.9, 0.0);
    s.contacts[0].model = "eepa";
    s.contacts[0].params = {{"restitution", 0.9},  {"friction", 0.0},          {"rolling_friction", 0.0},
                            {"exponent", 1.5},     {"plasticity_ratio", lambda_p}, {"pull_off_force", 0.0},
                            {"surface_energy", 0}, {"tensile_exponent", 1.5},  {"tangential_stiffness_multiplier", 1.0},
                            {"adhesive_stiffness", 0.0}};
    s.walls = {test::floor_wall()};
    s.particles = {test::sphere({200e-6, 200e-6, 5.01e-6}, 5e-6, {0, 0, -0.5})};
    Engine engine(s);
    for (int k = 0; k < 20000; ++k) engine.step();
    return engine.state().particles.velocity[0].z / 0.5;
  };
  const double elastic = rebound(0.0), plastic = rebound(0.5);
  EXPECT_GT(elastic, 0.85);
  EXPECT_LT(plastic, 0.9 * elastic);
  EXPECT_GT(plastic, 0.0);
}

}  // namespace
}  // namespace caldem
