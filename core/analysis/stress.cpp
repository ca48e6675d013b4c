#include "core/analysis/stress.h"

#include <algorithm>
#include <cmath>

namespace caldem {

namespace {

bool wanted(const Interaction& c, const StressParts& parts) {
  switch (c.kind) {
    case Interaction::Kind::contact: return parts.contacts;
    case Interaction::Kind::bond: return parts.bonds;
    case Interaction::Kind::boundary: return parts.boundaries;
  }
  return false;
}

void add_dyad(Tensor3& t, const Vec3& f, const Vec3& l, double scale) {
  const double fv[3] = {f.x, f.y, f.z}, lv[3] = {l.x, l.y, l.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] += scale * fv[i] * lv[j];
}

}  // namespace

// ge2022 eq. 38 (Love-Weber form, see stress.h).
Tensor3 stress_tensor(const ContactNetwork& network, StressParts parts) {
  Tensor3 sigma{};
  const double v = network.volume();
  if (!(v > 0.0)) return sigma;
  for (const Interaction& c : network.interactions)
    if (wanted(c, parts)) add_dyad(sigma, c.force, c.branch, 1.0 / v);
  return sigma;
}

// ge2022 eq. 38 per horizontal slice.
std::vector<StressSlice> stress_profile(const ContactNetwork& network, int slices, StressParts parts) {
  std::vector<StressSlice> out(std::max(1, slices));
  const double h = (network.z_max - network.z_min) / out.size();
  const double v = network.box_x * network.box_y * h;
  for (size_t s = 0; s < out.size(); ++s) {
    out[s].z_min = network.z_min + s * h;
    out[s].z_max = out[s].z_min + h;
  }
  if (!(v > 0.0)) return out;
  auto slice_of = [&](double z) {
    return static_cast<size_t>(
        std::clamp(static_cast<long>(std::floor((z - network.z_min) / h)), 0L, static_cast<long>(out.size()) - 1));
  };
  for (const Interaction& c : network.interactions) {
    if (!wanted(c, parts)) continue;
    const double za = network.particles[c.a].position.z;
    if (c.kind == Interaction::Kind::boundary) {
      add_dyad(out[slice_of(za)].sigma, c.force, c.branch, 1.0 / v);
    } else {
      add_dyad(out[slice_of(za)].sigma, c.force, c.branch, 0.5 / v);
      add_dyad(out[slice_of(za - c.branch.z)].sigma, c.force, c.branch, 0.5 / v);
    }
  }
  return out;
}

}  // namespace caldem
