// The decomposed run's force passes (decomposed.h): the bonds held and
// placed at a rebuild, and the pairs' and bonds' forces in the single
// process's order.
#include "core/parallel/decomposed.h"

#include <cstring>
#include <sstream>

#include "core/engine/kinematics.h"
#include "core/engine/pair_lanes.h"
#include "core/math/flags.h"
#include "core/parallel/collectives.h"

namespace caldem::decomposed_detail {

// The longest intact bond (centre distance across its image) of all ranks,
// from the ends' positions as this rank has them: its own particles now, its
// ghosts a step ago (before the first rebuild from the scenario's positions).
void Decomposed::measure_bonds() {
  double longest = 0.0;
  if (rebuilds_ == 0) {
    for (const HeldBond& b : bonds_) {
      const Vec3 d = sc_.particles[b.b].position - sc_.particles[b.a].position;
      longest = std::max(longest, norm(d + Vec3{b.image_shift[0] * sc_.box_x, b.image_shift[1] * sc_.box_y, 0.0}));
    }
  } else {
    for (size_t k = 0; k < bonds_.size(); ++k)
      if (bonds_[k].intact)
        longest =
            std::max(longest,
                     norm(separation(p_.position[bi_[k]], p_.position[bj_[k]], bshift_[k], sc_.box_x, sc_.box_y)));
  }
  longest_bond_ = all_max(longest, comm_);
}

// Engine::refresh_bonds: the bonds with an owned end (those held and those
// that came with a particle; copies of one bond are the same bits), their
// ends' local indices, the single process's order (g of i, then the
// scenario's order) and the wrapped image shift. A bond whose far end is not
// here reaches beyond the ghost columns: the run stops.
void Decomposed::place_bonds(std::vector<HeldBond>& received) {
  if (bonds_.empty() && received.empty()) return;
  std::vector<HeldBond> all = std::move(bonds_);
  all.insert(all.end(), received.begin(), received.end());
  std::sort(all.begin(), all.end(), [](const HeldBond& x, const HeldBond& y) { return x.id < y.id; });
  all.erase(std::unique(all.begin(), all.end(), [](const HeldBond& x, const HeldBond& y) { return x.id == y.id; }),
            all.end());
  std::vector<std::pair<uint32_t, uint32_t>> local(p_.size());  // id, index
  for (size_t k = 0; k < p_.size(); ++k) local[k] = {p_.id[k], static_cast<uint32_t>(k)};
  std::sort(local.begin(), local.end());
  auto find = [&](uint32_t id) -> int64_t {
    const auto it = std::lower_bound(local.begin(), local.end(), std::pair<uint32_t, uint32_t>{id, 0});
    return it != local.end() && it->first == id ? static_cast<int64_t>(it->second) : int64_t{-1};
  };
  struct Placed {
    uint32_t gi, id, i, j;
    size_t from;
  };
  std::vector<Placed> placed;
  double beyond = INFINITY;  // the first bond whose far end is not here, on any rank
  for (size_t q = 0; q < all.size(); ++q) {
    const int64_t i = find(all[q].a), j = find(all[q].b);
    const bool own_i = i >= 0 && owned(static_cast<uint32_t>(i)), own_j = j >= 0 && owned(static_cast<uint32_t>(j));
    if (!own_i && !own_j) continue;
    if (i < 0 || j < 0) {
      beyond = std::min(beyond, static_cast<double>(all[q].id));
      continue;
    }
    placed.push_back({g_[i], all[q].id, static_cast<uint32_t>(i), static_cast<uint32_t>(j), q});
  }
  beyond = all_min(beyond, comm_);
  if (beyond < INFINITY) {
    std::ostringstream s;
    s << "bond " << static_cast<uint64_t>(beyond) << " reaches beyond the ranks' ghost layer at step " << step_
      << " (its ends are farther apart than the longest bond at the last rebuild plus twice the skin); the "
      << "decomposed run cannot go on (no outputs of this state): run it as a single process";
    throw DecompositionRefused(s.str());
  }
  std::sort(placed.begin(), placed.end(),
            [](const Placed& x, const Placed& y) { return std::tie(x.gi, x.id) < std::tie(y.gi, y.id); });
  bonds_.resize(placed.size());
  bi_.resize(placed.size()), bj_.resize(placed.size()), bshift_.resize(placed.size());
  for (size_t k = 0; k < placed.size(); ++k) {
    bonds_[k] = all[placed[k].from];
    const uint32_t i = placed[k].i, j = placed[k].j;
    bi_[k] = i, bj_[k] = j;
    bshift_[k] = {static_cast<int8_t>(bonds_[k].image_shift[0] - p_.image[i][0] + p_.image[j][0]),
                  static_cast<int8_t>(bonds_[k].image_shift[1] - p_.image[i][1] + p_.image[j][1])};
  }
}

// A pair's or bond's force and torques to the ends this rank owns: i's now,
// j's now when in i's zone, else to `cross` for gather_cross (the engine's
// cross slots).
void Decomposed::add_to_ends(uint32_t i, uint32_t j, const Vec3& force_on_i, const Vec3& torque_on_i,
                             const Vec3& torque_on_j, std::vector<CrossEnd>& cross) {
  if (owned(i)) {
    p_.force[i] += force_on_i;
    p_.torque[i] += torque_on_i;
  }
  if (!owned(j)) return;
  if (zone_of(i) == zone_of(j)) {
    p_.force[j] -= force_on_i;
    p_.torque[j] += torque_on_j;
  } else {
    cross.push_back({j, force_on_i, torque_on_j});
  }
}

// Engine::bond_forces and bond_batch, one bond at a time in the single
// process's bond order, after the pairs: each end's sum on its owner, a j end
// in another zone after the pairs' cross ends; a bond that breaks acts on
// neither end and is recorded by the owner of i.
void Decomposed::bond_pass() {
  bond_cross_.clear();
  const double lx = sc_.box_x, ly = sc_.box_y;
  const BondParams* laws = model_.bond_laws();
  for (size_t k = 0; k < bonds_.size(); ++k) {
    HeldBond& bond = bonds_[k];
    if (!bond.intact) continue;
    const uint32_t i = bi_[k], j = bj_[k];
    const Vec3 d = separation(p_.position[i], p_.position[j], bshift_[k], lx, ly);
    const BondGeometry g = bond_geometry(d, p_.radius[i], p_.radius[j]);
    BondKinematics kin;
    kin.normal = g.normal;
    kin.arm_i = g.arm_i;
    kin.arm_j = g.arm_j;
    const Vec3 &w_i = p_.angular_velocity[i], &w_j = p_.angular_velocity[j];
    const Vec3 v_i = p_.velocity[i] + cross(w_i, kin.arm_i * kin.normal);
    const Vec3 v_j = p_.velocity[j] - cross(w_j, kin.arm_j * kin.normal);
    kin.velocity = v_j - v_i;
    kin.relative_spin = w_j - w_i;
    kin.radius = bond.radius;
    kin.dt = dt_;
    kin.length = g.length;
    kin.rest_length = bond.rest_length;
    BondLoad load = bond.load;
    const BondResult r = evaluate_bond(kin, laws[bond.law], load);
    if (r.broke == BondBreak::none) {
      add_to_ends(i, j, r.force_on_i, r.torque_on_i, r.torque_on_j, bond_cross_);
      bond.load = load;
      continue;
    }
    if (owned(i)) {  // Engine::bond_forces's record
      BrokenBond rec;
      rec.time = time_;
      rec.step = step_;
      rec.mode = r.broke;
      rec.id_a = p_.id[i];
      rec.id_b = p_.id[j];
      rec.sigma_n = r.sigma_n;
      rec.sigma_t = r.sigma_t;
      const Vec3 xa = p_.unwrapped_position(i, lx, ly), xb = p_.unwrapped_position(j, lx, ly);
      const Vec3 xb_near = xb + Vec3{bond.image_shift[0] * lx, bond.image_shift[1] * ly, 0.0};
      rec.position = 0.5 * (xa + xb_near);
      broken_.push_back({rec, g_[i], bond.id});
    }
    bond.intact = 0;
    bond.load = BondLoad{};
  }
}

// Engine::gather_block: each particle's cross ends, its pairs' in pair
// order, then its bonds' in bond order.
void Decomposed::gather_cross() {
  for (const std::vector<CrossEnd>* ends : {&cross_, &bond_cross_})
    for (const CrossEnd& e : *ends) {
      p_.force[e.k] -= e.on_i;
      p_.torque[e.k] += e.torque_on_j;
    }
}

// Which ends of each pair this rank adds (add_to_ends), for pair_batch:
// ownership and zones change only at a rebuild.
void Decomposed::derive_pair_ends() {
  pair_ends_.resize(pi_.size());
  for (size_t k = 0; k < pi_.size(); ++k) {
    const uint32_t i = pi_[k], j = pj_[k];
    uint8_t ends = owned(i) ? kAddI : 0;
    if (owned(j)) ends |= zone_of(i) == zone_of(j) ? kAddJ : kCrossJ;
    pair_ends_[k] = ends;
  }
}

// Engine::pair_batch on up to kBatch touching pairs (list, in pair order):
// their lanes, the law across them (pair_lanes.h, the engine's code), then
// each end's sum on the rank that owns it, in list order.
template <bool kOneLaw, bool kPlastic, class Evaluate>
void Decomposed::pair_batch(const uint32_t* list, size_t count, Evaluate& evaluate_law, double& max_excess,
                            double& max_fn) {
  const double lx = sc_.box_x, ly = sc_.box_y;
  engine_detail::PairLanes L;
  for (size_t b = 0; b < count; ++b) {
    const uint32_t k = list[b], i = pi_[k], j = pj_[k];
    engine_detail::fill_pair_lane(L, b, p_, i, j, separation(p_.position[i], p_.position[j], shift_[k], lx, ly));
    const ContactHistory& h = hist_[k];
    L.sx[b] = h.tangential_spring.x, L.sy[b] = h.tangential_spring.y, L.sz[b] = h.tangential_spring.z;
    L.pn[b] = kPlastic ? h.plastic_overlap_n : 0.0;
    L.ka[b] = kPlastic ? h.adhesive_stiffness : 0.0;
    if constexpr (!kOneLaw) L.law[b] = static_cast<uint32_t>(model_.index(p_.material[i], p_.material[j]));
  }
  engine_detail::evaluate_pair_lanes<kOneLaw>(L, count, dt_, sc_.checks.max_overlap_fraction, evaluate_law);
  for (size_t b = 0; b < count; ++b) {
    const uint32_t k = list[b];
    ContactHistory& h = hist_[k];
    h.tangential_spring = {L.sx[b], L.sy[b], L.sz[b]};
    if constexpr (kPlastic) h.plastic_overlap_n = L.pn[b], h.adhesive_stiffness = L.ka[b];
    const Vec3 f{L.fx[b], L.fy[b], L.fz[b]}, t_j{L.tjx[b], L.tjy[b], L.tjz[b]};
    result_[k] = {f, t_j};
    const uint32_t i = pi_[k], j = pj_[k];
    const uint8_t ends = pair_ends_[k];  // add_to_ends, its tests made at the rebuild
    if (ends & kAddI) {
      p_.force[i] += f;
      p_.torque[i] += Vec3{L.tix[b], L.tiy[b], L.tiz[b]};
    }
    if (ends & kAddJ) {
      p_.force[j] -= f;
      p_.torque[j] += t_j;
    } else if (ends & kCrossJ) {
      cross_.push_back({j, f, t_j});
    }
    max_excess = std::max(max_excess, L.excess[b]);
    max_fn = std::max(max_fn, L.fn[b]);
  }
}

// Engine::pair_loop on the pairs here, in the single process's order, a run
// of pairs at a time: the overlap test, a released contact's slots cleared
// (history and result: a pair not touching has a zero result), then the
// touching pairs in batches with the law's fastest kernel, as the engine
// chooses it (the same bits as the general kernel). Each end's sum is on the
// rank that owns it; a j end in another zone than i's is added after all
// others, in pair order (Engine::gather_block: a pair not touching leaves a
// zero slot, which adds nothing to a sum that began at +0).
void Decomposed::pair_pass() {
  for (size_t k = 0; k < n_own_; ++k) p_.force[k] = Vec3{}, p_.torque[k] = Vec3{};
  cross_.clear();
  double max_excess = -INFINITY, max_fn = 0.0;
  const size_t m = pi_.size();
  engine_detail::with_pair_kernel(model_, [&]<bool kOneLaw, bool kPlastic>(auto&& evaluate_law) {
    constexpr size_t kRun = 1024;  // pairs per overlap test: its flags and list stay in L1
    uint8_t now[kRun];
    uint32_t list[kRun];
    for (size_t begin = 0; begin < m; begin += kRun) {
      const size_t end = std::min(m, begin + kRun);
      if (engine_detail::overlap_test(pi_.data(), pj_.data(), reinterpret_cast<const int8_t*>(shift_.data()),
                                      &p_.position[0].x, p_.radius.data(), touching_.data(), now, begin, end, sc_.box_x,
                                      sc_.box_y))
        engine_detail::for_each_release(touching_.data(), now, begin, end, [this](size_t k) {
          hist_[k] = ContactHistory{};
          result_[k] = PairArrays::Force{};
        });
      std::memcpy(touching_.data() + begin, now, end - begin);
      const size_t count = compact_flags(now, end - begin, static_cast<uint32_t>(begin), list);
      for (size_t from = 0; from < count; from += engine_detail::kBatch)
        pair_batch<kOneLaw, kPlastic>(list + from, std::min(engine_detail::kBatch, count - from), evaluate_law,
                                      max_excess, max_fn);
    }
  });
  pair_excess_ = all_max(max_excess, comm_);
  pair_max_fn_ = all_max(max_fn, comm_);
}

}  // namespace caldem::decomposed_detail
