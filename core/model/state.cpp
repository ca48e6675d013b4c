#include "core/engine/parallel.h"
#include "core/model/state.h"

#include <type_traits>


namespace caldem {

void ParticleArrays::resize(size_t n) {
  id.resize(n);
  material.resize(n);
  radius.resize(n);
  inv_mass.resize(n);
  inv_inertia.resize(n);
  position.resize(n);
  image.resize(n);
  velocity.resize(n);
  angular_velocity.resize(n);
  force.resize(n);
  torque.resize(n);
  start_position.resize(n);
  temperature.resize(n);
  temperature_held.resize(n);
}

namespace {
// new[k] = old[order[k]], through a scratch vector that keeps its capacity.
template <class T>
void apply_order(std::vector<T>& v, const std::vector<uint32_t>& order, std::vector<T>& scratch) {
  if (v.empty()) return;  // an optional array that is off
  scratch.resize(v.size());
  const size_t n = order.size();
#pragma omp parallel for schedule(static) if(n >= kParallelMinimum)
  for (size_t k = 0; k < n; ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}
}  // namespace

void ParticleArrays::permute(const std::vector<uint32_t>& order) {
  apply_order(id, order, scratch_u32_);
  apply_order(material, order, scratch_u16_);
  apply_order(radius, order, scratch_double_);
  apply_order(inv_mass, order, scratch_double_);
  apply_order(inv_inertia, order, scratch_double_);
  apply_order(position, order, scratch_vec3_);
  apply_order(image, order, scratch_image_);
  apply_order(velocity, order, scratch_vec3_);
  apply_order(angular_velocity, order, scratch_vec3_);
  apply_order(force, order, scratch_vec3_);
  apply_order(torque, order, scratch_vec3_);
  apply_order(start_position, order, scratch_vec3_);
  apply_order(temperature, order, scratch_double_);
  apply_order(temperature_held, order, scratch_u8_);
}

size_t BondArrays::intact_count() const {
  size_t n = 0;
  for (uint8_t v : intact) n += v;
  return n;
}

void State::permute_particles(const std::vector<uint32_t>& order) {
  particles.permute(order);
  for (std::vector<WallState>* group : {&walls, &tools})
  for (WallState& w : *group) {
    apply_order(w.history, order, scratch_history_);
    apply_order(w.heat_on_particle, order, scratch_double_);
    // The force of a touching particle stays in its slot while it touches.
    apply_order(w.force_on_particle, order, scratch_vec3_);
    apply_order(w.touching, order, scratch_u8_);
  }
}

void PairArrays::resize(size_t n) {
  i.resize(n);
  j.resize(n);
  shift.resize(n);
  history.resize(n);
  force.resize(n);
  overlap.resize(n);
  normal_force.resize(n);
  heat_flow.resize(with_heat ? n : 0);
  touching.resize(n);
}

namespace {
bool holds_history(const ContactHistory& h) {
  const Vec3& s = h.tangential_spring;
  return s.x != 0.0 || s.y != 0.0 || s.z != 0.0 || h.plastic_overlap_n != 0.0 || h.adhesive_stiffness != 0.0;
}
}  // namespace

void WallState::release(size_t k) {
  history[k] = ContactHistory{};
  force_on_particle[k] = Vec3{};
  touching[k] = 0;
}

void PairArrays::clear_slots(size_t k) {
  history[k] = ContactHistory{};
  force[k] = Force{};
  overlap[k] = 0.0;
  normal_force[k] = 0.0;
}

void WallState::derive_touching() {
  touching.resize(history.size());
  for (size_t k = 0; k < history.size(); ++k)
    touching[k] = holds_history(history[k]) || (k < force_on_particle.size() && norm2(force_on_particle[k]) > 0.0);
}

void PairArrays::derive_touching() {
  touching.resize(size());
  for (size_t k = 0; k < size(); ++k) {
    touching[k] = overlap[k] > 0.0 || holds_history(history[k]) || norm2(force[k].on_i) > 0.0 ||
                  norm2(force[k].torque_on_j) > 0.0 || normal_force[k] != 0.0;
  }
}

void PairArrays::permute(const std::vector<uint32_t>& order) {
  auto reorder = [&order](auto& v) {
    std::remove_reference_t<decltype(v)> scratch;
    apply_order(v, order, scratch);
  };
  reorder(i), reorder(j), reorder(shift), reorder(history), reorder(force);
  reorder(overlap), reorder(normal_force), reorder(heat_flow), reorder(touching);
}

}  // namespace caldem
