#include "core/engine/engine.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>

#include <omp.h>

#include "core/engine/parallel.h"
#include "core/engine/time_step.h"
#include "core/geometry/wall.h"
#include "core/math/flags.h"

namespace caldem {

namespace {

// Fixed blocks of particles, the unit of the per-step loops of the step's
// mechanics (the drift, the pairs and bonds the particles own, the gather and
// kick) and of the force pass's zones (Engine::derive_zones): sums over them
// do not depend on the thread count, and each thread's share of the bed is a
// list of blocks (derive_shares), the same in each of these loops, so a
// particle's data stay with one core. A block owns about 550 Verlet pairs in
// a dense bed; ~80 blocks at N = 10^4, so in the loops other than the force
// pass a thread delayed by the system leaves its share to the other, and a
// block holds every pair its particles own. 128 rather than 256: at the
// end of each loop one thread waits for the other's last block, and on two
// threads at 10^4 a step took 3-4 % less time with the smaller blocks (1 %
// more on one thread; docs/performance.md, session 14).
constexpr size_t kBlock = 128;
constexpr size_t kBatch = 64;  // touching pairs per vectorised batch of the force loop
// The force pass's zones (Engine::derive_zones): slabs at least this many pair
// reaches wide, at most this many. A pair across two zones costs what every
// pair did before zones (its result stored and gathered), and more zones have
// more of them: on the peer bed (reach 14 um) two zones instead of six took
// 0.95 of the time on one thread and 0.99 on two at N = 10^4 (16 % of the
// pairs crossed with six); at 10^5 six instead of eighteen took 0.94 on one
// and two, and two instead of six 0.996 on one and 0.964 on two (A B B A,
// docs/performance.md, session 17). With 24 reaches both beds have two zones
// and a bed of 10^6 particles ten.
constexpr double kZoneReaches = 24.0;
constexpr size_t kMaxZones = 64;
constexpr uint32_t kNoSlot = UINT32_MAX;  // a pair within one zone has no cross slot

// Beds whose pair arrays outgrow a last-level cache (one CCD's 32 MB L3 on
// the project machine) stream them from memory each step; there the pair loop
// asks for the first kPrefetchPairs pairs of the zone's next block before it
// starts on a block (a block owns about 550). At 10^5 particles (38 MB of
// pair arrays then, with the results) a step took 0.96-0.98 of the time on 1
// and 2 threads; at 10^4 the same requests cost 1-2 % and at 3 * 10^4
// nothing (docs/performance.md, session 14). Since the zones the arrays are
// 35 bytes a pair, 15 MB at 10^5, where the requests change nothing (session 17).
constexpr size_t kPrefetchPairs = 512;
constexpr size_t kPrefetchAboveBytes = size_t{32} << 20;
// A batch's j ends lie up to a cell layer away (neighbor_list.h): where the
// particles' positions, velocities and spins outgrow a core's L2, and on more
// than one thread (j's lines then often come from the other core), each
// batch asks for its j's velocity and spin and its springs before it fills
// its lanes. A B B A (docs/performance.md, session 17): at 10^5 (7 MB of
// those arrays) 0.962 of the time on 1 thread and 0.947 on 2; at 10^4
// (0.7 MB) 1.02-1.026 on 1 thread and 0.98-0.97 on 2.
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

// Deterministic sum of f(k) over k < n: partial sums over fixed blocks in
// parallel, then the blocks in order.
template <class F>
double block_sum(size_t n, std::vector<double>& scratch, F&& f) {
  const size_t blocks = (n + kBlock - 1) / kBlock;
  scratch.resize(blocks);
#pragma omp parallel for schedule(static) if(n >= kParallelMinimum)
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
// The loop stays scalar. Without AVX-512 GCC 12 would build each vector from
// scalar loads with inserts and extracts (its tuning for Zen takes AVX2
// gathers as slow, and forcing them was slower still): on a Zen 3 a step took
// 0.956 of the time on 1 thread and 0.968 on 2 with the scalar loop (N = 10^4,
// docs/performance.md, session 16). With AVX-512 it vectorised with gathers
// of the positions, and on the project's Zen 5 the scalar loop was faster too:
// in turns, 1.06x on 1 thread and 1.07x on 2 at N = 10^4, 1.07x on 2 at 10^5
// (session 19). The flags are the same either way.
__attribute__((optimize("no-tree-vectorize"))) uint8_t overlap_test(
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

double param(const std::map<std::string, double>& p, const char* name) { return p.at(name); }
double param_or(const std::map<std::string, double>& p, const char* name, double fallback) {
  const auto it = p.find(name);
  return it == p.end() ? fallback : it->second;
}

HertzMindlinInput hertz_mindlin_input(const ContactSpec& spec) {
  return {param(spec.params, "restitution"), param(spec.params, "friction"),
          param(spec.params, "rolling_friction")};
}

EepaInput eepa_input(const ContactSpec& spec) {
  const auto& p = spec.params;
  EepaInput in;
  in.restitution = param(p, "restitution");
  in.friction = param(p, "friction");
  in.rolling_friction = param(p, "rolling_friction");
  in.exponent = param(p, "exponent");
  in.plasticity_ratio = param(p, "plasticity_ratio");
  in.pull_off_force = param(p, "pull_off_force");
  in.surface_energy = param(p, "surface_energy");
  in.tensile_exponent = param(p, "tensile_exponent");
  in.tangential_stiffness_multiplier = param(p, "tangential_stiffness_multiplier");
  in.adhesive_stiffness = param(p, "adhesive_stiffness");
  in.linear_stiffness_factor = param_or(p, "linear_stiffness_factor", in.linear_stiffness_factor);
  return in;
}

BondParams bond_params(const ContactSpec& spec) {
  const auto& p = spec.bond_params;
  BondParams b;
  b.normal_stiffness = param(p, "normal_stiffness");
  b.shear_stiffness = param(p, "shear_stiffness");
  b.tensile_strength = param(p, "tensile_strength");
  b.shear_strength = param(p, "shear_strength");
  b.damping = param(p, "damping");
  b.conductivity = param(p, "conductivity");
  b.disk_radius = param_or(p, "radius", 0.0);
  return b;
}

// Contact conductance of two spheres touching over a circle of radius a,
// Batchelor and O'Brien 1977: H = 2 k a, with k the harmonic mean of the
// two conductivities (the thermal paper of 2024 gives no formula of its own).
inline double contact_conductance(double k_i, double k_j, double contact_radius) {
  if (k_i <= 0.0 || k_j <= 0.0) return 0.0;
  return 2.0 * (2.0 * k_i * k_j / (k_i + k_j)) * contact_radius;
}

}  // namespace

Engine::Engine(Scenario scenario) : scenario_(std::move(scenario)) {
  set_up();
  release_scenario_lists();
  neighbors_.rebuild(state_, scenario_.box_x, scenario_.box_y);
  refresh_bonds(true);
  compute_forces();
}

Engine::Engine(Scenario scenario, State state, const EngineContinuation& from) : scenario_(std::move(scenario)) {
  set_up();
  release_scenario_lists();
  adopt(std::move(state), from);
}

// With an EEPA law the contact histories carry EEPA's part (HistoryArrays),
// from then on.
void Engine::enable_eepa_histories() {
  if (!any_eepa_) return;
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
  if (scenario_.particles.empty()) throw SimulationError("the scenario has no particles");
  material_used_.assign(scenario_.materials.size(), 0);
  initial_bed_top_ = 0.0;
  for (size_t k = 0; k < scenario_.particles.size(); ++k) {
    const ParticleInit& p = scenario_.particles[k];
    if (p.material < 0 || static_cast<size_t>(p.material) >= material_used_.size())
      throw SimulationError("particle " + std::to_string(k) + " has material " + std::to_string(p.material) +
                            "; the scenario has " + std::to_string(material_used_.size()) + " materials");
    material_used_[p.material] = 1;
    initial_bed_top_ = std::max(initial_bed_top_, p.position.z + p.radius);
  }
  dt_ = resolve_time_step(scenario_);
  derive_contact_tables();
  initialise_particles();
  initialise_bonds();
  initialise_heat();
  check_stiff_time_step();
  double d_min = INFINITY;
  for (double r : state_.particles.radius) d_min = std::min(d_min, 2.0 * r);
  neighbors_.set_skin(scenario_.neighbor_skin > 0.0 ? scenario_.neighbor_skin : 0.25 * d_min);
}

// A saved state continues where it stopped: its particle order, pair list and
// forces are kept as they are (the last step's forces start the next step's
// half kick), and the neighbour list gets back the reference its skin test
// measures against, so the next rebuild comes at the same step. The state must
// be of this scenario: the same particles by id and material, the same bonds
// and walls, and forces without NaN.
void Engine::adopt(State state, const EngineContinuation& from) {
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
    if (id >= n || material_of_id[id] != UINT16_MAX) refuse("particle id " + std::to_string(id) + " out of range or twice");
    material_of_id[id] = state.particles.material[k];
  }
  for (size_t id = 0; id < n; ++id)
    if (material_of_id[id] != fresh.particles.material[id]) refuse("particle " + std::to_string(id) + " has another material");
  if (state.bonds.size() != fresh.bonds.size()) refuse("another number of bonds");
  if (state.walls.size() != fresh.walls.size() || state.tools.size() != fresh.tools.size())
    refuse("another number of walls or tools");
  if (state.pairs.with_heat != fresh.pairs.with_heat) refuse("heat conduction is on in one and off in the other");
  if (from.reference_position.size() != n || from.wall_range.size() != fresh.walls.size() ||
      from.wall_range_valid.size() != fresh.walls.size())
    refuse("its continuation data are of another size");
  state_ = std::move(state);
  enable_eepa_histories();  // a file has EEPA's part only when some contact has one
  neighbors_.restore(from, state_);
  refresh_bonds(false);
  zones_stale_ = true;
  for (size_t w = 0; w < state_.walls.size(); ++w) {
    surface_range_[w] = {static_cast<size_t>(from.wall_range[w][0]), static_cast<size_t>(from.wall_range[w][1])};
    surface_range_valid_[w] = from.wall_range_valid[w];
  }
  // Tools keep no range in the continuation: their first pass visits their
  // window (a state file's holds every particle), a superset of the last range.
  std::fill(surface_range_valid_.begin() + static_cast<std::ptrdiff_t>(state_.walls.size()), surface_range_valid_.end(), 0);
  rebuild_due_ = from.rebuild_due != 0;
  // The state's results are the file's record of its last force pass.
  pair_max_normal_force_ = 0.0;
  for (size_t k = 0; k < state_.pairs.size(); ++k)
    pair_max_normal_force_ =
        std::max(pair_max_normal_force_, pair_normal_force(state_, k, scenario_.box_x, scenario_.box_y));
}

EngineContinuation Engine::continuation() const {
  EngineContinuation out;
  neighbors_.save(out);
  for (size_t w = 0; w < state_.walls.size(); ++w) {
    out.wall_range.push_back({surface_range_[w][0], surface_range_[w][1]});
    out.wall_range_valid.push_back(surface_range_valid_[w]);
  }
  out.rebuild_due = rebuild_due_ ? 1 : 0;
  return out;
}

int64_t Engine::total_steps() const {
  if (scenario_.run.steps > 0) return scenario_.run.steps;
  return static_cast<int64_t>(std::ceil(scenario_.run.time / dt_ - 1e-9));
}

void Engine::derive_contact_tables() {
  n_materials_ = scenario_.materials.size();
  const size_t cells = n_materials_ * n_materials_;
  law_kind_.assign(cells, LawKind::hertz_mindlin);
  hertz_mindlin_.assign(cells, HertzMindlinParams{});
  eepa_.assign(cells, EepaParams{});
  bond_laws_.assign(cells, BondParams{});
  bond_law_defined_.assign(cells, 0);
  bool any_eepa = false, any_hertz = false;
  for (const ContactSpec& c : scenario_.contacts) {
    const Material& a = scenario_.materials[c.material_a];
    const Material& b = scenario_.materials[c.material_b];
    for (const size_t k : {law_index(c.material_a, c.material_b), law_index(c.material_b, c.material_a)}) {
      if (c.model == "eepa") {
        law_kind_[k] = LawKind::eepa;
        eepa_[k] = derive_eepa(a, b, eepa_input(c));
        any_eepa = true;
      } else {
        law_kind_[k] = LawKind::hertz_mindlin;
        hertz_mindlin_[k] = derive_hertz_mindlin(a, b, hertz_mindlin_input(c));
        any_hertz = true;
      }
      if (!c.bond_model.empty()) {
        bond_laws_[k] = bond_params(c);
        bond_law_defined_[k] = 1;
      }
    }
  }
  single_law_ = !(any_eepa && any_hertz);
  any_eepa_ = any_eepa;
  eepa_half_whole_ = true;
  for (size_t k = 0; k < cells; ++k)
    eepa_half_whole_ = eepa_half_whole_ && (law_kind_[k] != LawKind::eepa || eepa_[k].half_whole);
  enable_eepa_histories();
  any_rolling_ = false;
  for (size_t k = 0; k < cells; ++k)
    any_rolling_ = any_rolling_ ||
                   (law_kind_[k] == LawKind::eepa ? eepa_[k].rolling_friction : hertz_mindlin_[k].rolling_friction) != 0.0;
  // Every pair of materials that can meet needs a law (the loader says which
  // key; a scenario built in code gets this message).
  std::vector<uint8_t> defined(cells, 0);
  for (const ContactSpec& c : scenario_.contacts)
    defined[law_index(c.material_a, c.material_b)] = defined[law_index(c.material_b, c.material_a)] = 1;
  const std::vector<uint8_t>& used = material_used_;
  auto require = [&](int a, int b) {
    if (!defined[law_index(a, b)])
      throw SimulationError("no contact law for the pair [" + scenario_.materials[a].name + ", " +
                            scenario_.materials[b].name + "]");
  };
  for (size_t a = 0; a < n_materials_; ++a) {
    if (!used[a]) continue;
    for (size_t b = 0; b < n_materials_; ++b)
      if (used[b]) require(static_cast<int>(a), static_cast<int>(b));
    for (const WallSpec& w : scenario_.walls) require(static_cast<int>(a), w.material);
    for (const ToolSpec& t : scenario_.tools) require(static_cast<int>(a), t.material);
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
    state_.walls[w].history.with_eepa = any_eepa_;  // slots only once a pass covers them (finish_forces)
  }
  const size_t surfaces = scenario_.walls.size() + scenario_.tools.size();
  surface_range_.assign(surfaces, {0, 0});
  surface_range_valid_.assign(surfaces, 0);
  surface_visit_.assign(surfaces, {0, 0});
  state_.tools.resize(scenario_.tools.size());
  for (size_t t = 0; t < scenario_.tools.size(); ++t) {
    const ToolSpec& tool = scenario_.tools[t];
    state_.tools[t].z = tool.kind == ToolSpec::Kind::roll ? tool.axis_x : tool.z;
    state_.tools[t].history.with_eepa = any_eepa_;
  }
}

// Bonds start load-free at the separation they have, across the nearest
// periodic image.
void Engine::initialise_bonds() {
  BondArrays& b = state_.bonds;
  const size_t m = scenario_.bonds.size();
  const size_t n = scenario_.particles.size();
  b.i.resize(m);
  b.j.resize(m);
  b.image_shift.resize(m);
  b.shift.resize(m);
  b.radius.resize(m);
  b.law.resize(m);
  b.intact.assign(m, 1);
  b.load.assign(m, BondLoad{});
  for (size_t k = 0; k < m; ++k) {
    const BondInit& init = scenario_.bonds[k];
    if (init.a >= n || init.b >= n || init.a == init.b)
      throw SimulationError("bond " + std::to_string(k) + " joins particles " + std::to_string(init.a) + " and " +
                            std::to_string(init.b) + ", which do not exist or are the same");
    // Before the first rebuild a particle's index is its id.
    const uint32_t a = std::min(init.a, init.b), c = std::max(init.a, init.b);
    b.i[k] = a;
    b.j[k] = c;
    const Vec3 d = scenario_.particles[c].position - scenario_.particles[a].position;
    const double wx = -std::round(d.x / scenario_.box_x), wy = -std::round(d.y / scenario_.box_y);
    if (std::abs(wx) > 100.0 || std::abs(wy) > 100.0)
      throw SimulationError("bond " + std::to_string(k) + " joins particles " + std::to_string(a) + " and " +
                            std::to_string(c) + ", which are more than 100 periodic cells apart");
    b.image_shift[k] = {static_cast<int8_t>(wx), static_cast<int8_t>(wy)};
    const int ma = scenario_.particles[a].material, mb = scenario_.particles[c].material;
    b.law[k] = static_cast<uint16_t>(law_index(ma, mb));
    if (!bond_law_defined_[b.law[k]])
      throw SimulationError("bonds join " + scenario_.materials[ma].name + " and " + scenario_.materials[mb].name +
                            " but their contact entry has no 'bond' law");
    const double disk = bond_laws_[b.law[k]].disk_radius;
    b.radius[k] = disk > 0.0 ? disk : init.radius;
  }
}

void Engine::initialise_heat() {
  heat_ = scenario_.thermal.enabled;
  state_.pairs.with_heat = heat_;
  if (!heat_) return;
  ParticleArrays& p = state_.particles;
  p.temperature.assign(p.size(), 0.0);
  p.temperature_held.assign(p.size(), 0);
  for (size_t k = 0; k < p.size(); ++k) {
    const Material& mat = scenario_.materials[p.material[k]];
    if (!(mat.heat_capacity > 0.0))
      throw SimulationError("heat conduction needs heat_capacity for material " + mat.name);
    p.temperature[k] = scenario_.thermal.initial_temperature;
    p.temperature_held[k] = 0;
    for (size_t f = 0; f < scenario_.thermal.fixed.size(); ++f) {
      const ThermalSpec::Fixed& fx = scenario_.thermal.fixed[f];
      const Vec3& x = p.position[k];
      if (x.x >= fx.x_min && x.x <= fx.x_max && x.z >= fx.z_min && x.z <= fx.z_max) {
        p.temperature_held[k] = static_cast<uint8_t>(f + 1);
        p.temperature[k] = fx.temperature;
      }
    }
  }
  state_.bonds.heat_flow.assign(state_.bonds.size(), 0.0);
  for (WallState& w : state_.walls) {
    w.with_heat = true;
    w.heat_on_particle.assign(w.slot_count(), 0.0);
  }
}

// The Rayleigh step covers Hertz contacts; stiff bonds and conductive bonds
// have their own limits. Velocity Verlet needs omega dt < 2; caldem asks for
// omega dt <= 0.5 (12 steps per period) so that the oscillation is resolved.
// Explicit heat conduction needs dt <= C_i / sum H_i at every particle.
void Engine::check_stiff_time_step() const {
  const BondArrays& b = state_.bonds;
  const ParticleArrays& p = state_.particles;
  double omega_max = 0.0;
  size_t worst = 0;
  std::vector<double> conductance(heat_ ? p.size() : 0, 0.0);
  for (size_t k = 0; k < b.size(); ++k) {
    // Bonds are stored in scenario order before the first rebuild: index = id.
    const uint32_t i = b.i[k], j = b.j[k];
    const BondParams& law = bond_laws_[b.law[k]];
    const double r = b.radius[k];
    const double area = std::numbers::pi * r * r, inertia = 0.25 * std::numbers::pi * r * r * r * r;
    const double m_star = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
    const double i_star = 1.0 / (p.inv_inertia[i] + p.inv_inertia[j]);
    const double k_lin = std::max(law.normal_stiffness, law.shear_stiffness) * area;
    const double k_rot = std::max(law.normal_stiffness * inertia, law.shear_stiffness * 2.0 * inertia);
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
    s << "unstable time step " << dt_ << " s for the bonds: bond " << worst << " (particles " << b.i[worst]
      << " and " << b.j[worst] << ") oscillates with omega = " << omega_max << " rad/s; use a time step of at most "
      << 0.5 / omega_max << " s (time_step or a smaller rayleigh_fraction)";
    throw SimulationError(s.str());
  }
  for (size_t k = 0; k < conductance.size(); ++k) {
    if (conductance[k] <= 0.0) continue;
    const double capacity = scenario_.materials[p.material[k]].heat_capacity / p.inv_mass[k];
    if (dt_ > capacity / conductance[k]) {
      std::ostringstream s;
      s << "unstable time step " << dt_ << " s for heat conduction: particle " << p.id[k] << " has a thermal time "
        << capacity / conductance[k] << " s through its bonds (raise heat_capacity or lower the time step)";
      throw SimulationError(s.str());
    }
  }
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

// Room for `entries` in every thread's list and flag buffers (they only grow,
// so once the lists have reached their working size nothing is allocated).
void Engine::reserve_thread_lists(size_t entries) {
  const size_t team = static_cast<size_t>(omp_get_max_threads());
  if (thread_lists_.size() < team) thread_lists_.resize(team), thread_flags_.resize(team);
  for (size_t t = 0; t < team; ++t) {
    if (thread_lists_[t].size() < entries) thread_lists_[t].resize(entries);
    if (thread_flags_[t].size() < entries) thread_flags_[t].resize(entries);
  }
}

// The team that a `#pragma omp parallel if(n >= kParallelMinimum)` region gets.
int Engine::team_size() const { return state_.particles.size() >= kParallelMinimum ? omp_get_max_threads() : 1; }

// The chunk queue for a loop over the particles' blocks, for that team: each
// thread its share (derive_shares), or one thread all blocks in order.
void Engine::reset_blocks() {
  const size_t n = state_.particles.size(), blocks = (n + kBlock - 1) / kBlock;
  const int threads = team_size();
  if (threads == 1) {
    chunk_queue_.reset(blocks, 1);
    return;
  }
  derive_zones_and_shares(threads);
  chunk_queue_.reset(zone_blocks_.data(), share_start_.data(), threads);
}

// The zone queue for a pass over the zones (the pairs', the bonds'), for the
// team of team_size(): each thread its own run of zones first. Returns the
// team's size.
int Engine::reset_zones() {
  const int threads = team_size();
  derive_zones_and_shares(threads);
  zone_queue_.reset(zones_, threads);
  return threads;
}

// The zones of the force pass: slabs of the periodic cell's width, y in
// [z, z + 1) * L_y / zones, each a list of the blocks whose particles' mean y
// lies in it, in block order (a block whose mean is not a number goes to zone
// 0). One thread evaluates a zone's pairs, in pair order, and adds each
// pair's force and torque to both its particles as it goes, when both are
// in the zone; a cross pair, whose j is in another zone, leaves j's end in its
// cross slot, which the gather adds after every zone is done. So every sum has
// the same order whichever thread runs a zone, and a pair's results are not
// stored and read back: at N = 10^5 a step takes 0.74-0.77 of the time it
// took with every result stored and gathered, on 1 and 2 threads (in turns;
// 0.90-1.0 at 10^4, where the results stayed in the caches;
// docs/performance.md, session 17).
// The number of zones depends on the bed only, never on the thread count
// (the bits would): an even number of slabs at least kZoneReaches pair reaches
// wide, two at the least (one below kParallelMinimum particles, which run on
// one thread), at most kMaxZones. So the pass runs on at most that many
// threads: two up to a bed 48 reaches wide (1.3 mm on the peer bed). The particles are in cell order
// (neighbor_list.h): bands of cell layers, each band the front half of the
// width (y < L_y / 2), then the back half, so a zone is one run of memory per
// band. Slabs meet at vertical planes; a particle's partners reach a cell
// layer up and down (a layer is about 2200 particles at N = 10^4 and 19 000
// at 10^5), and cuts between layers would make several times as many pairs
// cross (bench/cut_coherence, docs/performance.md, session 11).
// Derived after a rebuild re-sorted the particles or a state was adopted;
// allocates only when the bed's arrays grow.
void Engine::derive_zones() {
  const ParticleArrays& p = state_.particles;
  const PairArrays& pairs = state_.pairs;
  const size_t n = p.size(), m = pairs.size(), blocks = (n + kBlock - 1) / kBlock;
  const double ly = scenario_.box_y;
  zones_ = 1;
  if (n >= kParallelMinimum) {
    double pairs_of_slabs = std::floor(ly / (2.0 * kZoneReaches * neighbors_.pair_reach()));
    if (!(pairs_of_slabs >= 1.0)) pairs_of_slabs = 1.0;  // also NaN
    zones_ = 2 * static_cast<size_t>(std::min(pairs_of_slabs, kMaxZones / 2.0));
  }
  block_zone_.resize(blocks);
  for (size_t b = 0; b < blocks; ++b) {
    const size_t begin = b * kBlock, end = std::min(n, begin + kBlock);
    double y = 0.0;
    for (size_t k = begin; k < end; ++k) y += p.position[k].y;
    const double slab = std::floor(y / static_cast<double>(end - begin) / ly * static_cast<double>(zones_));
    block_zone_[b] = slab >= 1.0 ? static_cast<uint32_t>(std::min(slab, zones_ - 1.0)) : 0;  // NaN: 0
  }
  // Blocks by zone, in block order (a counting sort; each start is moved on
  // as its run fills, then every start back by one run).
  auto restore_starts = [](std::vector<uint32_t>& start) {
    std::copy_backward(start.begin(), start.end() - 1, start.end());
    start[0] = 0;
  };
  count_starts(block_zone_, zones_, zone_start_);
  zone_blocks_.resize(blocks);
  for (size_t b = 0; b < blocks; ++b) zone_blocks_[zone_start_[block_zone_[b]]++] = static_cast<uint32_t>(b);
  restore_starts(zone_start_);
  // The cross slots, grouped by j: its cross pairs in pair order, then its
  // intact cross bonds in bond order, the same way (a slot array holds each
  // pair's or bond's j, or kNoSlot, until the slots are set).
  const BondArrays& bonds = state_.bonds;
  const size_t m_bonds = bonds.size();
  resize_with_headroom(cross_slot_, m);
  resize_with_headroom(bond_cross_slot_, m_bonds);
  cross_start_.assign(n + 1, 0);
  auto mark = [&](uint32_t i, uint32_t j, bool live, uint32_t& slot) {
    const bool cross = live && block_zone_[i / kBlock] != block_zone_[j / kBlock];
    slot = cross ? j : kNoSlot;
    if (cross) ++cross_start_[j + 1];
  };
  for (size_t k = 0; k < m; ++k) mark(pairs.i[k], pairs.j[k], true, cross_slot_[k]);
  for (size_t k = 0; k < m_bonds; ++k) mark(bonds.i[k], bonds.j[k], bonds.intact[k] != 0, bond_cross_slot_[k]);
  for (size_t k = 0; k < n; ++k) cross_start_[k + 1] += cross_start_[k];
  for (size_t k = 0; k < m; ++k)
    if (cross_slot_[k] != kNoSlot) cross_slot_[k] = cross_start_[cross_slot_[k]]++;
  for (size_t k = 0; k < m_bonds; ++k)
    if (bond_cross_slot_[k] != kNoSlot) bond_cross_slot_[k] = cross_start_[bond_cross_slot_[k]]++;
  restore_starts(cross_start_);
  cross_force_.clear();  // every slot zero: a new list, none of whose results is in it yet
  resize_with_headroom(cross_force_, cross_start_[n]);
  zones_stale_ = false;
  share_threads_ = 0;
}

// Each thread's share of the bed, for the loops over the particles' blocks
// and the force pass's zones: thread t takes zones [t, t + 1) * zones /
// threads, a slab of the width, and every loop gives it the same blocks, so
// its particles' data stay in its core's cache. Shares of whole layers would
// meet at a horizontal cut, and 24 % of the particles have a partner a layer
// away; slabs meet at two vertical planes: 15 % at 10^4 and 4 % at 10^5
// (bench/cut_coherence, docs/performance.md, session 11). With more threads
// than zones some threads have no share of their own and take what is left.
// The zones when stale, and the shares of a team of `threads` when it is new.
void Engine::derive_zones_and_shares(int threads) {
  if (zones_stale_) derive_zones();
  if (threads > 1 && share_threads_ != threads) derive_shares(threads);
}

void Engine::derive_shares(int threads) {
  share_start_.resize(static_cast<size_t>(threads) + 1);
  for (int t = 0; t <= threads; ++t) share_start_[t] = zone_start_[zones_ * static_cast<size_t>(t) / threads];
  share_threads_ = threads;
}

// The first half kick and the drift, and in the same pass the largest
// displacement and radius growth since the last neighbour rebuild.
void Engine::half_kick_and_drift() {
  ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  const double h = 0.5 * dt_;
  const bool have_reference = neighbors_.reference_positions().size() == n;
  const Vec3* reference = neighbors_.reference_positions().data();
  const double* reference_radius = neighbors_.reference_radii().data();
  double max_d2 = 0.0, max_growth = 0.0;
  reset_blocks();
#pragma omp parallel if(n >= kParallelMinimum) reduction(max : max_d2, max_growth)
  {
    ChunkQueue::Cursor cursor(omp_get_thread_num());
    for (size_t c; chunk_queue_.take(cursor, c);) {
      const size_t end = std::min(n, (c + 1) * kBlock);
      for (size_t k = c * kBlock; k < end; ++k) {
        p.velocity[k] += (h * p.inv_mass[k]) * p.force[k];
        p.angular_velocity[k] += (h * p.inv_inertia[k]) * p.torque[k];
        p.position[k] += dt_ * p.velocity[k];
        if (have_reference) {
          max_d2 = std::max(max_d2, norm2(p.position[k] - reference[k]));
          max_growth = std::max(max_growth, p.radius[k] - reference_radius[k]);
        }
      }
    }
  }
  rebuild_due_ = !have_reference || neighbors_.exceeds_skin(max_d2, max_growth);
}

// A wall or tool whose last stage ends in this step ends a process
// (process/process.h: process_done), whose outputs are then written: the
// step keeps its pairs' results whatever keep_pair_results() says.
void Engine::move_walls() {
  motion_ended_ = false;
  auto advance = [this](const std::vector<WallStage>& stages, WallState& surface) {
    const bool done = wall_motion_done(stages, surface);
    advance_wall(stages, surface, state_.step, state_.time, dt_);
    motion_ended_ = motion_ended_ || (!done && wall_motion_done(stages, surface));
  };
  for (size_t w = 0; w < scenario_.walls.size(); ++w) advance(scenario_.walls[w].stages, state_.walls[w]);
  for (size_t t = 0; t < scenario_.tools.size(); ++t) advance(scenario_.tool_stages[t], state_.tools[t]);
}

void Engine::update_neighbors() {
  if (!rebuild_due_) return;
  rebuild_due_ = false;
  neighbors_.rebuild(state_, scenario_.box_x, scenario_.box_y);
  std::fill(surface_range_valid_.begin(), surface_range_valid_.end(), 0);
  zones_stale_ = true;
  refresh_bonds(true);
}

// After a rebuild re-sorted the particles (`resorted`) or a saved state was
// adopted: the bonds' ends get their new indices, their wrapped image shift
// (w = s - image_i + image_j, neighbor_list.h) and owner order (a stable
// counting sort by i: the bonds of a particle keep their order), and the
// per-particle ranges of the bond pass (owned) and the gather (partners).
void Engine::refresh_bonds(bool resorted) {
  BondArrays& b = state_.bonds;
  const ParticleArrays& p = state_.particles;
  const size_t n = p.size(), m = b.size();
  if (m == 0) return;
  bond_scratch_.resize(n);
  if (resorted) {
    const std::vector<uint32_t>& order = neighbors_.last_order();
    for (size_t k = 0; k < n; ++k) bond_scratch_[order[k]] = static_cast<uint32_t>(k);
    for (size_t k = 0; k < m; ++k) {
      b.i[k] = bond_scratch_[b.i[k]];
      b.j[k] = bond_scratch_[b.j[k]];
    }
  }
  count_starts(b.i, n, bond_owned_start_);
  resize_with_headroom(bond_cross_slot_, m);
  if (!std::is_sorted(b.i.begin(), b.i.end())) {
    // The order of the sort, in the cross slots' memory until derive_zones
    // sets them (the zones are stale after a re-sort or an adoption).
    std::copy(bond_owned_start_.begin(), bond_owned_start_.end() - 1, bond_scratch_.begin());
    for (size_t k = 0; k < m; ++k) bond_cross_slot_[bond_scratch_[b.i[k]]++] = static_cast<uint32_t>(k);
    state_.permute_bonds(bond_cross_slot_, resorted);
  }
  for (size_t k = 0; k < m; ++k)
    b.shift[k] = {static_cast<int8_t>(b.image_shift[k][0] - p.image[b.i[k]][0] + p.image[b.j[k]][0]),
                  static_cast<int8_t>(b.image_shift[k][1] - p.image[b.i[k]][1] + p.image[b.j[k]][1])};
  if (heat_) {  // the bonds of each j, for the heat flows' far ends
    count_starts(b.j, n, bond_partner_start_);
    resize_with_headroom(bond_partners_, m);
    std::copy(bond_partner_start_.begin(), bond_partner_start_.end() - 1, bond_scratch_.begin());
    for (size_t k = 0; k < m; ++k) bond_partners_[bond_scratch_[b.j[k]]++] = static_cast<uint32_t>(k);
  }
  bond_chunk_max_ = 0;
  for (size_t first = 0; first < n; first += kBlock)
    bond_chunk_max_ = std::max<size_t>(bond_chunk_max_, bond_owned_start_[std::min(n, first + kBlock)] -
                                                            bond_owned_start_[first]);
}

// The law on up to kBatch touching pairs of zone `zone`: their data are
// gathered into lanes (structure of arrays on the stack), the law runs in a
// loop over the lanes that the compiler vectorises (the laws are written
// without data-dependent branches), and the results are added to the
// particles (derive_zones). Returns the largest overlap less the allowed
// fraction of the smaller radius (check_state); raises max_fn to the largest
// normal force, -F_on_i . n (Diagnostics).
template <bool kOneLaw, bool kEepa, class Evaluate>
double Engine::pair_batch(const uint32_t* list, size_t count, uint32_t zone, Evaluate& evaluate_law, double& max_fn) {
  ParticleArrays& p = state_.particles;
  PairArrays& pairs = state_.pairs;
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  struct Lanes {
    double dx[kBatch], dy[kBatch], dz[kBatch], ri[kBatch], rj[kBatch], inv_m[kBatch];
    double vx[kBatch], vy[kBatch], vz[kBatch];             // v_j - v_i
    double wix[kBatch], wiy[kBatch], wiz[kBatch], wjx[kBatch], wjy[kBatch], wjz[kBatch];
    double sx[kBatch], sy[kBatch], sz[kBatch], pn[kBatch], ka[kBatch];  // history
    double fx[kBatch], fy[kBatch], fz[kBatch], tix[kBatch], tiy[kBatch], tiz[kBatch];
    double tjx[kBatch], tjy[kBatch], tjz[kBatch], excess[kBatch], fn[kBatch];
    uint32_t law[kBatch];
  } L;
  // The lines of j's velocity and spin and of the springs, asked for all at
  // once before the lanes are filled (prefetch_partners_); and, to be
  // written, the cross slots of the pairs whose j is in another zone: the
  // other core read them in its last gather, and the request to take them back
  // then overlaps the law's work instead of stalling the stores after it (on
  // two threads at 10^4 a step took 0.976 of the time, docs/performance.md,
  // session 19).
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
    const Vec3 d = pair_separation(p, pairs, k, lx, ly);
    L.dx[b] = d.x, L.dy[b] = d.y, L.dz[b] = d.z;
    L.ri[b] = p.radius[i];
    L.rj[b] = p.radius[j];
    L.inv_m[b] = p.inv_mass[i] + p.inv_mass[j];
    L.vx[b] = p.velocity[j].x - p.velocity[i].x;
    L.vy[b] = p.velocity[j].y - p.velocity[i].y;
    L.vz[b] = p.velocity[j].z - p.velocity[i].z;
    L.wix[b] = p.angular_velocity[i].x, L.wiy[b] = p.angular_velocity[i].y, L.wiz[b] = p.angular_velocity[i].z;
    L.wjx[b] = p.angular_velocity[j].x, L.wjy[b] = p.angular_velocity[j].y, L.wjz[b] = p.angular_velocity[j].z;
    const Vec3& spring = pairs.history.spring[k];
    L.sx[b] = spring.x, L.sy[b] = spring.y, L.sz[b] = spring.z;
    if constexpr (kEepa) {
      L.pn[b] = pairs.history.eepa[k].plastic_overlap_n;
      L.ka[b] = pairs.history.eepa[k].adhesive_stiffness;
    } else {
      L.pn[b] = L.ka[b] = 0.0;
    }
    if constexpr (!kOneLaw) L.law[b] = static_cast<uint32_t>(law_index(p.material[i], p.material[j]));
  }
  const double dt = dt_, limit = scenario_.checks.max_overlap_fraction;
  for (size_t b = 0; b < count; ++b) {
    const Vec3 d{L.dx[b], L.dy[b], L.dz[b]};
    const double ri = L.ri[b], rj = L.rj[b];
    const double r_sum = ri + rj;
    const double dist = std::sqrt(norm2(d));
    ContactKinematics c;
    c.normal = d * (1.0 / dist);
    c.overlap = r_sum - dist;
    c.arm_i = ri - 0.5 * c.overlap;
    c.arm_j = rj - 0.5 * c.overlap;
    const Vec3 w_i{L.wix[b], L.wiy[b], L.wiz[b]}, w_j{L.wjx[b], L.wjy[b], L.wjz[b]};
    // v_j - v_i at the contact point: (v_j - w_j x arm_j n) - (v_i + w_i x arm_i n).
    c.velocity = Vec3{L.vx[b], L.vy[b], L.vz[b]} - cross(w_j, c.arm_j * c.normal) - cross(w_i, c.arm_i * c.normal);
    c.spin = w_i - w_j;
    c.R_star = ri * rj / r_sum;
    c.m_star = 1.0 / L.inv_m[b];
    c.dt = dt;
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
  // Both ends' sums in list order (a zone's pairs are all evaluated by one
  // thread, in pair order); j's end in its cross slot when j is in another zone.
  double max_excess = -INFINITY;
  const bool keep = keeping_results_;
  const uint32_t* __restrict zone_of = block_zone_.data();
  for (size_t b = 0; b < count; ++b) {
    const uint32_t k = list[b], i = pairs.i[k], j = pairs.j[k];
    pairs.history.spring[k] = {L.sx[b], L.sy[b], L.sz[b]};
    if constexpr (kEepa) pairs.history.eepa[k] = {L.pn[b], L.ka[b]};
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
template <bool kOneLaw, bool kEepa, class Evaluate>
void Engine::pair_loop(Evaluate&& evaluate_law) {
  ParticleArrays& p = state_.particles;
  PairArrays& pairs = state_.pairs;
  const size_t n = p.size();
  const uint32_t* owned = neighbors_.owned_start().data();
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  keeping_results_ = keep_pair_results_ || motion_ended_;
  motion_ended_ = false;
  if (keeping_results_)
    pairs.clear_results();
  else
    pairs.drop_results();
  // Each thread lists the touching pairs of its chunk in its own buffers, of
  // the largest chunk's size (not one slot per pair: memory, issue 9).
  size_t largest = 0;
  for (size_t first = 0; first < n; first += kBlock)
    largest = std::max<size_t>(largest, owned[std::min(n, first + kBlock)] - owned[first]);
  reserve_thread_lists(largest);
  double max_excess = -INFINITY, max_fn = 0.0;
  const size_t m = pairs.size();
  const bool prefetch = m * kPairBytes > kPrefetchAboveBytes;
  const int threads = reset_zones();
  prefetch_partners_ = threads > 1 || n * 3 * sizeof(Vec3) > kPartnerPrefetchAboveBytes;
#pragma omp parallel if(n >= kParallelMinimum) reduction(max : max_excess, max_fn)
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
        // The overlap test, the releases (rare), then the list of touching pairs.
        if (overlap_test(pi, pj, &shift[0][0], &x[0].x, radius, touching, now, begin, end, lx, ly))
          for_each_release(touching, now, begin, end, [&pairs, slot, cross](size_t k) {
            pairs.clear_slots(k);
            if (slot[k] != kNoSlot) cross[slot[k]] = PairArrays::Force{};
          });
        std::memcpy(touching + begin, now, end - begin);
        const size_t count = compact_flags(now, end - begin, static_cast<uint32_t>(begin), list);
        for (size_t from = 0; from < count; from += kBatch)
          max_excess = std::max(max_excess, pair_batch<kOneLaw, kEepa>(list + from, std::min(kBatch, count - from),
                                                                        static_cast<uint32_t>(z), evaluate_law, max_fn));
      }
    }
  }
  pair_overlap_excess_ = max_excess;
  pair_max_normal_force_ = max_fn;
}

// The pair loop instantiated for the laws in use: with one material its law's
// constants are held in the loop (not looked up per pair), laws without
// rolling friction leave the rolling moment out (tangential.h), and EEPA
// laws whose exponents need no pow are evaluated without it and without a
// branch, so their loop vectorises (contact/eepa.h). The results are the same
// bits either way.
void Engine::pair_forces() {
  const bool one_law = n_materials_ == 1, eepa = any_eepa_;
  // One EEPA law without pow goes through the per-pair lookup as well: with
  // the exponents the same in every lane GCC 12 hoists the exponents'
  // comparisons out of the loop and then cannot vectorise the selects on them.
  auto eepa_run = [&]<bool kRolling, bool kHalfWhole>() {
    if (one_law && !kHalfWhole) {
      const EepaParams law = eepa_[0];
      pair_loop<true, true>(
          [law](const ContactKinematics& c, size_t, ContactHistory& h) { return evaluate<kRolling, kHalfWhole>(c, law, h); });
    } else {
      pair_loop<false, true>([this](const ContactKinematics& c, size_t law, ContactHistory& h) {
        return evaluate<kRolling, kHalfWhole>(c, eepa_[law], h);
      });
    }
  };
  auto run = [&]<bool kRolling>() {
    if (single_law_ && eepa && eepa_half_whole_) {
      eepa_run.template operator()<kRolling, true>();
    } else if (single_law_ && eepa) {
      eepa_run.template operator()<kRolling, false>();
    } else if (one_law) {
      const HertzMindlinParams law = hertz_mindlin_[0];
      pair_loop<true, false>([law](const ContactKinematics& c, size_t, ContactHistory& h) { return evaluate<kRolling>(c, law, h); });
    } else if (single_law_) {
      pair_loop<false, false>([this](const ContactKinematics& c, size_t law, ContactHistory& h) {
        return evaluate<kRolling>(c, hertz_mindlin_[law], h);
      });
    } else {
      pair_loop<false, true>([this](const ContactKinematics& c, size_t law, ContactHistory& h) {
        return law_kind_[law] == LawKind::eepa ? evaluate<kRolling>(c, eepa_[law], h)
                                               : evaluate<kRolling>(c, hertz_mindlin_[law], h);
      });
    }
  };
  if (any_rolling_)
    run.template operator()<true>();
  else
    run.template operator()<false>();
}

// Up to kBatch intact bonds: their data gathered into lanes, the law
// (bond/parallel_bond.h, written without data-dependent branches) in a loop
// over the lanes that the compiler vectorises, the results scattered back.
int Engine::bond_batch(const uint32_t* list, size_t count, uint32_t zone) {
  BondArrays& b = state_.bonds;
  ParticleArrays& p = state_.particles;
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  struct Lanes {
    double dx[kBatch], dy[kBatch], dz[kBatch], ri[kBatch], rj[kBatch], rb[kBatch];
    double vix[kBatch], viy[kBatch], viz[kBatch], vjx[kBatch], vjy[kBatch], vjz[kBatch];
    double wix[kBatch], wiy[kBatch], wiz[kBatch], wjx[kBatch], wjy[kBatch], wjz[kBatch];
    double fn[kBatch], tw[kBatch], sx[kBatch], sy[kBatch], sz[kBatch], mx[kBatch], my[kBatch], mz[kBatch];  // load
    double fx[kBatch], fy[kBatch], fz[kBatch], tix[kBatch], tiy[kBatch], tiz[kBatch];
    double tjx[kBatch], tjy[kBatch], tjz[kBatch], sigma_n[kBatch], sigma_t[kBatch];
    int broke[kBatch];
    uint32_t law[kBatch];
  } L;
  // A batch of a block's bonds, all intact, is one run of them.
  const bool run = list[count - 1] - list[0] == count - 1;
  // In a bed larger than the caches, the lines of j's position, velocity and
  // spin asked for all at once before the lanes are filled.
  if (prefetch_bond_partners_)
    for (size_t q = 0; q < count; ++q) {
      const uint32_t j = b.j[list[q]];
      prefetch_vec3(&p.position[j]);
      prefetch_vec3(&p.velocity[j]);
      prefetch_vec3(&p.angular_velocity[j]);
    }
  for (size_t q = 0; q < count; ++q) {
    const uint32_t k = list[q], i = b.i[k], j = b.j[k];
    const Vec3 d = separation(p.position[i], p.position[j], b.shift[k], lx, ly);
    L.dx[q] = d.x, L.dy[q] = d.y, L.dz[q] = d.z;
    L.ri[q] = p.radius[i], L.rj[q] = p.radius[j], L.rb[q] = b.radius[k];
    L.vix[q] = p.velocity[i].x, L.viy[q] = p.velocity[i].y, L.viz[q] = p.velocity[i].z;
    L.vjx[q] = p.velocity[j].x, L.vjy[q] = p.velocity[j].y, L.vjz[q] = p.velocity[j].z;
    L.wix[q] = p.angular_velocity[i].x, L.wiy[q] = p.angular_velocity[i].y, L.wiz[q] = p.angular_velocity[i].z;
    L.wjx[q] = p.angular_velocity[j].x, L.wjy[q] = p.angular_velocity[j].y, L.wjz[q] = p.angular_velocity[j].z;
    L.law[q] = b.law[k];
    if (!run) {  // a batch with broken bonds between its intact ones
      const BondLoad& load = b.load[k];
      L.fn[q] = load.normal_force, L.tw[q] = load.twist_moment;
      L.sx[q] = load.shear_force.x, L.sy[q] = load.shear_force.y, L.sz[q] = load.shear_force.z;
      L.mx[q] = load.bending_moment.x, L.my[q] = load.bending_moment.y, L.mz[q] = load.bending_moment.z;
    }
  }
  if (run) {  // the loads: one run of records, which GCC loads as vectors and transposes into the lanes
    const BondLoad* __restrict load = b.load.data() + list[0];
    for (size_t q = 0; q < count; ++q) {
      L.fn[q] = load[q].normal_force, L.tw[q] = load[q].twist_moment;
      L.sx[q] = load[q].shear_force.x, L.sy[q] = load[q].shear_force.y, L.sz[q] = load[q].shear_force.z;
      L.mx[q] = load[q].bending_moment.x, L.my[q] = load[q].bending_moment.y, L.mz[q] = load[q].bending_moment.z;
    }
  }
  const BondParams* laws = bond_laws_.data();
  const double dt = dt_;
  for (size_t q = 0; q < count; ++q) {
    // The geometry as bond_ends() (model/state.h) takes it for the outputs.
    const BondGeometry g = bond_geometry({L.dx[q], L.dy[q], L.dz[q]}, L.ri[q], L.rj[q]);
    BondKinematics kin;
    kin.normal = g.normal;
    kin.arm_i = g.arm_i;
    kin.arm_j = g.arm_j;
    const Vec3 w_i{L.wix[q], L.wiy[q], L.wiz[q]}, w_j{L.wjx[q], L.wjy[q], L.wjz[q]};
    const Vec3 v_i = Vec3{L.vix[q], L.viy[q], L.viz[q]} + cross(w_i, kin.arm_i * kin.normal);
    const Vec3 v_j = Vec3{L.vjx[q], L.vjy[q], L.vjz[q]} - cross(w_j, kin.arm_j * kin.normal);
    kin.velocity = v_j - v_i;
    kin.relative_spin = w_j - w_i;
    kin.radius = L.rb[q];
    kin.dt = dt;
    BondLoad load{L.fn[q], L.tw[q], {L.sx[q], L.sy[q], L.sz[q]}, {L.mx[q], L.my[q], L.mz[q]}};
    const BondResult r = evaluate_bond(kin, laws[L.law[q]], load);
    L.fn[q] = load.normal_force, L.tw[q] = load.twist_moment;
    L.sx[q] = load.shear_force.x, L.sy[q] = load.shear_force.y, L.sz[q] = load.shear_force.z;
    L.mx[q] = load.bending_moment.x, L.my[q] = load.bending_moment.y, L.mz[q] = load.bending_moment.z;
    L.fx[q] = r.force_on_i.x, L.fy[q] = r.force_on_i.y, L.fz[q] = r.force_on_i.z;
    L.tix[q] = r.torque_on_i.x, L.tiy[q] = r.torque_on_i.y, L.tiz[q] = r.torque_on_i.z;
    L.tjx[q] = r.torque_on_j.x, L.tjy[q] = r.torque_on_j.y, L.tjz[q] = r.torque_on_j.z;
    L.sigma_n[q] = r.sigma_n, L.sigma_t[q] = r.sigma_t;
    L.broke[q] = static_cast<int>(r.broke);
  }
  // Both ends' sums in list order, as pair_batch adds a pair's: the bonds
  // are in owner order (BondArrays) and a zone's bonds are all evaluated by
  // one thread; j's end in its cross slot when j is in another zone. A bond
  // that breaks in this pass acts on neither end.
  int any_broke = 0;
  for (size_t q = 0; q < count; ++q) any_broke |= L.broke[q];
  const bool loads_stored = run && !any_broke;
  if (loads_stored) {  // the new loads, as one run of records (as they were read)
    BondLoad* __restrict load = b.load.data() + list[0];
    for (size_t q = 0; q < count; ++q) {
      load[q].normal_force = L.fn[q], load[q].twist_moment = L.tw[q];
      load[q].shear_force = {L.sx[q], L.sy[q], L.sz[q]};
      load[q].bending_moment = {L.mx[q], L.my[q], L.mz[q]};
    }
  }
  const uint32_t* __restrict zone_of = block_zone_.data();
  for (size_t q = 0; q < count; ++q) {
    const uint32_t k = list[q], i = b.i[k], j = b.j[k];
    const bool here = zone_of[j / kBlock] == zone;
    if (L.broke[q] == static_cast<int>(BondBreak::none)) {
      const Vec3 f{L.fx[q], L.fy[q], L.fz[q]}, t_j{L.tjx[q], L.tjy[q], L.tjz[q]};
      p.force[i] += f;
      p.torque[i] += Vec3{L.tix[q], L.tiy[q], L.tiz[q]};
      if (here) {
        p.force[j] -= f;
        p.torque[j] += t_j;
      } else {
        cross_force_[bond_cross_slot_[k]] = {f, t_j};
      }
      if (!loads_stored) b.load[k] = {L.fn[q], L.tw[q], {L.sx[q], L.sy[q], L.sz[q]}, {L.mx[q], L.my[q], L.mz[q]}};
    } else {
      if (!here) cross_force_[bond_cross_slot_[k]] = PairArrays::Force{};  // the gather adds nothing
      // Keep the stresses in the (now useless) load slots for the record.
      b.load[k].normal_force = L.sigma_n[q];
      b.load[k].twist_moment = L.sigma_t[q];
      b.intact[k] = static_cast<uint8_t>(2 + L.broke[q]);  // marked; recorded in bond_forces
    }
  }
  return any_broke;
}

// Bonds (bond/parallel_bond.h): zone by zone like the pairs (pair_loop), a
// zone by one thread, its blocks' intact bonds in batches, each bond added to
// both its particles (bond_batch); breakage is recorded afterwards in bond
// order, so the record is deterministic.
void Engine::bond_forces() {
  BondArrays& b = state_.bonds;
  const ParticleArrays& p = state_.particles;
  const size_t m = b.size(), n = p.size();
  if (m == 0) return;
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  const uint32_t* owned = bond_owned_start_.data();
  int any_broke = 0;
  reserve_thread_lists(bond_chunk_max_);
  reset_zones();
  prefetch_bond_partners_ = n * 3 * sizeof(Vec3) > kPartnerPrefetchAboveBytes;
#pragma omp parallel if(n >= kParallelMinimum) reduction(| : any_broke)
  {
    uint32_t* const list = thread_lists_[omp_get_thread_num()].data();
    ChunkQueue::Cursor cursor(omp_get_thread_num());
    for (size_t z; zone_queue_.take(cursor, z);) {  // whole zones, as the pair loop
      for (uint32_t q = zone_start_[z]; q < zone_start_[z + 1]; ++q) {
        const size_t block = zone_blocks_[q];
        const size_t first = owned[block * kBlock], last = owned[std::min(n, (block + 1) * kBlock)];
        const size_t count = compact_flags(b.intact.data() + first, last - first, static_cast<uint32_t>(first), list);
        for (size_t e = 0; e < count; e += kBatch)
          any_broke |= bond_batch(list + e, std::min(kBatch, count - e), static_cast<uint32_t>(z));
      }
    }
  }
  if (!any_broke) return;
  for (size_t k = 0; k < m; ++k) {
    if (b.intact[k] < 2) continue;
    BrokenBond rec;
    rec.time = state_.time;
    rec.step = state_.step;
    rec.mode = static_cast<BondBreak>(b.intact[k] - 2);
    rec.id_a = p.id[b.i[k]];
    rec.id_b = p.id[b.j[k]];
    rec.sigma_n = b.load[k].normal_force;
    rec.sigma_t = b.load[k].twist_moment;
    const Vec3 xa = p.unwrapped_position(b.i[k], lx, ly), xb = p.unwrapped_position(b.j[k], lx, ly);
    const Vec3 xb_near = xb + Vec3{b.image_shift[k][0] * lx, b.image_shift[k][1] * ly, 0.0};
    rec.position = 0.5 * (xa + xb_near);
    state_.broken_bonds.push_back(rec);
    b.intact[k] = 0;
    b.load[k] = BondLoad{};
  }
}

// The gather of particles [begin, end): to the sums of the pairs and bonds
// of each particle's zone (pair_loop, bond_forces), the other ends of its
// cross pairs in pair order, then of its cross bonds in bond order (one run
// of slots per particle, derive_zones; fixed, so the sums do not depend on
// the thread count).
void Engine::gather_block(size_t begin, size_t end) {
  ParticleArrays& p = state_.particles;
  const uint32_t* __restrict start = cross_start_.data();
  const PairArrays::Force* __restrict far_end = cross_force_.data();  // the cross ends, j's in a row
  Vec3* __restrict force = p.force.data();
  Vec3* __restrict torque = p.torque.data();
  for (size_t k = begin; k < end; ++k) {
    Vec3 f = force[k], t = torque[k];
    for (uint32_t e = start[k]; e < start[k + 1]; ++e) {
      f -= far_end[e].on_i;
      t += far_end[e].torque_on_j;
    }
    force[k] = f;
    torque[k] = t;
  }
}

// Plane wall w on particles [begin, end): the same law as a sphere of
// infinite radius and mass, R* = r, m* = m; the wall's material moves along
// x at its surface velocity (a slipping roll over a nip element,
// process/nip.h; 0 for every other wall, which gives the same bits as
// before it existed). Returns the sum of the forces on the particles.
template <class Evaluate>
Vec3 Engine::wall_block(size_t w, size_t begin, size_t end, Evaluate& evaluate_law, double& max_ratio) {
  ParticleArrays& p = state_.particles;
  const WallSpec& spec = scenario_.walls[w];
  WallState& wall = state_.walls[w];
  const double s = spec.normal_sign;
  const Vec3 normal{0.0, 0.0, -s};
  const Vec3 wall_velocity{spec.surface_velocity_x, 0.0, wall.velocity};
  Vec3 sum;
  for (size_t k = begin; k < end; ++k) {
    const size_t slot = k - wall.first;  // the window covers [begin, end) (finish_forces)
    const double r = p.radius[k];
    const double overlap = r - s * (p.position[k].z - wall.z);
    if (overlap <= 0.0) {
      if (wall.touching[slot]) wall.release(slot);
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
    ContactHistory h = wall.history.get(slot);
    const ContactForce f = evaluate_law(c, law_index(p.material[k], spec.material), h);
    wall.history.set(slot, h);
    p.force[k] += f.force_on_i;
    p.torque[k] += f.torque_on_i;
    wall.force_on_particle[slot] = f.force_on_i;
    wall.touching[slot] = 1;
    sum += f.force_on_i;
    max_ratio = std::max(max_ratio, overlap / r);
  }
  return sum;
}

// The punch and the roll (geometry/tools.h) on particles [begin, end):
// closest-point contacts, the tool's surface velocity at the contact point,
// R* = r (the tool is much larger than a particle; at the punch's rim this is
// an approximation). Returns the sum of the forces on the particles.
template <class Evaluate>
Vec3 Engine::tool_block(size_t t, size_t begin, size_t end, Evaluate& evaluate_law, double& max_ratio) {
  ParticleArrays& p = state_.particles;
  const ToolSpec& spec = scenario_.tools[t];
  WallState& motion = state_.tools[t];
  const bool roll = spec.kind == ToolSpec::Kind::roll;
  ToolState tool;
  tool.x = roll ? motion.z : spec.axis_x;
  tool.z = roll ? spec.z : motion.z;
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  Vec3 sum;
  for (size_t k = begin; k < end; ++k) {
    const size_t slot = k - motion.first;  // the window covers [begin, end) (finish_forces)
    const Vec3& x = p.position[k];
    const double r = p.radius[k];
    // The punch is centred in the cell and narrower than it, so particles
    // meet its nearest periodic image. The roll passes once over the cell and
    // its nip is often longer than the cell: it has no images, and meets the
    // particles at their unwrapped x, so a particle it pushes ahead across
    // the boundary stays ahead of it instead of reappearing under it.
    double dx = x.x - tool.x;
    if (roll)
      dx += p.image[k][0] * lx;
    else
      dx -= lx * std::round(dx / lx);
    ToolContact tc;
    if (roll) {
      tc = roll_contact(spec, tool, x, r, dx);
    } else {
      double dy = x.y - spec.axis_y;
      dy -= ly * std::round(dy / ly);
      tc = punch_contact(spec, tool, x, r, dx, dy);
    }
    if (tc.overlap <= 0.0) {
      if (motion.touching[slot]) motion.release(slot);
      continue;
    }
    Vec3 surface_velocity{0.0, 0.0, motion.velocity};
    if (roll) {
      const Vec3 arm{dx + (tc.point.x - x.x), 0.0, tc.point.z - (tool.z + spec.radius)};
      surface_velocity = Vec3{motion.velocity, 0.0, 0.0} + cross(Vec3{0.0, spec.angular_velocity, 0.0}, arm);
    }
    ContactKinematics c;
    c.normal = tc.normal;
    c.overlap = tc.overlap;
    c.arm_i = r - 0.5 * tc.overlap;
    c.arm_j = 0.0;
    c.velocity = surface_velocity - (p.velocity[k] + cross(p.angular_velocity[k], c.arm_i * c.normal));
    c.spin = p.angular_velocity[k];
    c.R_star = r;
    c.m_star = 1.0 / p.inv_mass[k];
    c.dt = dt_;
    ContactHistory h = motion.history.get(slot);
    const ContactForce f = evaluate_law(c, law_index(p.material[k], spec.material), h);
    motion.history.set(slot, h);
    p.force[k] += f.force_on_i;
    p.torque[k] += f.torque_on_i;
    motion.force_on_particle[slot] = f.force_on_i;
    motion.touching[slot] = 1;
    sum += f.force_on_i;
    max_ratio = std::max(max_ratio, tc.overlap / r);
  }
  return sum;
}

// The end of the force pass in one parallel loop over fixed blocks of
// particles: the gather, the walls and the tools, and (when `kick`) the
// second half kick and the finite check. Walls and tools sum their force per
// block and then over the blocks in order, so the totals do not depend on the
// thread count; per particle the order is gather, walls, tools as before.
// One parallel region instead of five: on two cores every region's fork and
// join is a synchronisation that a busy machine makes expensive.
void Engine::finish_forces(bool kick) {
  ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  const size_t n_walls = scenario_.walls.size(), n_tools = scenario_.tools.size();
  // Walls and tools (surface g: wall g, then tool g - n_walls) visit only the
  // particles that can reach them (NeighborList::z_range) and those of the
  // last step's range, which may hold a contact to release; after a rebuild
  // re-sorted the particles, those of the window, which holds every particle
  // with a contact (State::permute_particles). The window is widened to the
  // visit first (serially: it may allocate). A tool is reached from above
  // its lowest point only: the punch's face, the roll's gap (geometry/tools.h).
  const double reach = neighbors_.largest_radius();
  for (size_t g = 0; g < n_walls + n_tools; ++g) {
    WallState& surface = g < n_walls ? state_.walls[g] : state_.tools[g - n_walls];
    std::array<size_t, 2> range;
    if (g < n_walls) {
      range = scenario_.walls[g].normal_sign > 0 ? neighbors_.z_range(-INFINITY, surface.z, reach)
                                                 : neighbors_.z_range(surface.z, INFINITY, reach);
    } else {
      const ToolSpec& spec = scenario_.tools[g - n_walls];
      range = neighbors_.z_range(spec.kind == ToolSpec::Kind::roll ? spec.z : surface.z, INFINITY, reach);
    }
    const std::array<size_t, 2> held =
        surface_range_valid_[g] ? surface_range_[g] : std::array<size_t, 2>{surface.first, surface.first + surface.slot_count()};
    surface_visit_[g] = held[0] < held[1] ? std::array<size_t, 2>{std::min(range[0], held[0]), std::max(range[1], held[1])}
                                       : range;
    surface.cover(surface_visit_[g][0], surface_visit_[g][1]);
    surface_range_[g] = range;
    surface_range_valid_[g] = 1;
  }
  const size_t blocks = (n + kBlock - 1) / kBlock;
  block_forces_.assign((n_walls + n_tools) * blocks, Vec3{});
  auto law = [this](const ContactKinematics& c, size_t index, ContactHistory& h) {
    return law_kind_[index] == LawKind::eepa ? evaluate(c, eepa_[index], h) : evaluate(c, hertz_mindlin_[index], h);
  };
  const double h = 0.5 * dt_;
  double max_ratio = 0.0;
  bool finite = true;
  reset_blocks();
#pragma omp parallel if(n >= kParallelMinimum) reduction(max : max_ratio) reduction(&& : finite)
  {
    ChunkQueue::Cursor cursor(omp_get_thread_num());
    for (size_t b; chunk_queue_.take(cursor, b);) {
      const size_t begin = b * kBlock, end = std::min(n, begin + kBlock);
      gather_block(begin, end);
      for (size_t g = 0; g < n_walls + n_tools; ++g) {  // walls, then tools
        const size_t lo = std::max(begin, surface_visit_[g][0]), hi = std::min(end, surface_visit_[g][1]);
        if (lo >= hi) continue;
        block_forces_[g * blocks + b] = g < n_walls ? wall_block(g, lo, hi, law, max_ratio)
                                                    : tool_block(g - n_walls, lo, hi, law, max_ratio);
      }
      if (!kick) continue;
      for (size_t k = begin; k < end; ++k) {
        p.velocity[k] += (h * p.inv_mass[k]) * p.force[k];
        p.angular_velocity[k] += (h * p.inv_inertia[k]) * p.torque[k];
        const Vec3& x = p.position[k];
        const Vec3& v = p.velocity[k];
        finite = finite && std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z);
      }
    }
  }
  max_overlap_ratio_ = max_ratio;
  state_finite_ = finite;
  for (size_t g = 0; g < n_walls + n_tools; ++g) {
    Vec3 total;
    for (size_t b = 0; b < blocks; ++b) total += block_forces_[g * blocks + b];
    (g < n_walls ? state_.walls[g] : state_.tools[g - n_walls]).force = -total;
  }
}

// Heat conduction through contacts, bonds and walls: explicit in time,
// m c_p dT_i/dt = sum_j H_ij (T_j - T_i), with H from contact_conductance()
// for a Hertz contact radius a = sqrt(R* delta), and for a bond of radius r_b
// (its cross-section as the contact disc). Particles in a held set and walls
// with a temperature stay at theirs.
void Engine::heat_conduction() {
  ParticleArrays& p = state_.particles;
  PairArrays& pairs = state_.pairs;
  BondArrays& bonds = state_.bonds;
  const auto& mats = scenario_.materials;
  const size_t m = pairs.size(), nb = bonds.size(), n = p.size();
#pragma omp parallel for schedule(static) if(m >= kParallelMinimum)
  for (size_t k = 0; k < m; ++k) {
    const double overlap = pair_overlap(state_, k, scenario_.box_x, scenario_.box_y);
    if (overlap <= 0.0) {
      pairs.heat_flow[k] = 0.0;
      continue;
    }
    const uint32_t i = pairs.i[k], j = pairs.j[k];
    const double R_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
    const double H = contact_conductance(mats[p.material[i]].conductivity, mats[p.material[j]].conductivity,
                                         std::sqrt(R_star * overlap));
    pairs.heat_flow[k] = H * (p.temperature[j] - p.temperature[i]);
  }
  for (size_t k = 0; k < nb; ++k) {
    const double kb = bond_laws_[bonds.law[k]].conductivity;
    bonds.heat_flow[k] = bonds.intact[k] && kb > 0.0
                             ? 2.0 * kb * bonds.radius[k] * (p.temperature[bonds.j[k]] - p.temperature[bonds.i[k]])
                             : 0.0;
  }
  for (size_t w = 0; w < scenario_.walls.size(); ++w) {
    const WallSpec& spec = scenario_.walls[w];
    WallState& wall = state_.walls[w];
    // The window holds every particle the wall can touch (finish_forces).
    for (size_t k = wall.first; k < wall.first + wall.slot_count(); ++k) {
      const double overlap = p.radius[k] - spec.normal_sign * (p.position[k].z - wall.z);
      double q = 0.0;
      if (spec.temperature >= 0.0 && overlap > 0.0)
        q = contact_conductance(mats[p.material[k]].conductivity, mats[spec.material].conductivity,
                                std::sqrt(p.radius[k] * overlap)) *
            (spec.temperature - p.temperature[k]);
      wall.heat_on_particle[k - wall.first] = q;
    }
    wall.heat_flow = -block_sum(n, block_scratch_, [&](size_t k) { return wall.heat_on(k); });
  }
  const std::vector<uint32_t>& owned = neighbors_.owned_start();
  const std::vector<uint32_t>& start = neighbors_.partner_start();
  const std::vector<uint32_t>& entries = neighbors_.partners();
#pragma omp parallel for schedule(static) if(n >= kParallelMinimum)
  for (size_t k = 0; k < n; ++k) {
    if (p.temperature_held[k]) continue;
    double q = 0.0;
    for (uint32_t e = owned[k]; e < owned[k + 1]; ++e) q += pairs.heat_flow[e];
    for (uint32_t e = start[k]; e < start[k + 1]; ++e) q -= pairs.heat_flow[entries[e]];
    if (nb) {
      for (uint32_t e = bond_owned_start_[k]; e < bond_owned_start_[k + 1]; ++e) q += bonds.heat_flow[e];
      for (uint32_t e = bond_partner_start_[k]; e < bond_partner_start_[k + 1]; ++e)
        q -= bonds.heat_flow[bond_partners_[e]];
    }
    for (const WallState& wall : state_.walls) q += wall.heat_on(k);
    p.temperature[k] += dt_ * q * p.inv_mass[k] / mats[p.material[k]].heat_capacity;
  }
}

void Engine::check_state() {
  if (!state_finite_) {
    std::ostringstream s;
    s << "the state became NaN or infinite at step " << state_.step << " (t = " << state_.time
      << " s); the time step " << dt_ << " s may be too large";
    throw SimulationError(s.str());
  }
  // checks.on_overlap: warn counts the steps beyond the limit and leaves the
  // ratios to the census of the output rows (analysis/overlaps.h): working
  // out every pair's ratio each step would cost as much as a third of the step.
  if (scenario_.checks.on_overlap == CheckSpec::OnOverlap::warn) {
    if (pair_overlap_excess_ > 0.0 || max_overlap_ratio_ > scenario_.checks.max_overlap_fraction) {
      if (overlap_excess_.steps++ == 0) overlap_excess_.first_step = state_.step;
      overlap_excess_.largest_surface_ratio = std::max(overlap_excess_.largest_surface_ratio, max_overlap_ratio_);
    }
    return;
  }
  double ratio = max_overlap_ratio_;
  if (pair_overlap_excess_ > 0.0)  // some pair exceeds the limit: its ratio, for the message
    ratio = std::max(ratio, largest_pair_overlap_ratio(state_, scenario_.box_x, scenario_.box_y));
  if (ratio > scenario_.checks.max_overlap_fraction) {
    std::ostringstream s;
    s << "runaway overlap at step " << state_.step << " (t = " << state_.time << " s): an overlap of "
      << ratio << " of the smaller radius exceeds checks.max_overlap_fraction = "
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
  // Elastic energy of the Hertz springs (for EEPA contacts it is not defined).
  const double lx = scenario_.box_x, ly = scenario_.box_y;
  d.elastic_energy = block_sum(pairs.size(), scratch, [&](size_t k) {
    const size_t law = law_index(p.material[pairs.i[k]], p.material[pairs.j[k]]);
    const double overlap = pair_overlap(state_, k, lx, ly);
    if (overlap <= 0.0 || law_kind_[law] != LawKind::hertz_mindlin) return 0.0;
    const double ri = p.radius[pairs.i[k]], rj = p.radius[pairs.j[k]];
    return hertz_elastic_energy(hertz_mindlin_[law].E_star, ri * rj / (ri + rj), overlap);
  });
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double overlap = pair_overlap(state_, k, lx, ly);
    if (overlap <= 0.0) continue;
    ++d.contact_count;
    d.max_overlap = std::max(d.max_overlap, overlap);
  }
  d.max_normal_force = pair_max_normal_force_;
  for (size_t w = 0; w < scenario_.walls.size(); ++w) {
    const WallSpec& spec = scenario_.walls[w];
    const WallState& wall = state_.walls[w];
    for (size_t k = 0; k < p.size(); ++k) {
      const double overlap = p.radius[k] - spec.normal_sign * (p.position[k].z - wall.z);
      if (overlap <= 0.0) continue;
      ++d.wall_contact_count;
      d.max_overlap = std::max(d.max_overlap, overlap);
      d.max_normal_force = std::max(d.max_normal_force, std::abs(wall.force_on(k).z));
      const size_t law = law_index(p.material[k], spec.material);
      if (law_kind_[law] == LawKind::hertz_mindlin)
        d.elastic_energy += hertz_elastic_energy(hertz_mindlin_[law].E_star, p.radius[k], overlap);
    }
  }
  // Elastic energy held by the bonds: F^2 / 2k per degree of freedom.
  const BondArrays& bonds = state_.bonds;
  for (size_t k = 0; k < bonds.size(); ++k) {
    if (!bonds.intact[k]) continue;
    const BondParams& law = bond_laws_[bonds.law[k]];
    const double r = bonds.radius[k];
    const double area = std::numbers::pi * r * r, inertia = 0.25 * std::numbers::pi * r * r * r * r;
    const BondLoad& l = bonds.load[k];
    d.elastic_energy += 0.5 * l.normal_force * l.normal_force / (law.normal_stiffness * area) +
                        0.5 * norm2(l.shear_force) / (law.shear_stiffness * area) +
                        0.5 * l.twist_moment * l.twist_moment / (law.shear_stiffness * 2.0 * inertia) +
                        0.5 * norm2(l.bending_moment) / (law.normal_stiffness * inertia);
  }
  d.bonds_intact = static_cast<int64_t>(state_.bonds.intact_count());
  d.bonds_broken = static_cast<int64_t>(state_.broken_bonds.size());
  if (heat_ && p.size() > 0) {
    const double n = static_cast<double>(p.size());
    d.temperature_mean = block_sum(p.size(), scratch, [&](size_t k) { return p.temperature[k]; }) / n;
    const double var = block_sum(p.size(), scratch, [&](size_t k) {
                         const double t = p.temperature[k] - d.temperature_mean;
                         return t * t;
                       }) / n;
    d.temperature_std = std::sqrt(var);
  }
  return d;
}

}  // namespace caldem
