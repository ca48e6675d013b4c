#include "core/engine/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/engine/engine_internal.h"
#include "core/engine/setup.h"
#include "core/engine/time_step.h"

namespace caldem {

using namespace engine_detail;

Engine::Engine(Scenario scenario) : scenario_(std::move(scenario)) {
  set_up();
  release_scenario_lists();
  neighbors_.rebuild(state_, scenario_.box_x, scenario_.box_y);
  refresh_bonds(true);
  compute_forces();
}

Engine::Engine(Scenario scenario, State state) : scenario_(std::move(scenario)) {
  set_up();
  release_scenario_lists();
  adopt(std::move(state));
}

// With a law that uses the plastic slots (EEPA) the contact histories carry
// them (HistoryArrays' EEPA part), from then on.
void Engine::enable_plastic_histories() {
  if (!model_.any_plastic_history()) return;
  state_.pairs.history.enable_eepa();
  for (auto* group : {&state_.walls, &state_.tools})
    for (WallState& w : *group) w.history.enable_eepa();
}

// The particle and bond lists are in the state now; their memory goes back.
void Engine::release_scenario_lists() {
  std::vector<ParticleInit>().swap(scenario_.particles);
  std::vector<BondInit>().swap(scenario_.bonds);
}

void Engine::set_up() {
  material_used_ = materials_used(scenario_);
  initial_bed_top_ = 0.0;
  for (const ParticleInit& p : scenario_.particles)
    initial_bed_top_ = std::max(initial_bed_top_, p.position.z + p.radius);
  dt_ = resolve_time_step(scenario_);
  model_ = Model(scenario_, material_used_, dt_);
  enable_plastic_histories();
  initialise_particles();
  initialise_bonds();
  initialise_heat();
  check_stiff_time_step();
  neighbors_.set_skin(neighbor_skin(scenario_));
}

// A saved state continues where it stopped: its particle order, pair list and
// forces are kept as they are (the last step's forces start the next step's
// half kick), and the neighbour list gets back the reference its skin test
// measures against, so the next rebuild comes at the same step. The state must
// be of this scenario: the same particles by id and material, the same bonds
// and walls, and forces without NaN.
void Engine::adopt(State state) {
  const State& fresh = state_;
  const size_t n = fresh.particles.size();
  auto refuse = [](const std::string& what) {
    throw SimulationError("the saved state does not belong to this scenario: " + what);
  };
  if (state.particles.size() != n)
    refuse(std::to_string(state.particles.size()) + " particles, the scenario has " + std::to_string(n));
  std::vector<uint16_t> material_of_id(n, UINT16_MAX);
  for (size_t k = 0; k < n; ++k) {
    const uint32_t id = state.particles.id[k];
    if (id >= n || material_of_id[id] != UINT16_MAX)
      refuse("particle id " + std::to_string(id) + " out of range or twice");
    material_of_id[id] = state.particles.material[k];
  }
  for (size_t id = 0; id < n; ++id)
    if (material_of_id[id] != fresh.particles.material[id])
      refuse("particle " + std::to_string(id) + " has another material");
  if (state.bonds.size() != fresh.bonds.size()) refuse("another number of bonds");
  if (state.walls.size() != fresh.walls.size() || state.tools.size() != fresh.tools.size())
    refuse("another number of walls or tools");
  if (state.pairs.with_heat != fresh.pairs.with_heat) refuse("heat conduction is on in one and off in the other");
  Continuation& from = state.continuation;
  const size_t walls = fresh.walls.size(), surfaces = walls + fresh.tools.size();
  if (!state.has_continuation())
    refuse("it has no continuation (the neighbour list's reference state): a version 1 state file");
  // A file holds the walls' ranges; another engine's state the tools' too.
  if (from.reference_radius.size() != n ||
      (from.surface_range.size() != walls && from.surface_range.size() != surfaces) ||
      from.surface_range_valid.size() != from.surface_range.size())
    refuse("its continuation data are of another size");
  // Tools keep no range across a resume: their first pass visits their
  // window (a state file's holds every particle), a superset of the last range.
  from.surface_range.resize(surfaces);
  from.surface_range_valid.resize(walls);
  from.surface_range_valid.resize(surfaces, 0);
  // Files before version 5 lack the bonds' rest lengths; only the libes
  // reading uses them (the others never read them, so any value resumes them
  // bit for bit: the current length).
  if (state.bonds.rest_length.size() != state.bonds.size()) {
    for (size_t cell = 0; cell < model_.materials() * model_.materials(); ++cell)
      if (model_.bond_law(cell).reading == BondReading::libes)
        refuse("its bonds have no rest lengths (a state file before version 5), which the libes reading needs");
    BondArrays& b = state.bonds;
    b.rest_length.resize(b.size());
    for (size_t k = 0; k < b.size(); ++k)
      b.rest_length[k] = norm(separation(state.particles.position[b.i[k]], state.particles.position[b.j[k]], b.shift[k],
                                         scenario_.box_x, scenario_.box_y));
  }
  state_ = std::move(state);
  enable_plastic_histories();  // a file has EEPA's part only when some contact has one
  neighbors_.restore(state_);
  refresh_bonds(false);
  zones_stale_ = true;
  // The state's results are the file's record of its last force pass.
  pair_max_normal_force_ = 0.0;
  for (size_t k = 0; k < state_.pairs.size(); ++k)
    pair_max_normal_force_ =
        std::max(pair_max_normal_force_, pair_normal_force(state_, k, scenario_.box_x, scenario_.box_y));
}

int64_t Engine::total_steps() const { return run_steps(scenario_, dt_); }

void Engine::set_model(Model model) {
  if (model.materials() != model_.materials())
    throw SimulationError("a model of " + std::to_string(model.materials()) + " materials for a scenario of " +
                          std::to_string(model_.materials()));
  model_ = std::move(model);
  enable_plastic_histories();
}

void Engine::set_radii(const std::vector<double>& radius_by_index) {
  ParticleArrays& p = state_.particles;
  for (size_t k = 0; k < p.size(); ++k)
    set_solid_sphere(p, k, radius_by_index[k], scenario_.materials[p.material[k]].density);
}

// One step of velocity Verlet. While profiling (caldem bench --profile on),
// the wall-clock time of each stage is added to stage_seconds_.
void Engine::step() {
  using clock = std::chrono::steady_clock;
  clock::time_point mark;
  if (profiling_) mark = clock::now();
  auto lap = [&](double StageSeconds::*stage) {
    if (!profiling_) return;
    const auto now = clock::now();
    stage_seconds_.*stage += std::chrono::duration<double>(now - mark).count();
    mark = now;
  };
  half_kick_and_drift();
  move_walls();
  lap(&StageSeconds::integrate);
  update_neighbors();
  lap(&StageSeconds::neighbors);
  pair_forces();
  lap(&StageSeconds::pairs);
  bond_forces();
  lap(&StageSeconds::bonds);
  finish_forces(true);  // gather, walls, tools, second half kick
  lap(&StageSeconds::finish);
  if (heat_) heat_conduction();
  lap(&StageSeconds::heat);
  state_.time += dt_;
  ++state_.step;
  check_state();
  lap(&StageSeconds::checks);
}

void Engine::compute_forces() {
  pair_forces();
  bond_forces();
  finish_forces(false);
}

}  // namespace caldem
