// What the engine's stage files share: the fixed blocks and batches of the
// per-step loops, the prefetch thresholds, and small inline helpers. Not part
// of the engine's interface. The sizes were chosen by measurement
// (docs/performance.md, "What was tried").
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/engine/parallel.h"
#include "core/math/vec3.h"
#include "core/model/state.h"

namespace caldem::engine_detail {

// Fixed blocks of particles: the unit of the per-step loops and of the force
// pass's zones. Sums over them do not depend on the thread count, and a
// thread's share of the bed is the same list of blocks in every loop, so a
// particle's data stay with one core. 128 rather than 256: the team waits
// less for the last block at the end of each loop.
constexpr size_t kBlock = 128;
constexpr size_t kBatch = 64;  // touching pairs (or intact bonds) per vectorised batch
// The force pass's zones (Engine::derive_zones): slabs at least this many
// pair reaches wide, at most this many; fewer zones have fewer cross pairs,
// which cost a stored result and a gather each.
constexpr double kZoneReaches = 24.0;
constexpr size_t kMaxZones = 64;
constexpr uint32_t kNoSlot = UINT32_MAX;  // a pair within one zone has no cross slot

// Pair arrays larger than a last-level cache are streamed from memory: the
// pair loop then asks for the first kPrefetchPairs pairs of the zone's next
// block before it starts on a block.
constexpr size_t kPrefetchPairs = 512;
constexpr size_t kPrefetchAboveBytes = size_t{32} << 20;
// Where positions, velocities and spins outgrow a core's L2 (or on more than
// one thread, when j's lines often come from the other core), a batch asks
// for its j ends' lines before it fills its lanes.
constexpr size_t kPartnerPrefetchAboveBytes = size_t{2} << 20;
// The bytes of each Verlet pair's arrays that the force pass streams
// (PairArrays): the indices i and j, the image, the flag and the spring.
constexpr size_t kPairBytes = 2 * sizeof(uint32_t) + sizeof(std::array<int8_t, 2>) + sizeof(uint8_t) + sizeof(Vec3);

// Asks for the cache lines of `bytes` bytes from `begin` on, to be read soon.
inline void prefetch_lines(const void* begin, size_t bytes) {
  const auto* const first = static_cast<const char*>(begin);
  for (size_t offset = 0; offset < bytes; offset += 64) __builtin_prefetch(first + offset);
}

// Asks for the line(s) of one Vec3 (it may lie across two), to be read soon.
inline void prefetch_vec3(const Vec3* v) {
  __builtin_prefetch(&v->x);
  __builtin_prefetch(&v->z);
}

// Velocity Verlet's half kick of particle k by h = dt / 2: v += h F / m (and
// h g where there is gravity, a body force), w += h T / I. The decomposed run
// (core/parallel/) kicks with it too.
inline void half_kick(ParticleArrays& p, size_t k, double h, const Vec3& h_gravity, bool gravity) {
  p.velocity[k] += (h * p.inv_mass[k]) * p.force[k];
  if (gravity) p.velocity[k] += h_gravity;
  p.angular_velocity[k] += (h * p.inv_inertia[k]) * p.torque[k];
}

// Whether particle k's position and velocity are numbers (no NaN, no infinity).
inline bool finite_motion(const ParticleArrays& p, size_t k) {
  const Vec3& x = p.position[k];
  const Vec3& v = p.velocity[k];
  return std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z);
}

// Deterministic sum of f(k) over k < n: partial sums over fixed blocks in
// parallel, then the blocks in order.
template <class F>
double block_sum(size_t n, std::vector<double>& scratch, F&& f) {
  const size_t blocks = (n + kBlock - 1) / kBlock;
  scratch.resize(blocks);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (size_t b = 0; b < blocks; ++b) {
    double s = 0.0;
    const size_t end = std::min(n, (b + 1) * kBlock);
    for (size_t k = b * kBlock; k < end; ++k) s += f(k);
    scratch[b] = s;
  }
  double total = 0.0;
  for (size_t b = 0; b < blocks; ++b) total += scratch[b];
  return total;
}

}  // namespace caldem::engine_detail
