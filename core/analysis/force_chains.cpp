#include "core/analysis/force_chains.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace caldem {

namespace {

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

void chain_statistics(const ContactNetwork& net, ForceChains& out) {
  const size_t n = net.particles.size();
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<uint8_t> in_chain(n, 0);
  for (size_t k = 0; k < out.interaction.size(); ++k) {
    if (!out.strong[k]) continue;
    const Interaction& c = net.interactions[out.interaction[k]];
    in_chain[c.a] = in_chain[c.b] = 1;
    parent[find_root(parent, c.a)] = find_root(parent, c.b);
  }
  std::vector<int64_t> size(n, 0);
  for (size_t k = 0; k < n; ++k)
    if (in_chain[k]) ++size[find_root(parent, static_cast<uint32_t>(k))];
  int64_t members = 0;
  for (int64_t s : size)
    if (s >= 2) {
      ++out.chains;
      members += s;
      out.largest_chain = std::max(out.largest_chain, s);
    }
  out.mean_chain_size = out.chains > 0 ? static_cast<double>(members) / out.chains : 0.0;
}

}  // namespace

// ge2022 eqs. 34-35; strong network above the mean force.
ForceChains force_chains(const ContactNetwork& network, bool with_bonds) {
  ForceChains out;
  out.histogram.assign(10, 0);
  for (size_t k = 0; k < network.interactions.size(); ++k) {
    const Interaction& c = network.interactions[k];
    if (c.kind == Interaction::Kind::boundary || (c.kind == Interaction::Kind::bond && !with_bonds)) continue;
    out.interaction.push_back(static_cast<uint32_t>(k));
    out.magnitude.push_back(norm(c.force));
  }
  const size_t m = out.magnitude.size();
  if (m == 0) return out;
  double sum = 0.0, sum2 = 0.0;
  for (double f : out.magnitude) {
    out.max_force = std::max(out.max_force, f);
    sum += f;
    sum2 += f * f;
  }
  out.mean_force = sum / m;
  out.std_force = std::sqrt(std::max(0.0, sum2 / m - out.mean_force * out.mean_force));
  out.normalised.resize(m);
  out.strong.resize(m);
  double strong_sum = 0.0;
  for (size_t k = 0; k < m; ++k) {
    out.normalised[k] = out.max_force > 0.0 ? out.magnitude[k] / out.max_force : 0.0;
    out.strong[k] = out.magnitude[k] > out.mean_force;
    if (out.strong[k]) {
      ++out.strong_count;
      strong_sum += out.magnitude[k];
    }
    ++out.histogram[std::min<size_t>(9, static_cast<size_t>(out.normalised[k] * 10.0))];
  }
  out.strong_fraction = static_cast<double>(out.strong_count) / m;
  out.strong_load_share = sum > 0.0 ? strong_sum / sum : 0.0;
  chain_statistics(network, out);
  return out;
}

}  // namespace caldem
