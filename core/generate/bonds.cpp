#include "core/generate/bonds.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace caldem {

double bond_distance_ratio(BondCriterion criterion, double factor) {
  return criterion == BondCriterion::gimenez2018 ? 1.0 + factor : factor;
}

BondRadius bond_radius_rule(const BondRecipe& recipe) {
  return recipe.radius.value_or(recipe.criterion == BondCriterion::gimenez2018 ? BondRadius::reduced
                                                                               : BondRadius::lambda_min);
}

double bond_radius(const BondRecipe& recipe, double r_a, double r_b) {
  // gimenez2018 eq. 7 (printed with a typo, r_i + r_i, in the denominator) / ge2022 eq. 28.
  if (bond_radius_rule(recipe) == BondRadius::reduced) return r_a * r_b / (r_a + r_b);
  return recipe.radius_multiplier * std::min(r_a, r_b);
}

double pair_lottery(uint32_t a, uint32_t b, uint64_t seed) {
  // splitmix64 of the pair key: a fixed, well-mixed number per pair.
  uint64_t z = seed + ((static_cast<uint64_t>(a) << 32) | b) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

std::vector<Bond> make_bonds(const std::vector<ParticleInit>& spheres, const std::vector<SpherePair>& candidates,
                             const BondRecipe& recipe, double factor, double probability, uint64_t seed) {
  const double ratio = bond_distance_ratio(recipe.criterion, factor);
  const bool strict = recipe.criterion == BondCriterion::gimenez2018;  // eq. 6 is "<", eq. 27 is "<="
  std::vector<Bond> out;
  for (const SpherePair& p : candidates) {
    const double r_a = spheres[p.a].radius, r_b = spheres[p.b].radius;
    const double limit = ratio * (r_a + r_b);
    if (!(strict ? p.distance < limit : p.distance <= limit)) continue;
    if (probability < 1.0 && pair_lottery(p.a, p.b, seed) >= probability) continue;
    const double r_bond = bond_radius(recipe, r_a, r_b);
    const double length = recipe.volume_from_centre_distance ? p.distance : std::max(0.0, p.distance - r_a - r_b);
    out.push_back({p.a, p.b, r_bond, p.distance, std::numbers::pi * r_bond * r_bond * length});
  }
  return out;
}

double total_bond_volume(const std::vector<Bond>& bonds) {
  double v = 0.0;
  for (const Bond& b : bonds) v += b.volume;
  return v;
}

double min_bond_factor(BondCriterion criterion) { return criterion == BondCriterion::gimenez2018 ? 0.0 : 1.0; }
double max_bond_factor(BondCriterion criterion) { return criterion == BondCriterion::gimenez2018 ? 1.0 : 2.0; }

namespace {

// Bisection of a non-decreasing step function volume(x) on [lo, hi] for the
// target, taking the nearer side of the crossing step.
template <class Volume>
void bisect(Volume&& volume_at, double lo, double hi, double target, BondCalibration& c, double& x) {
  double v_lo = volume_at(lo), v_hi = volume_at(hi);
  if (v_hi < target) {
    lo = hi;
    v_lo = v_hi;
  } else if (v_lo < target) {
    for (c.iterations = 0; c.iterations < 60 && hi - lo > 1e-12; ++c.iterations) {
      const double mid = 0.5 * (lo + hi);
      const double v = volume_at(mid);
      (v < target ? lo : hi) = mid;
      (v < target ? v_lo : v_hi) = v;
    }
  } else {
    hi = lo;
    v_hi = v_lo;
  }
  const bool take_hi = std::abs(v_hi - target) <= std::abs(v_lo - target);
  x = take_hi ? hi : lo;
  c.volume = take_hi ? v_hi : v_lo;
}

}  // namespace

BondCalibration calibrate_bond_factor(const std::vector<ParticleInit>& spheres,
                                      const std::vector<SpherePair>& candidates, const BondRecipe& recipe,
                                      double target_volume, double tolerance, uint64_t seed) {
  BondCalibration c;
  c.target_volume = target_volume;
  c.probability = recipe.probability.value_or(1.0);
  auto volume_at = [&](double f) {
    return total_bond_volume(make_bonds(spheres, candidates, recipe, f, c.probability, seed));
  };
  bisect(volume_at, min_bond_factor(recipe.criterion), max_bond_factor(recipe.criterion), target_volume, c, c.factor);
  c.reached = target_volume > 0.0 && std::abs(c.volume / target_volume - 1.0) <= tolerance;
  return c;
}

BondCalibration calibrate_bond_probability(const std::vector<ParticleInit>& spheres,
                                           const std::vector<SpherePair>& candidates, const BondRecipe& recipe,
                                           double factor, double target_volume, double tolerance, uint64_t seed) {
  BondCalibration c;
  c.of_probability = true;
  c.target_volume = target_volume;
  c.factor = factor;
  auto volume_at = [&](double p) {
    return total_bond_volume(make_bonds(spheres, candidates, recipe, factor, p, seed));
  };
  bisect(volume_at, 0.0, 1.0, target_volume, c, c.probability);
  c.reached = target_volume > 0.0 && std::abs(c.volume / target_volume - 1.0) <= tolerance;
  return c;
}

BondStatistics bond_statistics(const std::vector<Bond>& bonds, size_t particles) {
  BondStatistics s;
  s.bonds = static_cast<int64_t>(bonds.size());
  std::vector<uint8_t> bonded(particles, 0);
  for (const Bond& b : bonds) bonded[b.a] = bonded[b.b] = 1;
  for (uint8_t x : bonded) s.unbonded += x == 0;
  s.bonds_per_particle = particles ? 2.0 * s.bonds / static_cast<double>(particles) : 0.0;
  return s;
}

}  // namespace caldem
