// What the engine's pair pass (pair_pass.cpp) and the decomposed run's
// (core/parallel/force_passes.cpp) share, so that both give a contact the
// same bits by the same code: the overlap test of a run of pairs and its
// releases, the lanes of a batch of touching pairs with the law evaluated
// across them, and the choice of the law's kernel for the pass. Not part of
// the engine's interface.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/engine/engine_internal.h"
#include "core/engine/kinematics.h"
#include "core/engine/model.h"
#include "core/model/state.h"

namespace caldem::engine_detail {

// Calls release(k), in order, for each pair k in [begin, end) that held a
// contact (was[k]) and no longer touches (now[k - begin] == 0). The flags are
// bytes 0 or 1, so eight pairs are tested at once: was & ~now has bit 0 of a
// byte set exactly for a release. A byte-by-byte test of two unpredictable
// flags cost about 5 % of a step (perf, N = 10^4) in the chunks that release.
template <class Release>
void for_each_release(const uint8_t* __restrict was, const uint8_t* __restrict now, size_t begin, size_t end,
                      Release&& release) {
  static_assert(std::endian::native == std::endian::little, "byte k of a word is its k-th lowest byte");
  size_t k = begin;
  for (; k + 8 <= end; k += 8) {
    uint64_t held, touch;
    std::memcpy(&held, was + k, 8);
    std::memcpy(&touch, now + (k - begin), 8);
    for (uint64_t gone = held & ~touch; gone != 0; gone &= gone - 1)
      release(k + static_cast<size_t>(std::countr_zero(gone) >> 3));
  }
  for (; k < end; ++k)
    if (was[k] && !now[k - begin]) release(k);
}

// now[k - begin] = 1 when pair k overlaps, for k in [begin, end): a loop without
// branches over plain pointers (32-bit indices). Returns nonzero when a pair
// that held a contact (was[k]) no longer touches.
// The loop stays scalar: GCC 12's vector form (inserts and extracts without
// AVX-512, gathers with it) was slower on both the Zen 3 and the Zen 5 it was
// measured on. The flags are the same either way.
__attribute__((optimize("no-tree-vectorize"))) inline uint8_t overlap_test(
    const uint32_t* __restrict pi, const uint32_t* __restrict pj, const int8_t* __restrict shift,
    const double* __restrict xs, const double* __restrict radius, const uint8_t* __restrict was,
    uint8_t* __restrict now, size_t begin, size_t end, double lx, double ly) {
  uint8_t released = 0;
  for (size_t k = begin; k < end; ++k) {
    const uint32_t i = 3 * pi[k], j = 3 * pj[k];  // Vec3 is three packed doubles
    const double sx = shift[2 * k], sy = shift[2 * k + 1];
    const double dx = xs[j] + sx * lx - xs[i], dy = xs[j + 1] + sy * ly - xs[i + 1];
    const double dz = xs[j + 2] - xs[i + 2];
    const double r_sum = radius[pi[k]] + radius[pj[k]];
    const uint8_t touch = dx * dx + dy * dy + dz * dz < r_sum * r_sum;
    now[k - begin] = touch;
    released |= was[k] & (touch ^ 1u);
  }
  return released;
}

// Up to kBatch touching pairs as structure of arrays on the stack: what the
// law reads (filled by fill_pair_lane and the caller's history), then what it
// gives (evaluate_pair_lanes).
struct PairLanes {
  double dx[kBatch], dy[kBatch], dz[kBatch], ri[kBatch], rj[kBatch], inv_m[kBatch];
  double vx[kBatch], vy[kBatch], vz[kBatch];  // v_j - v_i
  double wix[kBatch], wiy[kBatch], wiz[kBatch], wjx[kBatch], wjy[kBatch], wjz[kBatch];
  double sx[kBatch], sy[kBatch], sz[kBatch], pn[kBatch], ka[kBatch];  // history
  double fx[kBatch], fy[kBatch], fz[kBatch], tix[kBatch], tiy[kBatch], tiz[kBatch];
  double tjx[kBatch], tjy[kBatch], tjz[kBatch], excess[kBatch], fn[kBatch];
  uint32_t law[kBatch];
};

// Lane b's particle data for the pair of i and j at separation d = x_j - x_i
// (across its image, as pair_separation() takes it).
[[gnu::always_inline]] inline void fill_pair_lane(PairLanes& L, size_t b, const ParticleArrays& p, uint32_t i,
                                                  uint32_t j, const Vec3& d) {
  L.dx[b] = d.x, L.dy[b] = d.y, L.dz[b] = d.z;
  L.ri[b] = p.radius[i];
  L.rj[b] = p.radius[j];
  L.inv_m[b] = p.inv_mass[i] + p.inv_mass[j];
  L.vx[b] = p.velocity[j].x - p.velocity[i].x;
  L.vy[b] = p.velocity[j].y - p.velocity[i].y;
  L.vz[b] = p.velocity[j].z - p.velocity[i].z;
  L.wix[b] = p.angular_velocity[i].x, L.wiy[b] = p.angular_velocity[i].y, L.wiz[b] = p.angular_velocity[i].z;
  L.wjx[b] = p.angular_velocity[j].x, L.wjy[b] = p.angular_velocity[j].y, L.wjz[b] = p.angular_velocity[j].z;
}

// The kinematics and `evaluate_law(kinematics, law index, history)` on lanes
// [0, count), in a loop that the compiler vectorises (the laws are written
// without data-dependent branches; inlined, so that it sees the lanes as the
// caller's own stack): the history in place, the forces, the overlap less
// `limit` times the smaller radius (check_state) and the normal force
// -F_on_i . n (Diagnostics).
template <bool kOneLaw, class Evaluate>
[[gnu::always_inline]] inline void evaluate_pair_lanes(PairLanes& L, size_t count, double dt, double limit,
                                                       Evaluate& evaluate_law) {
  for (size_t b = 0; b < count; ++b) {
    const double ri = L.ri[b], rj = L.rj[b];
    const ContactKinematics c =
        pair_kinematics({L.dx[b], L.dy[b], L.dz[b]}, ri, rj, L.inv_m[b], {L.vx[b], L.vy[b], L.vz[b]},
                        {L.wix[b], L.wiy[b], L.wiz[b]}, {L.wjx[b], L.wjy[b], L.wjz[b]}, dt);
    ContactHistory h{{L.sx[b], L.sy[b], L.sz[b]}, L.pn[b], L.ka[b]};
    const ContactForce f = evaluate_law(c, kOneLaw ? 0u : L.law[b], h);
    L.sx[b] = h.tangential_spring.x, L.sy[b] = h.tangential_spring.y, L.sz[b] = h.tangential_spring.z;
    L.pn[b] = h.plastic_overlap_n;
    L.ka[b] = h.adhesive_stiffness;
    L.fx[b] = f.force_on_i.x, L.fy[b] = f.force_on_i.y, L.fz[b] = f.force_on_i.z;
    L.tix[b] = f.torque_on_i.x, L.tiy[b] = f.torque_on_i.y, L.tiz[b] = f.torque_on_i.z;
    L.tjx[b] = f.torque_on_j.x, L.tjy[b] = f.torque_on_j.y, L.tjz[b] = f.torque_on_j.z;
    L.excess[b] = c.overlap - limit * (ri < rj ? ri : rj);
    L.fn[b] = -dot(f.force_on_i, c.normal);
  }
}

// Calls pair_loop.template operator()<kOneLaw, kPlastic>(evaluate_law) with
// the laws in use (model.h): where one law serves every pair of materials,
// that law's fastest kernel (law.h: laws without rolling friction leave the
// rolling moment out, EEPA laws whose exponents need no pow go without it and
// without a branch, so their loop vectorises), with the law's constants held
// in the loop in a bed of one material (kOneLaw); otherwise each pair's
// general kernel by its pair of materials. The results are the same bits
// either way. kPlastic: some law uses the plastic slots of the history.
template <class PairLoop>
void with_pair_kernel(const Model& model, PairLoop&& pair_loop) {
  const bool one_material = model.materials() == 1;
  if (model.single_law()) {
    Model::visit_law(model.first_law(), [&]<class Law>() {
      const std::vector<typename Law::Params>& table = model.params<Law>();
      Law::with_fastest_kernel(model.used<Law>(), model.any_rolling(), [&]<class Kernel, bool kHoist>() {
        if (one_material && kHoist) {
          const typename Law::Params law = table[0];
          pair_loop.template operator()<true, Law::kPlasticHistory>(
              [law](const ContactKinematics& c, size_t, ContactHistory& h) { return Kernel::evaluate(c, law, h); });
        } else {
          const typename Law::Params* laws = table.data();
          pair_loop.template operator()<false, Law::kPlasticHistory>(
              [laws](const ContactKinematics& c, size_t law, ContactHistory& h) {
                return Kernel::evaluate(c, laws[law], h);
              });
        }
      });
    });
    return;
  }
  auto mixed = [&]<bool kRolling>() {
    auto law = [&model](const ContactKinematics& c, size_t cell, ContactHistory& h) {
      return model.evaluate<kRolling>(c, cell, h);
    };
    if (model.any_plastic_history()) pair_loop.template operator()<false, true>(law);
    else pair_loop.template operator()<false, false>(law);
  };
  if (model.any_rolling()) mixed.template operator()<true>();
  else mixed.template operator()<false>();
}

}  // namespace caldem::engine_detail
