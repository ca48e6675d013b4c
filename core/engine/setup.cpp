// Setting up an engine from a scenario: particles, walls and tools, bonds, and the time-step
// checks of stiff contact laws, stiff bonds and heat conduction; the per-particle and
// per-bond parts are free functions (setup.h) that the decomposed run calls too.
#include "core/engine/setup.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/engine/engine.h"
#include "core/engine/engine_internal.h"

namespace caldem {

using namespace engine_detail;

std::vector<uint8_t> materials_used(const Scenario& scenario) {
  if (scenario.particles.empty()) throw SetUpError("particles", "the scenario has no particles");
  std::vector<uint8_t> used(scenario.materials.size(), 0);
  for (size_t k = 0; k < scenario.particles.size(); ++k) {
    const ParticleInit& p = scenario.particles[k];
    if (p.material < 0 || static_cast<size_t>(p.material) >= used.size())
      throw SetUpError("particles", "particle " + std::to_string(k) + " has material " + std::to_string(p.material) +
                                        "; the scenario has " + std::to_string(used.size()) + " materials");
    used[p.material] = 1;
  }
  return used;
}

void set_solid_sphere(ParticleArrays& p, size_t k, double r, double density) {
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  p.radius[k] = r;
  p.inv_mass[k] = 1.0 / mass;
  p.inv_inertia[k] = 1.0 / (0.4 * mass * r * r);
}

void place_particle(ParticleArrays& p, size_t k, uint32_t id, const ParticleInit& init, const Material& material) {
  p.id[k] = id;
  p.material[k] = static_cast<uint16_t>(init.material);
  set_solid_sphere(p, k, init.radius, material.density);
  p.position[k] = init.position;
  p.image[k] = {0, 0};
  p.velocity[k] = init.velocity;
  p.angular_velocity[k] = init.angular_velocity;
  p.start_position[k] = init.position;
}

BondStart bond_start(const Scenario& scenario, const Model& model, size_t k) {
  const BondInit& init = scenario.bonds[k];
  const size_t n = scenario.particles.size();
  if (init.a >= n || init.b >= n || init.a == init.b)
    throw SetUpError("bonds", "bond " + std::to_string(k) + " joins particles " + std::to_string(init.a) + " and " +
                                  std::to_string(init.b) + ", which do not exist or are the same");
  BondStart bond;
  bond.a = std::min(init.a, init.b);
  bond.b = std::max(init.a, init.b);
  const Vec3 d = scenario.particles[bond.b].position - scenario.particles[bond.a].position;
  const double wx = -std::round(d.x / scenario.box_x), wy = -std::round(d.y / scenario.box_y);
  if (std::abs(wx) > 100.0 || std::abs(wy) > 100.0)
    throw SetUpError("bonds", "bond " + std::to_string(k) + " joins particles " + std::to_string(bond.a) + " and " +
                                  std::to_string(bond.b) + ", which are more than 100 periodic cells apart");
  bond.image_shift = {static_cast<int8_t>(wx), static_cast<int8_t>(wy)};
  const int ma = scenario.particles[bond.a].material, mb = scenario.particles[bond.b].material;
  bond.law = static_cast<uint16_t>(model.index(ma, mb));
  if (!model.bond_law_defined(bond.law))
    throw SetUpError("bonds", "bonds join " + scenario.materials[ma].name + " and " + scenario.materials[mb].name +
                                  " but their contact entry has no 'bond' law");
  const double disk = model.bond_law(bond.law).disk_radius;
  bond.radius = disk > 0.0 ? disk : init.radius;
  bond.rest_length = norm(d + Vec3{wx * scenario.box_x, wy * scenario.box_y, 0.0});
  return bond;
}

double neighbor_skin(const Scenario& scenario) {
  if (scenario.neighbor_skin > 0.0) return scenario.neighbor_skin;
  double d_min = INFINITY;
  for (const ParticleInit& p : scenario.particles) d_min = std::min(d_min, 2.0 * p.radius);
  return 0.25 * d_min;
}

int64_t run_steps(const Scenario& scenario, double dt) {
  if (scenario.run.steps > 0) return scenario.run.steps;
  return static_cast<int64_t>(std::ceil(scenario.run.time / dt - 1e-9));
}

void Engine::initialise_particles() {
  ParticleArrays& p = state_.particles;
  const size_t n = scenario_.particles.size();
  p.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const ParticleInit& init = scenario_.particles[k];
    place_particle(p, k, static_cast<uint32_t>(k), init, scenario_.materials[init.material]);
  }
  state_.walls.resize(scenario_.walls.size());
  for (size_t w = 0; w < scenario_.walls.size(); ++w) {
    state_.walls[w].z = scenario_.walls[w].z;
    state_.walls[w].history.with_eepa =
        model_.any_plastic_history();  // slots only once a pass covers them (finish_forces)
  }
  const size_t surfaces = scenario_.walls.size() + scenario_.tools.size();
  state_.continuation.surface_range.assign(surfaces, {0, 0});
  state_.continuation.surface_range_valid.assign(surfaces, 0);
  surface_visit_.assign(surfaces, {0, 0});
  state_.tools.resize(scenario_.tools.size());
  for (size_t t = 0; t < scenario_.tools.size(); ++t) {
    const ToolSpec& tool = scenario_.tools[t];
    state_.tools[t].z = tool.kind == ToolSpec::Kind::roll ? tool.axis_x : tool.z;
    state_.tools[t].history.with_eepa = model_.any_plastic_history();
  }
}

