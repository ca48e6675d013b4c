// Fits over a series of states.
#pragma once

#include <vector>

#include "core/process/analysis.h"

namespace caldem {

// Bruggeman-type tortuosity tau = a eps^b, ge2022 §3.3 (Bruggeman: a = 1,
// b = -0.5; ge2022 fig. 13c: tau = 1.02 eps^-0.53 for sphere packings), by
// linear least squares of ln tau = ln a + b ln eps; R^2 on ln tau.
struct BruggemanFit {
  double a = 0.0, b = 0.0, r_squared = 0.0;
  int points = 0;
  bool ok = false;
};
BruggemanFit fit_bruggeman(const std::vector<double>& porosity, const std::vector<double>& tortuosity);

// Kawakita, eepa-bond-kawakita-compaction eq. 3: process/analysis.h fit_kawakita.

}  // namespace caldem
