// Particle size distributions of a phase: a log-normal volume distribution
// fitted to x10,3 / x50,3 / x90,3 and cut into classes (gimenez2018 §3.2 uses
// five representative sizes), and conversions of measured classes.
#pragma once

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

// Cuts the q3 distribution into n classes of equal volume fraction. Each class's
// diameter preserves its particle number: d_c^-3 = E[d^-3 | class], so the
// counts computed from the classes match the continuous distribution.
std::vector<SizeClass> discretise(const LogNormal& dist, int n);

// Measured classes given by number fractions, converted to volume fractions.
std::vector<SizeClass> classes_from_number_fractions(const std::vector<double>& diameters,
                                                     const std::vector<double>& number_fractions);

}  // namespace caldem
