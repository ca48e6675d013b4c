// The calender nip as a periodic element of the web sees it (issue 32): the
// element travels with the web at speed v through the gap of a roll of radius
// R, so at time t it is at x(t) = x_start + v t from the roll axis (x < 0
// before the narrowest gap), and the roll's surface above it is at
//   h(x) = gap + R - sqrt(R^2 - x^2) = gap + x^2 / (R + sqrt(R^2 - x^2)),
// the second form free of the cancellation of R - sqrt(...) for x << R.
// Over an element of length l the surface is taken flat at h(x) of the
// element's centre: it differs from the circle by its slope x / R (at most
// sqrt(2 (h0 - gap) / R) at entry) and by its sagitta l^2 / (8 R); both are
// left out, as is the cos(x / R) of the surface velocity, which is then
// horizontal, (omega R - v) relative to the element (docs/validation.md,
// schreiner2023 nip).
#pragma once

#include <algorithm>
#include <cmath>

namespace caldem {

// Height above the collector of the surface of a roll (radius, lowest point
// at `gap`) at horizontal distance x from its axis.
inline double roll_surface_height(double radius, double gap, double x) {
  const double d = std::min(std::abs(x), radius);  // beyond the axis' reach, the top of the roll
  return gap + d * d / (radius + std::sqrt(radius * radius - d * d));
}

// The distance from the axis at which the roll's surface is at `height` >= gap
// (the positive root; the element meets that height at -this and +this).
inline double roll_surface_reach(double radius, double gap, double height) {
  const double rise = std::max(0.0, height - gap);
  if (rise >= radius) return radius;
  return std::sqrt(rise * (2.0 * radius - rise));
}

}  // namespace caldem
