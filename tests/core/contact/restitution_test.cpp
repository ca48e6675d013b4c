#include <gtest/gtest.h>

#include <cmath>

#include "core/contact/restitution.h"

namespace caldem {
namespace {

TEST(HertzDamping, PrefactorInvertsTheRestitution) {
  for (double e : {0.1, 0.25, 0.5, 0.75, 0.9, 0.99}) {
    const double eta = hertz_damping_prefactor(e);
    EXPECT_NEAR(hertz_restitution_for_prefactor(eta), e, 1e-6) << e;
  }
}

TEST(HertzDamping, NoDampingForElasticContacts) {
  EXPECT_EQ(hertz_damping_prefactor(1.0), 0.0);
  EXPECT_NEAR(hertz_restitution_for_prefactor(0.0), 1.0, 1e-6);
}

TEST(HertzDamping, EdemClosedFormReboundsTooHigh) {
  // Why caldem solves for eta: EDEM's closed form 2 sqrt(5/6) zeta damps less
  // than needed, so its rebound exceeds the set restitution, most at low e.
  for (double e : {0.25, 0.5}) {
    const double edem = 2.0 * std::sqrt(5.0 / 6.0) * linear_damping_ratio(e);
    EXPECT_GT(hertz_restitution_for_prefactor(edem), e + 0.02) << e;
  }
}

TEST(LinearDamping, Ge2022Eq8Form) {
  // beta = sqrt(4 m k / (1 + (pi/ln e)^2)) equals 2 zeta sqrt(m k).
  const double e = 0.5, m = 2.0, k = 3.0;
  const double beta = std::sqrt(4.0 * m * k / (1.0 + std::pow(M_PI / std::log(e), 2)));
  EXPECT_NEAR(2.0 * linear_damping_ratio(e) * std::sqrt(m * k), beta, 1e-12);
}

}  // namespace
}  // namespace caldem
