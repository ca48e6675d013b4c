#include "core/engine/engine.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/engine/time_step.h"
#include "core/geometry/wall.h"

namespace caldem {

namespace {

constexpr size_t kBlock = 4096;  // fixed reduction blocks: sums independent of the thread count

// Deterministic sum of f(k) over k < n: partial sums over fixed blocks in
// parallel, then the blocks in order.
template <class F>
double block_sum(size_t n, std::vector<double>& scratch, F&& f) {
  const size_t blocks = (n + kBlock - 1) / kBlock;
  scratch.resize(blocks);
#pragma omp parallel for schedule(static)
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

HertzMindlinInput hertz_mindlin_input(const ContactSpec& spec) {
  HertzMindlinInput in;
  in.restitution = spec.params.at("restitution");
  in.friction = spec.params.at("friction");
  in.rolling_friction = spec.params.at("rolling_friction");
  return in;
}

}  // namespace

Engine::Engine(Scenario scenario) : scenario_(std::move(scenario)) {
  if (scenario_.particles.empty()) throw SimulationError("the scenario has no particles");
  dt_ = resolve_time_step(scenario_);
  derive_contact_tables();
  initialise_particles();
  double d_min = INFINITY;
  for (double r : state_.particles.radius) d_min = std::min(d_min, 2.0 * r);
  neighbors_.set_skin(scenario_.neighbor_skin > 0.0 ? scenario_.neighbor_skin : 0.25 * d_min);
  neighbors_.rebuild(state_, scenario_.box_x, scenario_.box_y);
  compute_forces();
}

int64_t Engine::total_steps() const {
  if (scenario_.run.steps > 0) return scenario_.run.steps;
  return static_cast<int64_t>(std::ceil(scenario_.run.time / dt_ - 1e-9));
}

void Engine::derive_contact_tables() {
  n_materials_ = scenario_.materials.size();
  pair_params_.assign(n_materials_ * n_materials_, HertzMindlinParams{});
  for (const ContactSpec& c : scenario_.contacts) {
    const HertzMindlinParams p = derive_hertz_mindlin(scenario_.materials[c.material_a],
                                                      scenario_.materials[c.material_b],
                                                      hertz_mindlin_input(c));
    pair_params_[c.material_a * n_materials_ + c.material_b] = p;
    pair_params_[c.material_b * n_materials_ + c.material_a] = p;
  }
}

void Engine::set_contact(const ContactSpec& spec) {
  bool replaced = false;
  for (ContactSpec& c : scenario_.contacts)
    if ((c.material_a == spec.material_a && c.material_b == spec.material_b) ||
        (c.material_a == spec.material_b && c.material_b == spec.material_a)) {
      c = spec;
      replaced = true;
    }
  if (!replaced) scenario_.contacts.push_back(spec);
  derive_contact_tables();
}

void Engine::set_radii(const std::vector<double>& radius_by_index) {
  ParticleArrays& p = state_.particles;
  for (size_t k = 0; k < p.size(); ++k) {
    const double r = radius_by_index[k];
    const double mass = scenario_.materials[p.material[k]].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p.radius[k] = r;
    p.inv_mass[k] = 1.0 / mass;
    p.inv_inertia[k] = 1.0 / (0.4 * mass * r * r);
  }
}

void Engine::initialise_particles() {
  ParticleArrays& p = state_.particles;
  const size_t n = scenario_.particles.size();
  p.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const ParticleInit& init = scenario_.particles[k];
    const Material& mat = scenario_.materials[init.material];
    const double r = init.radius;
    const double mass = mat.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p.id[k] = static_cast<uint32_t>(k);
    p.material[k] = static_cast<uint16_t>(init.material);
    p.radius[k] = r;
    p.inv_mass[k] = 1.0 / mass;
    p.inv_inertia[k] = 1.0 / (0.4 * mass * r * r);
    p.position[k] = init.position;
    p.image[k] = {0, 0};
    p.velocity[k] = init.velocity;
    p.angular_velocity[k] = init.angular_velocity;
    p.start_position[k] = init.position;
  }
  state_.walls.resize(scenario_.walls.size());
  for (size_t w = 0; w < scenario_.walls.size(); ++w) {
    state_.walls[w].z = scenario_.walls[w].z;
    state_.walls[w].history.assign(n, HertzMindlinHistory{});
    state_.walls[w].force_on_particle.assign(n, Vec3{});
  }
}

void Engine::step() {
  half_kick_and_drift();
  move_walls();
  update_neighbors();
  compute_forces();
  half_kick();
  state_.time += dt_;
  ++state_.step;
  check_state();
}

void Engine::compute_forces() {
  pair_forces();
  gather_forces();
  wall_forces();
}

void Engine::half_kick_and_drift() {
  ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  const double h = 0.5 * dt_;
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < n; ++k) {
    p.velocity[k] += (h * p.inv_mass[k]) * p.force[k];
    p.angular_velocity[k] += (h * p.inv_inertia[k]) * p.torque[k];
    p.position[k] += dt_ * p.velocity[k];
  }
}

