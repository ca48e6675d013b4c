// Particle size distributions of a phase: a volume-weighted (q3) distribution
// through x10,3 / x50,3 / x90,3 cut into classes (gimenez2018 §3.2 uses five
// representative sizes), and conversions of measured classes.
#pragma once

#include <string>
#include <vector>

#include "core/generate/recipe.h"

namespace caldem {

// ln d ~ N(mu, sigma^2) for the volume-weighted (q3) distribution.
struct LogNormal {
  double mu = 0.0, sigma = 0.0;
  double quantile(double p) const;  // diameter below which a volume fraction p lies
};

// Least-squares fit of mu and sigma to the three quantiles in log space
// (exact when ln x50 - ln x10 = ln x90 - ln x50).
LogNormal fit_log_normal(double x10, double x50, double x90);

// A two-piece log-normal q3 distribution: ln d = mu + s z, z ~ N(0, 1), with
// s = sigma_low below the median and sigma_high above it. Through any three
// quantiles x10 < x50 < x90 it passes exactly (mu = ln x50, sigma_low =
// ln(x50 / x10) / z90, sigma_high = ln(x90 / x50) / z90); when the quantiles
// are symmetric in ln d it is the log-normal.
struct SplitLogNormal {
  double mu = 0.0, sigma_low = 0.0, sigma_high = 0.0;
  double quantile(double p) const;
  // E[d^-3 ; q3 fraction in (p_a, p_b)]: the particle number per volume of a slice, times its volume share.
  double mean_inverse_cube(double p_a, double p_b) const;
};

SplitLogNormal through_quantiles(double x10, double x50, double x90);
inline SplitLogNormal as_split(const LogNormal& d) { return {d.mu, d.sigma, d.sigma}; }

// Cuts the q3 distribution into n classes of equal volume fraction. The class
// diameter (QuantileSpec::ClassDiameter):
// - volume_median: the class's volume median, the quantile (c + 1/2) / n; with
//   five classes these are x10, x30, x50, x70 and x90, so the classes keep the
//   recipe's x10 / x50 / x90;
// - number_preserving: d_c^-3 = E[d^-3 | class], so the classes' particle
//   number per volume is the continuous distribution's (its small classes'
//   diameters lie below their medians: the volume-weighted x10 comes out low).
std::vector<SizeClass> discretise(const SplitLogNormal& dist, int n, QuantileSpec::ClassDiameter rule);
// The log-normal with number-preserving classes.
std::vector<SizeClass> discretise(const LogNormal& dist, int n);

// Volume-weighted quantile of a set of classes (diameter, volume share): the
// smallest class diameter at which the cumulative volume share reaches p, as
// for the spheres of a built structure.
double class_volume_quantile(const std::vector<SizeClass>& classes, double p);

// Measured classes given by number fractions, converted to volume fractions.
std::vector<SizeClass> classes_from_number_fractions(const std::vector<double>& diameters,
                                                     const std::vector<double>& number_fractions);

// The largest relative misfit of the classes' volume-weighted x10, x50 and x90
// to the quantiles they were made from.
double quantile_misfit(const std::vector<SizeClass>& classes, const QuantileSpec& q);

// A warning for every phase whose classes miss a given quantile by more than
// `tolerance` (2 %), with the misfit and the key that keeps them.
std::vector<std::string> size_fit_warnings(const ElectrodeRecipe& recipe, double tolerance = 0.02);

}  // namespace caldem
