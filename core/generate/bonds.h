// Binder bonds between particles, as a plain list (bond mechanics are the
// contact models' business). Two criteria:
//  - gimenez2018 eqs. 6-7: a bond where L_ij < (r_i + r_j)(1 + f_b), of radius
//    r_b = r_i r_j / (r_i + r_j);
//  - ge2022 eqs. 27-28: a bond where ||P_A - P_B|| <= zeta_b (R_A + R_B), of
//    radius R_b = lambda_b min(R_A, R_B).
// Bond volume is pi r_b^2 L (gimenez2018 §3.1) with L the surface gap (or, as
// an option, the centre distance), and the factor (f_b or zeta_b) or the bond
// probability can be calibrated so the total equals the binder volume.
#pragma once

#include <cstdint>
#include <vector>

#include "core/analysis/sphere_pairs.h"
#include "core/generate/recipe.h"

namespace caldem {

struct Bond {
  uint32_t a = 0, b = 0;     // particle indices of both ends
  double radius = 0.0;       // m
  double rest_length = 0.0;  // centre distance when made, m
  double volume = 0.0;       // pi r_b^2 L, with L as the recipe says (BondRecipe), m3
};

// Distance ratio L / (r_a + r_b) below which the criterion bonds, for a factor.
double bond_distance_ratio(BondCriterion criterion, double factor);

// The recipe's radius rule: the one it names, or its criterion's.
BondRadius bond_radius_rule(const BondRecipe& recipe);
double bond_radius(const BondRecipe& recipe, double r_a, double r_b);

// A pair's fixed random number in [0, 1), from its ends and the seed, so the
// bonds kept at a probability p < 1 are the same on every machine and a
// larger p keeps a superset.
double pair_lottery(uint32_t a, uint32_t b, uint64_t seed);

// Bonds among the candidate pairs (close_pairs with a ratio at least
// bond_distance_ratio of the factor) that meet the criterion and whose
// lottery number is below the probability.
std::vector<Bond> make_bonds(const std::vector<ParticleInit>& spheres, const std::vector<SpherePair>& candidates,
                             const BondRecipe& recipe, double factor, double probability = 1.0, uint64_t seed = 0);

double total_bond_volume(const std::vector<Bond>& bonds);

// Factor range searched by the calibration: f_b in [0, 1] (gimenez2018 §3.1),
// zeta_b in [1, 2].
double min_bond_factor(BondCriterion criterion);
double max_bond_factor(BondCriterion criterion);

struct BondCalibration {
  bool of_probability = false;  // calibrated the probability at a given factor
  double factor = 0.0;
  double probability = 1.0;
  double volume = 0.0;         // bond volume reached, m3
  double target_volume = 0.0;  // m3
  int iterations = 0;
  bool reached = false;  // |volume / target - 1| <= tolerance
};

// Bisection on the factor: the bond volume is a non-decreasing step function of
// it, so the search closes on the step that crosses the target and takes the
// nearer side of it.
BondCalibration calibrate_bond_factor(const std::vector<ParticleInit>& spheres,
                                      const std::vector<SpherePair>& candidates, const BondRecipe& recipe,
                                      double target_volume, double tolerance = 0.01, uint64_t seed = 0);

// The same bisection on the probability in [0, 1] at a given factor.
BondCalibration calibrate_bond_probability(const std::vector<ParticleInit>& spheres,
                                           const std::vector<SpherePair>& candidates, const BondRecipe& recipe,
                                           double factor, double target_volume, double tolerance = 0.01,
                                           uint64_t seed = 0);

struct BondStatistics {
  int64_t bonds = 0;
  double bonds_per_particle = 0.0;  // 2 x bonds / particles
  int64_t unbonded = 0;             // particles without a bond
};

BondStatistics bond_statistics(const std::vector<Bond>& bonds, size_t particles);

}  // namespace caldem
