// The pair pass: the Verlet pairs' overlap test and contact laws, zone by zone.
#include <cmath>
#include <cstring>

#include <omp.h>

#include "core/engine/engine.h"
#include "core/engine/engine_internal.h"
#include "core/engine/kinematics.h"
#include "core/engine/pair_lanes.h"
#include "core/math/flags.h"

namespace caldem {

using namespace engine_detail;

// The law on up to kBatch touching pairs of zone `zone`: their data are
// gathered into lanes (structure of arrays on the stack), the law runs in a
// loop over the lanes that the compiler vectorises (evaluate_pair_lanes),
// and the results are added to the
// particles (derive_zones). Returns the largest overlap less the allowed
// fraction of the smaller radius (check_state); raises max_fn to the largest
// normal force, -F_on_i . n (Diagnostics).
template <bool kOneLaw, bool kPlastic, class Evaluate>
double Engine::pair_batch(const uint32_t* list, size_t count, uint32_t zone, Evaluate& evaluate_law, double& max_fn) {
  ParticleArrays& p = state_.particles;
  PairArrays& pairs = state_.pairs;
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  PairLanes L;
  // The lines of j's velocity and spin and of the springs, asked for all at
  // once before the lanes are filled (prefetch_partners_); and, to be
  // written, the cross slots of the pairs whose j is in another zone: the
  // other core read them in its last gather, and taking them back early
  // overlaps the law's work instead of stalling the stores after it.
  if (prefetch_partners_)
    for (size_t b = 0; b < count; ++b) {
      const uint32_t k = list[b], j = pairs.j[k];
      prefetch_vec3(&p.velocity[j]);
      prefetch_vec3(&p.angular_velocity[j]);
      prefetch_vec3(&pairs.history.spring[k]);
      const uint32_t cs = cross_slot_[k];
      if (cs != kNoSlot) {
        __builtin_prefetch(&cross_force_[cs].on_i.x, 1);
        __builtin_prefetch(&cross_force_[cs].torque_on_j.z, 1);
      }
    }
  for (size_t b = 0; b < count; ++b) {
    const uint32_t k = list[b];
    const uint32_t i = pairs.i[k], j = pairs.j[k];
    // The separation as pair_overlap() takes it, so that it gives these bits.
    fill_pair_lane(L, b, p, i, j, pair_separation(p, pairs, k, lx, ly));
    const Vec3& spring = pairs.history.spring[k];
    L.sx[b] = spring.x, L.sy[b] = spring.y, L.sz[b] = spring.z;
    if constexpr (kPlastic) {
      L.pn[b] = pairs.history.eepa[k].plastic_overlap_n;
      L.ka[b] = pairs.history.eepa[k].adhesive_stiffness;
    } else {
      L.pn[b] = L.ka[b] = 0.0;
    }
    if constexpr (!kOneLaw) L.law[b] = static_cast<uint32_t>(law_index(p.material[i], p.material[j]));
  }
  const double dt = dt_, limit = scenario_.checks.max_overlap_fraction;
  evaluate_pair_lanes<kOneLaw>(L, count, dt, limit, evaluate_law);
  // Both ends' sums in list order (a zone's pairs are all evaluated by one
  // thread, in pair order); j's end in its cross slot when j is in another zone.
  double max_excess = -INFINITY;
  const bool keep = keeping_results_;
  const uint32_t* __restrict zone_of = block_zone_.data();
  for (size_t b = 0; b < count; ++b) {
    const uint32_t k = list[b], i = pairs.i[k], j = pairs.j[k];
    pairs.history.spring[k] = {L.sx[b], L.sy[b], L.sz[b]};
    if constexpr (kPlastic) pairs.history.eepa[k] = {L.pn[b], L.ka[b]};
    const Vec3 f{L.fx[b], L.fy[b], L.fz[b]}, t_j{L.tjx[b], L.tjy[b], L.tjz[b]};
    if (keep) pairs.force[k] = {f, t_j};
    p.force[i] += f;
    p.torque[i] += Vec3{L.tix[b], L.tiy[b], L.tiz[b]};
    if (zone_of[j / kBlock] == zone) {
      p.force[j] -= f;
      p.torque[j] += t_j;
    } else {
      cross_force_[cross_slot_[k]] = {f, t_j};
    }
    max_excess = std::max(max_excess, L.excess[b]);
    max_fn = std::max(max_fn, L.fn[b]);
  }
  return max_excess;
}

// The loop over the Verlet pairs; `evaluate_law(kinematics, law index,
// history)` applies the law (contact/hertz_mindlin.h, contact/eepa.h).
//
// The pairs are taken zone by zone (derive_zones), each thread its own run of
// zones first (ChunkQueue, derive_shares), a zone by one thread: it zeroes its
// particles' force and torque, then takes its blocks in order, the pairs that
// each block's particles own (the pairs are in owner order, neighbor_list.h)
// in two passes: the first only tests for overlap (no data-dependent branch
// but the rare release of a contact) and lists the touching pairs; the second
// evaluates the law on that list and adds each pair's force and torque to
// its ends. A pair that does not touch and held nothing costs a distance
// test and writes nothing (PairArrays::touching). A zone writes only its own
// pairs, particles and cross slots, in list order, so the results do not
// depend on which thread ran it.
template <bool kOneLaw, bool kPlastic, class Evaluate>
void Engine::pair_loop(Evaluate&& evaluate_law) {
  ParticleArrays& p = state_.particles;
  PairArrays& pairs = state_.pairs;
  const size_t n = p.size();
  const uint32_t* owned = neighbors_.owned_start().data();
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  keeping_results_ = keep_pair_results_ || motion_ended_;
  motion_ended_ = false;
  if (keeping_results_) pairs.clear_results();
  else pairs.drop_results();
  // Each thread lists the touching pairs of its chunk in its own buffers, of
  // the largest chunk's size (not one slot per pair: memory).
  size_t largest = 0;
  for (size_t first = 0; first < n; first += kBlock)
    largest = std::max<size_t>(largest, owned[std::min(n, first + kBlock)] - owned[first]);
  reserve_thread_lists(largest);
  double max_excess = -INFINITY, max_fn = 0.0;
  const size_t m = pairs.size();
  const bool prefetch = m * kPairBytes > kPrefetchAboveBytes;
  const int threads = reset_zones();
  prefetch_partners_ = threads > 1 || n * 3 * sizeof(Vec3) > kPartnerPrefetchAboveBytes;
#pragma omp parallel if (n >= kParallelMinimum) reduction(max : max_excess, max_fn)
  {
    // Raw pointers: the byte stores to `touching` may alias anything, and
    // would otherwise make the compiler reload every vector's data pointer.
    const uint32_t* __restrict pi = pairs.i.data();
    const uint32_t* __restrict pj = pairs.j.data();
    const std::array<int8_t, 2>* __restrict shift = pairs.shift.data();
    const Vec3* __restrict x = p.position.data();
    const double* __restrict radius = p.radius.data();
    uint8_t* __restrict touching = pairs.touching.data();
    uint8_t* __restrict now = thread_flags_[omp_get_thread_num()].data();
    uint32_t* __restrict list = thread_lists_[omp_get_thread_num()].data();
    const uint32_t* __restrict slot = cross_slot_.data();
    PairArrays::Force* __restrict cross = cross_force_.data();
    // Whole zones, each thread its own run first (parallel.h): one that the
    // system holds back leaves the zones it has not begun to the others.
    ChunkQueue::Cursor cursor(omp_get_thread_num());
    for (size_t z; zone_queue_.take(cursor, z);) {
      const uint32_t* const blocks = zone_blocks_.data() + zone_start_[z];
      const size_t count_blocks = zone_start_[z + 1] - zone_start_[z];
      for (size_t q = 0; q < count_blocks; ++q) {
        const size_t first = blocks[q] * kBlock, last = std::min(n, first + kBlock);
        std::fill(p.force.begin() + first, p.force.begin() + last, Vec3{});
        std::fill(p.torque.begin() + first, p.torque.begin() + last, Vec3{});
      }
      for (size_t q = 0; q < count_blocks; ++q) {
        const size_t first = blocks[q] * kBlock, last = std::min(n, first + kBlock);
        const size_t begin = owned[first], end = owned[last];
        if (prefetch && q + 1 < count_blocks) {  // the zone's next block's pairs
          const size_t next = owned[blocks[q + 1] * kBlock], ahead = std::min(kPrefetchPairs, m - next);
          prefetch_lines(pi + next, ahead * sizeof(*pi));
          prefetch_lines(pj + next, ahead * sizeof(*pj));
          prefetch_lines(shift + next, ahead * sizeof(*shift));
          prefetch_lines(touching + next, ahead);
          prefetch_lines(pairs.history.spring.data() + next, ahead * sizeof(Vec3));
        }
        if (begin == end) continue;  // a block without pairs (its arrays may be empty: no null to memcpy)
        // The overlap test, the releases (rare), then the list of touching pairs.
        if (overlap_test(pi, pj, reinterpret_cast<const int8_t*>(shift), &x[0].x, radius, touching, now, begin, end, lx,
                         ly))
          for_each_release(touching, now, begin, end, [&pairs, slot, cross](size_t k) {
            pairs.clear_slots(k);
            if (slot[k] != kNoSlot) cross[slot[k]] = PairArrays::Force{};
          });
        std::memcpy(touching + begin, now, end - begin);
        const size_t count = compact_flags(now, end - begin, static_cast<uint32_t>(begin), list);
        for (size_t from = 0; from < count; from += kBatch)
          max_excess =
              std::max(max_excess, pair_batch<kOneLaw, kPlastic>(list + from, std::min(kBatch, count - from),
                                                                 static_cast<uint32_t>(z), evaluate_law, max_fn));
      }
    }
  }
  pair_overlap_excess_ = max_excess;
  pair_max_normal_force_ = max_fn;
}

// The pair loop instantiated for the laws in use, each with its fastest
// kernel (pair_lanes.h).
void Engine::pair_forces() {
  with_pair_kernel(model_, [this]<bool kOneLaw, bool kPlastic>(auto&& evaluate_law) {
    pair_loop<kOneLaw, kPlastic>(std::forward<decltype(evaluate_law)>(evaluate_law));
  });
}

}  // namespace caldem
