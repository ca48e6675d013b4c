// Numbers read off process curves, each cited.
#pragma once

#include <vector>

#include "core/engine/engine.h"

namespace caldem {

// Work quantities of a load-unload indentation curve, gimenez2018 eqs. 1-3:
//   W_tot = integral of F_load over 0..h_max, W_el = integral of F_unload
//   over h_f..h_max, W_pl = W_tot - W_el; h_f is where the unloading force
//   first returns to zero.
struct IndentationWork {
  double f_max = 0.0, h_max = 0.0, h_f = 0.0;
  double w_tot = 0.0, w_el = 0.0, w_pl = 0.0;
  double el_ratio = 0.0, pl_ratio = 0.0;  // W_el / W_tot, W_pl / W_tot
};
IndentationWork indentation_work(const std::vector<double>& depth, const std::vector<double>& force);

// Kawakita equation C = a P / (b + P), eepa-bond-kawakita-compaction eq. 3,
// C the compression as a fraction of the initial height. Linear fit of
// P / C = P / a + b / a, refined by Gauss-Newton on C itself; R^2 on C.
struct KawakitaFit {
  double a = 0.0, b = 0.0, r_squared = 0.0;
  bool ok = false;
};
KawakitaFit fit_kawakita(const std::vector<double>& pressure, const std::vector<double>& compression);

// Inertial number of the bed under a tool, I = gamma_dot d sqrt(rho / P)
// (GDR MiDi 2004; da Cruz et al. 2005), gamma_dot = tool speed / bed height,
// d the mean diameter, rho the mean particle density, P the tool pressure.
// Quasi-static below about 1e-3.
double inertial_number(double tool_speed, double bed_height, double mean_diameter, double density, double pressure);

// Solid volume of the particles, pair overlaps counted once: sphere volumes
// minus the lens of each touching pair (two spherical caps, gimenez2018
// eqs. 15-16). Triple overlaps, small at DEM overlaps, are neglected.
double solid_volume(const Engine& engine);

// Height of the bed: the highest particle top, max(z + r).
double bed_top(const Engine& engine);

}  // namespace caldem