// Bonds start load-free at the separation they have, across the nearest
// periodic image.
void Engine::initialise_bonds() {
  BondArrays& b = state_.bonds;
  const size_t m = scenario_.bonds.size();
  b.i.resize(m);
  b.j.resize(m);
  b.image_shift.resize(m);
  b.shift.resize(m);
  b.radius.resize(m);
  b.rest_length.resize(m);
  b.law.resize(m);
  b.intact.assign(m, 1);
  b.load.assign(m, BondLoad{});
  for (size_t k = 0; k < m; ++k) {
    // Before the first rebuild a particle's index is its id.
    const BondStart bond = bond_start(scenario_, model_, k);
    b.i[k] = bond.a;
    b.j[k] = bond.b;
    b.image_shift[k] = bond.image_shift;
    b.law[k] = bond.law;
    b.radius[k] = bond.radius;
    b.rest_length[k] = bond.rest_length;
  }
}

// Laws of constant stiffness k (law.h: linear_stiffness) oscillate at
// omega = sqrt(k (1/m_i + 1/m_j)), which the Rayleigh step does not cover:
// each pair of materials that can meet is checked at its lightest particles,
// and against a wall or tool (omega = sqrt(k / m)), as the bonds are below.
void Engine::check_stiff_contact_laws() const {
  const ParticleArrays& p = state_.particles;
  std::vector<double> lightest(model_.materials(), INFINITY);
  for (size_t k = 0; k < p.size(); ++k)
    lightest[p.material[k]] = std::min(lightest[p.material[k]], 1.0 / p.inv_mass[k]);
  // A pair of materials, or (surface >= 0) a particle material against a surface.
  auto check = [&](int a, int b, double inv_mass_sum, int surface = -1) {
    const size_t cell = surface < 0 ? model_.index(a, b) : model_.surface_cell(surface, a);
    Model::visit_law(surface < 0 ? model_.law_of(cell) : model_.surface_law_of(cell), [&]<class Law>() {
      if constexpr (requires(const typename Law::Params& q) { Law::linear_stiffness(q); }) {
        const typename Law::Params& law = surface < 0 ? model_.params<Law>()[cell] : model_.surface_params<Law>(cell);
        const double omega = std::sqrt(Law::linear_stiffness(law) * inv_mass_sum);
        if (omega * dt_ > 0.5) {
          std::ostringstream s;
          s << "unstable time step " << dt_ << " s for the " << Law::kName << " contacts of "
            << scenario_.materials[a].name << " and " << scenario_.materials[b].name
            << ": they oscillate with omega = " << omega << " rad/s; use a time step of at most " << 0.5 / omega
            << " s (time_step or a smaller rayleigh_fraction)";
          throw SetUpError("time_step", s.str());
        }
      }
    });
  };
  for (size_t a = 0; a < lightest.size(); ++a) {
    if (!std::isfinite(lightest[a])) continue;
    for (size_t b = 0; b < lightest.size(); ++b)
      if (std::isfinite(lightest[b]))
        check(static_cast<int>(a), static_cast<int>(b), 1.0 / lightest[a] + 1.0 / lightest[b]);
    int surface = 0;
    for (const WallSpec& w : scenario_.walls) check(static_cast<int>(a), w.material, 1.0 / lightest[a], surface++);
    for (const ToolSpec& t : scenario_.tools) check(static_cast<int>(a), t.material, 1.0 / lightest[a], surface++);
  }
}

// The Rayleigh step covers Hertz contacts; stiff bonds and conductive bonds
// have their own limits. Velocity Verlet needs omega dt < 2; caldem asks for
// omega dt <= 0.5 (12 steps per period) so that the oscillation is resolved.
// Explicit heat conduction needs dt <= C_i / sum H_i at every particle.
void Engine::check_stiff_time_step() const {
  check_stiff_contact_laws();
  const BondArrays& b = state_.bonds;
  const ParticleArrays& p = state_.particles;
  double omega_max = 0.0;
  size_t worst = 0;
  std::vector<double> conductance(heat_ ? p.size() : 0, 0.0);
  for (size_t k = 0; k < b.size(); ++k) {
    // Bonds are stored in scenario order before the first rebuild: index = id.
    const uint32_t i = b.i[k], j = b.j[k];
    const BondParams& law = model_.bond_law(b.law[k]);
    const double r = b.radius[k];
    const double m_star = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
    const double i_star = 1.0 / (p.inv_inertia[i] + p.inv_inertia[j]);
    const BondStiffness stiff = bond_stiffness(law, r, b.rest_length[k]);
    const double k_lin = std::max(stiff.axial, stiff.shear);
    const double k_rot = std::max(stiff.bend, stiff.twist);
    const double omega = std::sqrt(std::max(k_lin / m_star, k_rot / i_star));
    if (omega > omega_max) {
      omega_max = omega;
      worst = k;
    }
    if (heat_) {
      conductance[i] += 2.0 * law.conductivity * r;
      conductance[j] += 2.0 * law.conductivity * r;
    }
  }
  if (omega_max * dt_ > 0.5) {
    std::ostringstream s;
    s << "unstable time step " << dt_ << " s for the bonds: bond " << worst << " (particles " << b.i[worst] << " and "
      << b.j[worst] << ") oscillates with omega = " << omega_max << " rad/s; use a time step of at most "
      << 0.5 / omega_max << " s (time_step or a smaller rayleigh_fraction)";
    throw SetUpError("time_step", s.str());
  }
  for (size_t k = 0; k < conductance.size(); ++k) {
    if (conductance[k] <= 0.0) continue;
    const double capacity = scenario_.materials[p.material[k]].heat_capacity / p.inv_mass[k];
    if (dt_ > capacity / conductance[k]) {
      std::ostringstream s;
      s << "unstable time step " << dt_ << " s for heat conduction: particle " << p.id[k] << " has a thermal time "
        << capacity / conductance[k] << " s through its bonds (raise heat_capacity or lower the time step)";
      throw SetUpError("time_step", s.str());
    }
  }
}

}  // namespace caldem