void Engine::half_kick() {
  ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  const double h = 0.5 * dt_;
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < n; ++k) {
    p.velocity[k] += (h * p.inv_mass[k]) * p.force[k];
    p.angular_velocity[k] += (h * p.inv_inertia[k]) * p.torque[k];
  }
}

void Engine::move_walls() {
  for (size_t w = 0; w < scenario_.walls.size(); ++w)
    advance_wall(scenario_.walls[w], state_.walls[w], state_.step, state_.time, dt_);
}

void Engine::update_neighbors() {
  if (neighbors_.needs_rebuild(state_.particles)) neighbors_.rebuild(state_, scenario_.box_x, scenario_.box_y);
}

// Hertz-Mindlin over the Verlet pairs (contact/hertz_mindlin.h).
void Engine::pair_forces() {
  const ParticleArrays& p = state_.particles;
  PairArrays& pairs = state_.pairs;
  const size_t m = pairs.size();
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  double max_ratio = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_ratio)
  for (size_t k = 0; k < m; ++k) {
    const uint32_t i = pairs.i[k], j = pairs.j[k];
    const Vec3 d{p.position[j].x + pairs.shift[k][0] * lx - p.position[i].x,
                 p.position[j].y + pairs.shift[k][1] * ly - p.position[i].y,
                 p.position[j].z - p.position[i].z};
    const double ri = p.radius[i], rj = p.radius[j];
    const double r_sum = ri + rj;
    const double dist2 = norm2(d);
    if (dist2 >= r_sum * r_sum) {
      pairs.history[k] = HertzMindlinHistory{};
      pairs.force_on_i[k] = Vec3{};
      pairs.torque_on_i[k] = Vec3{};
      pairs.torque_on_j[k] = Vec3{};
      pairs.overlap[k] = 0.0;
      pairs.normal_force[k] = 0.0;
      continue;
    }
    const double dist = std::sqrt(dist2);
    ContactKinematics c;
    c.normal = d * (1.0 / dist);
    c.overlap = r_sum - dist;
    c.arm_i = ri - 0.5 * c.overlap;
    c.arm_j = rj - 0.5 * c.overlap;
    const Vec3 v_i = p.velocity[i] + cross(p.angular_velocity[i], c.arm_i * c.normal);
    const Vec3 v_j = p.velocity[j] - cross(p.angular_velocity[j], c.arm_j * c.normal);
    c.velocity = v_j - v_i;
    c.spin = p.angular_velocity[i] - p.angular_velocity[j];
    c.R_star = ri * rj / r_sum;
    c.m_star = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
    c.dt = dt_;
    const ContactForce f = evaluate(c, params(p.material[i], p.material[j]), pairs.history[k]);
    pairs.force_on_i[k] = f.force_on_i;
    pairs.torque_on_i[k] = f.torque_on_i;
    pairs.torque_on_j[k] = f.torque_on_j;
    pairs.overlap[k] = c.overlap;
    pairs.normal_force[k] = f.normal_force;
    max_ratio = std::max(max_ratio, c.overlap / std::min(ri, rj));
  }
  max_overlap_ratio_ = max_ratio;
}

void Engine::gather_forces() {
  ParticleArrays& p = state_.particles;
  const PairArrays& pairs = state_.pairs;
  const std::vector<uint32_t>& start = neighbors_.incidence_start();
  const std::vector<uint32_t>& entries = neighbors_.incidence();
  const size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < n; ++k) {
    Vec3 f, t;
    for (uint32_t e = start[k]; e < start[k + 1]; ++e) {
      const uint32_t pair = entries[e] >> 1;
      if ((entries[e] & 1u) == 0) {
        f += pairs.force_on_i[pair];
        t += pairs.torque_on_i[pair];
      } else {
        f -= pairs.force_on_i[pair];
        t += pairs.torque_on_j[pair];
      }
    }
    p.force[k] = f;
    p.torque[k] = t;
  }
}

