// The decomposed run's force passes (decomposed.h): the bonds held and
// placed at a rebuild, and the pairs' and bonds' forces in the single
// process's order.
#include "core/parallel/decomposed.h"

#include <sstream>

#include "core/engine/kinematics.h"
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

// Engine::pair_loop and pair_batch, one pair at a time in the single
// process's order: the overlap test, a released contact's slots cleared, the
// law, and each end's sum on the rank that owns it; a j end in another zone
// than i's after all others, in pair order (Engine::gather_block: a pair not
// touching leaves a zero slot, which adds nothing to a sum that began at +0).
void Decomposed::pair_pass() {
  for (size_t k = 0; k < n_own_; ++k) p_.force[k] = Vec3{}, p_.torque[k] = Vec3{};
  cross_.clear();
  const double lx = sc_.box_x, ly = sc_.box_y, limit = sc_.checks.max_overlap_fraction;
  double max_excess = -INFINITY, max_fn = 0.0;
  for (size_t k = 0; k < pi_.size(); ++k) {
    const uint32_t i = pi_[k], j = pj_[k];
    {  // overlap_test's arithmetic
      const double sx = shift_[k][0], sy = shift_[k][1];
      const Vec3 &xi = p_.position[i], &xj = p_.position[j];
      const double dx = xj.x + sx * lx - xi.x, dy = xj.y + sy * ly - xi.y, dz = xj.z - xi.z;
      const double r_sum = p_.radius[i] + p_.radius[j];
      const bool touch = dx * dx + dy * dy + dz * dz < r_sum * r_sum;
      if (touching_[k] && !touch) hist_[k] = ContactHistory{};
      touching_[k] = touch;
      if (!touch) {
        result_[k] = PairArrays::Force{};
        continue;
      }
    }
    const Vec3 d = separation(p_.position[i], p_.position[j], shift_[k], lx, ly);
    const double ri = p_.radius[i], rj = p_.radius[j];
    const Vec3 v_ij{p_.velocity[j].x - p_.velocity[i].x, p_.velocity[j].y - p_.velocity[i].y,
                    p_.velocity[j].z - p_.velocity[i].z};
    const ContactKinematics c = pair_kinematics(d, ri, rj, p_.inv_mass[i] + p_.inv_mass[j], v_ij,
                                                p_.angular_velocity[i], p_.angular_velocity[j], dt_);
    const size_t law = model_.index(p_.material[i], p_.material[j]);
    const ContactForce f =
        rolling_ ? model_.evaluate<true>(c, law, hist_[k]) : model_.evaluate<false>(c, law, hist_[k]);
    result_[k] = {f.force_on_i, f.torque_on_j};
    max_excess = std::max(max_excess, c.overlap - limit * (ri < rj ? ri : rj));
    max_fn = std::max(max_fn, -dot(f.force_on_i, c.normal));
    add_to_ends(i, j, f.force_on_i, f.torque_on_i, f.torque_on_j, cross_);
  }
  pair_excess_ = all_max(max_excess, comm_);
  pair_max_fn_ = all_max(max_fn, comm_);
}

}  // namespace caldem::decomposed_detail