// Plane walls meet particles through the same law as a sphere of infinite
// radius and mass: R* = r, m* = m.
void Engine::wall_forces() {
  ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  double max_ratio = max_overlap_ratio_;
  for (size_t w = 0; w < scenario_.walls.size(); ++w) {
    const WallSpec& spec = scenario_.walls[w];
    WallState& wall = state_.walls[w];
    const double s = spec.normal_sign;
    const Vec3 normal{0.0, 0.0, -s};
    const Vec3 wall_velocity{0.0, 0.0, wall.velocity};
#pragma omp parallel for schedule(static) reduction(max : max_ratio)
    for (size_t k = 0; k < n; ++k) {
      const double r = p.radius[k];
      const double overlap = r - s * (p.position[k].z - wall.z);
      if (overlap <= 0.0) {
        wall.history[k] = HertzMindlinHistory{};
        wall.force_on_particle[k] = Vec3{};
        continue;
      }
      ContactKinematics c;
      c.normal = normal;
      c.overlap = overlap;
      c.arm_i = r - 0.5 * overlap;
      c.arm_j = 0.0;
      c.velocity = wall_velocity - (p.velocity[k] + cross(p.angular_velocity[k], c.arm_i * normal));
      c.spin = p.angular_velocity[k];
      c.R_star = r;
      c.m_star = 1.0 / p.inv_mass[k];
      c.dt = dt_;
      const ContactForce f = evaluate(c, params(p.material[k], spec.material), wall.history[k]);
      p.force[k] += f.force_on_i;
      p.torque[k] += f.torque_on_i;
      wall.force_on_particle[k] = f.force_on_i;
      max_ratio = std::max(max_ratio, overlap / r);
    }
    const auto& fp = wall.force_on_particle;
    wall.force = {-block_sum(n, block_scratch_, [&](size_t k) { return fp[k].x; }),
                  -block_sum(n, block_scratch_, [&](size_t k) { return fp[k].y; }),
                  -block_sum(n, block_scratch_, [&](size_t k) { return fp[k].z; })};
  }
  max_overlap_ratio_ = max_ratio;
}

void Engine::check_state() const {
  const ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite)
  for (size_t k = 0; k < n; ++k) {
    const Vec3& x = p.position[k];
    const Vec3& v = p.velocity[k];
    finite = finite && std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z);
  }
  if (!finite) {
    std::ostringstream s;
    s << "the state became NaN or infinite at step " << state_.step << " (t = " << state_.time
      << " s); the time step " << dt_ << " s may be too large";
    throw SimulationError(s.str());
  }
  if (max_overlap_ratio_ > scenario_.checks.max_overlap_fraction) {
    std::ostringstream s;
    s << "runaway overlap at step " << state_.step << " (t = " << state_.time << " s): an overlap of "
      << max_overlap_ratio_ << " of the smaller radius exceeds checks.max_overlap_fraction = "
      << scenario_.checks.max_overlap_fraction
      << "; the time step may be too large, the tool too fast or the load too high";
    throw SimulationError(s.str());
  }
}

Diagnostics Engine::diagnostics() const {
  Diagnostics d;
  const ParticleArrays& p = state_.particles;
  const PairArrays& pairs = state_.pairs;
  std::vector<double> scratch;
  d.kinetic_energy = block_sum(p.size(), scratch, [&](size_t k) {
    return 0.5 * norm2(p.velocity[k]) / p.inv_mass[k] + 0.5 * norm2(p.angular_velocity[k]) / p.inv_inertia[k];
  });
  d.elastic_energy = block_sum(pairs.size(), scratch, [&](size_t k) {
    if (pairs.overlap[k] <= 0.0) return 0.0;
    const double ri = p.radius[pairs.i[k]], rj = p.radius[pairs.j[k]];
    return hertz_elastic_energy(params(p.material[pairs.i[k]], p.material[pairs.j[k]]).E_star,
                                ri * rj / (ri + rj), pairs.overlap[k]);
  });
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (pairs.overlap[k] <= 0.0) continue;
    ++d.contact_count;
    d.max_overlap = std::max(d.max_overlap, pairs.overlap[k]);
    d.max_normal_force = std::max(d.max_normal_force, pairs.normal_force[k]);
  }
  for (size_t w = 0; w < scenario_.walls.size(); ++w) {
    const WallSpec& spec = scenario_.walls[w];
    const WallState& wall = state_.walls[w];
    for (size_t k = 0; k < p.size(); ++k) {
      const double overlap = p.radius[k] - spec.normal_sign * (p.position[k].z - wall.z);
      if (overlap <= 0.0) continue;
      ++d.wall_contact_count;
      d.max_overlap = std::max(d.max_overlap, overlap);
      d.max_normal_force = std::max(d.max_normal_force, std::abs(wall.force_on_particle[k].z));
      d.elastic_energy += hertz_elastic_energy(params(p.material[k], spec.material).E_star, p.radius[k], overlap);
    }
  }
  return d;
}

}  // namespace caldem
