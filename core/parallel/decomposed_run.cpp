// The decomposed run (decomposed_run.h, docs/parallel.md). Each rank steps
// its own particles with the engine's arithmetic, particle by particle, and
// adds every force to a particle in the order the single process adds it:
// the single process's pair order is its cell order (neighbor/neighbor_list.h)
// restricted to the pairs a rank holds, so each rank sorts its pairs by the
// key of that order (the global index of i, of the particle that found the
// pair, and the place of the other in the finder's stencil).
#include "core/parallel/decomposed_run.h"

#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <tuple>

#include "core/engine/engine.h"
#include "core/engine/kinematics.h"
#include "core/engine/time_step.h"
#include "core/geometry/tools.h"
#include "core/geometry/wall.h"
#include "core/io/atomic_file.h"
#include "core/io/limits.h"
#include "core/io/state_file.h"
#include "core/process/process.h"
#include "core/run/outputs.h"
#include "core/run/run_driver.h"

namespace caldem {

namespace {

namespace fs = std::filesystem;

// ---- MPI helpers: plain-data vectors as bytes ----

template <class T>
std::vector<T> all_to_all(const std::vector<std::vector<T>>& out, MPI_Comm comm) {
  const int P = static_cast<int>(out.size());
  std::vector<int> send_bytes(P), recv_bytes(P), send_at(P), recv_at(P);
  for (int s = 0; s < P; ++s) send_bytes[s] = static_cast<int>(out[s].size() * sizeof(T));
  MPI_Alltoall(send_bytes.data(), 1, MPI_INT, recv_bytes.data(), 1, MPI_INT, comm);
  std::vector<char> send;
  for (int s = 0; s < P; ++s) {
    send_at[s] = static_cast<int>(send.size());
    const char* b = reinterpret_cast<const char*>(out[s].data());
    send.insert(send.end(), b, b + send_bytes[s]);
  }
  int total = 0;
  for (int s = 0; s < P; ++s) recv_at[s] = total, total += recv_bytes[s];
  std::vector<T> in(static_cast<size_t>(total) / sizeof(T));
  MPI_Alltoallv(send.data(), send_bytes.data(), send_at.data(), MPI_BYTE, in.data(), recv_bytes.data(), recv_at.data(),
                MPI_BYTE, comm);
  return in;
}

// Every rank's `mine`, concatenated in rank order, on every rank (root < 0) or on root.
template <class T>
std::vector<T> gather(const std::vector<T>& mine, MPI_Comm comm, int root = -1) {
  int P = 1, me = 0;
  MPI_Comm_size(comm, &P);
  MPI_Comm_rank(comm, &me);
  const int bytes = static_cast<int>(mine.size() * sizeof(T));
  std::vector<int> counts(P), at(P);
  MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int s = 0; s < P; ++s) at[s] = total, total += counts[s];
  std::vector<T> all(root < 0 || root == me ? static_cast<size_t>(total) / sizeof(T) : 0);
  if (root < 0) MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, comm);
  else MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, root, comm);
  return all;
}

double all_max(double v, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, comm);
  return v;
}
double all_min(double v, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MIN, comm);
  return v;
}

// ---- The neighbour grid and cell order of NeighborList (neighbor_list.cpp:
// wrap_and_sort, derive_bands, cell_index, cell_coords), the same
// arithmetic. The ctest `mpi` tests compare the bits with the single process,
// so a change of the cell order there that is not made here fails them. ----
struct Grid {
  int nx = 1, ny = 1, nz = 1;
  double hx = 0, hy = 0, hz = 0, z0 = 0;
  std::vector<int> band_first, band_layers;
  static constexpr double kBandParticles = 8192;
  static constexpr int kFirstDownwardBand = 3;
  static constexpr double kMinCellBudget = 1 << 22, kCellsPerParticle = 16.0;

  size_t cells() const { return static_cast<size_t>(nx) * ny * nz; }

  void derive_bands(size_t n) {
    band_first.resize(nz);
    band_layers.assign(nz, 0);
    const double per_layer = std::max(1.0, static_cast<double>(n) / nz);
    const int high = std::max(2, static_cast<int>(std::ceil(kBandParticles / per_layer)));
    for (int first = 0; first < nz;) {
      int layers = first == 0 ? 1 : first == 1 ? 2 : high;
      if (first >= kFirstDownwardBand && nz - (first + layers) < high) layers = nz - first;
      layers = std::min(layers, nz - first);
      for (int l = first; l < first + layers; ++l) band_first[l] = first;
      band_layers[first] = layers;
      first += layers;
    }
  }

  void set_up(double r_min, double r_max, double z_min, double z_max, size_t n, double skin, double box_x,
              double box_y) {
    const double ratio = r_max / r_min;
    const double k_split = std::clamp(std::floor(ratio), 1.0, 4.0);
    double h = (2.0 * r_max + skin) / k_split;
    const double budget = std::max(kMinCellBudget, kCellsPerParticle * static_cast<double>(n));
    auto cells_of = [&](double side) {
      return std::max(1.0, std::floor(box_x / side)) * std::max(1.0, std::floor(box_y / side)) *
             (std::floor((z_max - z_min) / side) + 1.0);
    };
    while (cells_of(h) > budget) h *= 1.25;
    nx = std::max(1, static_cast<int>(box_x / h));
    ny = std::max(1, static_cast<int>(box_y / h));
    if (ny > 1) ny -= ny % 2;
    hx = box_x / nx;
    hy = box_y / ny;
    hz = h;
    z0 = z_min;
    nz = std::max(1, static_cast<int>((z_max - z_min) / h) + 1);
    derive_bands(n);
  }

  size_t cell_index(int cx, int cy, int cz) const {
    const size_t per_layer = static_cast<size_t>(nx) * ny;
    const int half = ny / 2, first = band_first[cz], layers = band_layers[first];
    const bool back = cy >= half;
    const int rows = back ? ny - half : half;
    const size_t before = first * per_layer + (back ? static_cast<size_t>(layers) * half * nx : 0);
    const int layer_in_half = back && first >= kFirstDownwardBand ? first + layers - 1 - cz : cz - first;
    return before + (static_cast<size_t>(layer_in_half) * rows + (cy - (back ? half : 0))) * nx + cx;
  }
  std::array<int, 3> coords_of(const Vec3& x) const {
    return {std::min(nx - 1, static_cast<int>(x.x / hx)), std::min(ny - 1, static_cast<int>(x.y / hy)),
            std::min(nz - 1, static_cast<int>((x.z - z0) / hz))};
  }
  std::array<int, 3> reach_of(double r, double skin) const {
    const double reach = 2.0 * r + skin;
    return {static_cast<int>(std::ceil(reach / hx)), static_cast<int>(std::ceil(reach / hy)),
            static_cast<int>(std::ceil(reach / hz))};
  }
};

// ---- What travels between ranks ----

// A particle that changes owner at a rebuild (no forces: they are spent by
// the first half kick and summed anew after the rebuild).
struct Moving {
  uint32_t id, g;  // g: the particle's index in the single process's order
  uint16_t material, pad = 0;
  int32_t image[2];
  double radius, inv_mass, inv_inertia;
  Vec3 position, velocity, angular_velocity, start_position;
};

// A ghost: what the pair search and the laws read of a particle of another rank.
struct GhostInit {
  uint32_t id, g;
  uint16_t material, pad = 0;
  int32_t image[2];
  double radius, inv_mass, inv_inertia;
  Vec3 position, velocity, angular_velocity;
};

// What changes of a ghost every step.
struct GhostMotion {
  Vec3 position, velocity, angular_velocity;
};

// A contact's history, keyed as the single process keys it across rebuilds
// (NeighborList::contact_key): the ids and the image shift in unwrapped
// coordinates, which do not change when particles wrap or change rank.
struct HeldContact {
  uint32_t a, b;  // ids, a < b
  int32_t sx, sy;
  ContactHistory h;
  bool operator<(const HeldContact& o) const { return std::tie(a, b, sx, sy) < std::tie(o.a, o.b, o.sx, o.sy); }
  bool same_key(const HeldContact& o) const { return a == o.a && b == o.b && sx == o.sx && sy == o.sy; }
};

// A particle's contact with wall w.
struct WallSlot {
  uint32_t id, w;
  ContactHistory h;
  Vec3 force;
};

// A solid bond, as each rank that owns one of its ends holds it (both
// evaluate it, the same bits; the owner of i, the lower id, records its
// breakage and gives it to the outputs). `id` is its index in the scenario:
// the single process keeps a particle's bonds in that order (a stable sort
// by i at every rebuild, Engine::refresh_bonds).
struct HeldBond {
  BondLoad load;
  double radius, rest_length;
  uint32_t id, a, b;  // particle ids, a < b
  std::array<int8_t, 2> image_shift;
  uint16_t law;
  uint8_t intact;
};

// A bond that broke, with the single process's order of its record: the
// step, then the bond order (g of i, id).
struct BrokenRecord {
  BrokenBond rec;
  uint32_t gi, id;
};

// For the gathered state: a pair as the single process lists it, by global indices.
struct PairRecord {
  ContactHistory h;
  PairArrays::Force result;
  uint32_t gi, gj;
  int8_t shift[2];
  uint8_t touching, pad = 0;
};

// For a saved state: what else the single process keeps of a particle.
struct Spent {
  Vec3 force, torque, reference;
  uint32_t g;
};

// The force of a particle on wall w, for the sum in block order.
struct WallForce {
  uint32_t g, w;
  Vec3 f;
};

// The single process's fixed blocks (engine_internal.h: kBlock), whose sums
// it adds in order.
constexpr size_t kBlock = 128;

class Decomposed {
 public:
  // From the scenario, or continuing a saved state of it (every rank has
  // read the file; each takes its part).
  Decomposed(const Scenario& scenario, MPI_Comm comm, const SavedState* from = nullptr);
  // Collective: rank 0 writes the state in the single process's order, with
  // what a run needs to resume it bit for bit (on any number of ranks, or as
  // one process).
  void save(const std::string& path) const;
  void step();
  int64_t steps_done() const { return step_; }
  const std::vector<WallState>& walls() const { return walls_; }  // the same on every rank
  double time() const { return time_; }
  int64_t total_steps() const { return total_steps_; }
  bool at_end() const { return step_ >= total_steps_; }
  double time_step() const { return dt_; }
  int64_t rebuilds() const { return rebuilds_; }
  // Collective: rank 0 gets the state in the single process's order (the
  // parts that the outputs read) and its diagnostics.
  void gathered(State& out, Diagnostics& d, bool whole = false) const;
  int rank() const { return me_; }
  size_t particles() const { return n_total_; }
  // Collective: the particles that changed rank over the run, and the most
  // ghosts a rank held after a rebuild.
  std::array<int64_t, 2> traffic() const;

 private:
  const Scenario& sc_;
  MPI_Comm comm_;
  int me_ = 0, P_ = 1;
  size_t n_total_ = 0;
  double dt_ = 0, skin_ = 0;
  Model model_;
  int64_t step_ = 0, total_steps_ = 0, rebuilds_ = 0;
  double time_ = 0;
  bool rolling_ = false;

  // Owned particles [0, n_own), then ghosts, in the single process's order
  // (ascending g) each.
  ParticleArrays p_;
  std::vector<uint32_t> g_;
  size_t n_own_ = 0;
  std::vector<Vec3> reference_;
  // The walls, then the tools (surface w of the engine's model: wall w, tool
  // w - n_walls_): z, velocity, stage and the total force, the same on every rank.
  std::vector<WallState> walls_;
  size_t n_walls_ = 0;
  // Per wall, per owned particle: its contact (history, force, flag).
  std::vector<std::vector<ContactHistory>> wall_h_;
  std::vector<std::vector<Vec3>> wall_f_;
  std::vector<std::vector<uint8_t>> wall_touch_;

  Grid grid_;
  std::vector<uint32_t> cell_start_;         // the single process's cell starts at the last rebuild
  double r_max_ = 0.0;                       // the largest radius at the last rebuild
  std::vector<int> column_first_;            // rank s owns cell columns [column_first_[s], column_first_[s + 1])
  std::vector<std::vector<uint32_t>> send_;  // owned particles whose ghosts rank s holds, in g order
  std::vector<size_t> ghost_from_;           // ghosts of rank s from p_ index ghost_from_[s]

  // The pairs with an owned end, in the single process's order.
  std::vector<uint32_t> pi_, pj_;  // local indices
  std::vector<std::array<int8_t, 2>> shift_;
  std::vector<ContactHistory> hist_;
  std::vector<uint8_t> touching_;
  std::vector<PairArrays::Force> result_;  // of the last pass, zero for a pair not touching (saved states)
  // The force pass's zones (Engine::derive_zones): the zone of each fixed
  // block of the single process's order, the same on every rank. A pair's j
  // end in another zone than its i is added after every in-zone end, in pair
  // order (the engine's cross slots and gather).
  size_t zones_ = 1;
  std::vector<uint32_t> block_zone_;
  struct CrossEnd {
    uint32_t k;  // the owned particle
    Vec3 on_i, torque_on_j;
  };
  std::vector<CrossEnd> cross_;
  uint32_t zone_of(uint32_t local) const { return zones_ == 1 ? 0 : block_zone_[g_[local] / kBlock]; }
  void derive_zones(double r_max);

  std::vector<HeldBond> bonds_;  // with an owned end, in the single process's bond order
  std::vector<uint32_t> bi_, bj_;
  std::vector<std::array<int8_t, 2>> bshift_;
  std::vector<CrossEnd> bond_cross_;
  std::vector<BrokenRecord> broken_;
  double longest_bond_ = 0.0;  // centre distance of the bonded ends, all ranks, at the rebuild
  void measure_bonds();
  void place_bonds(std::vector<HeldBond>& received);
  void bond_pass();
  void gather_cross();

  int64_t migrated_ = 0, most_ghosts_ = 0;
  double pair_max_fn_ = 0, pair_excess_ = -INFINITY, surface_ratio_ = 0;
  bool finite_ = true;

  bool owned(uint32_t k) const { return k < n_own_; }
  int owner_of_column(int c) const {
    return static_cast<int>(std::upper_bound(column_first_.begin(), column_first_.end(), c) - column_first_.begin()) -
           1;
  }
  void rebuild();
  void migrate(std::vector<HeldContact>& held, std::vector<HeldBond>& bonds_in);
  void order_owned();
  void exchange_ghosts();
  void forward_ghosts();
  void find_pairs(const std::vector<HeldContact>& held);
  void pair_pass();
  void finish(bool kick);
  void check_state();
  void resize_owned(size_t n);
  void adopt(const SavedState& from);
};

Decomposed::Decomposed(const Scenario& scenario, MPI_Comm comm, const SavedState* from) : sc_(scenario), comm_(comm) {
  MPI_Comm_rank(comm_, &me_);
  MPI_Comm_size(comm_, &P_);
  n_total_ = sc_.particles.size();
  std::vector<uint8_t> used(sc_.materials.size(), 0);
  for (const ParticleInit& q : sc_.particles) used[q.material] = 1;
  dt_ = resolve_time_step(sc_);
  model_ = Model(sc_, used, dt_);
  rolling_ = model_.any_rolling();
  total_steps_ = sc_.run.steps > 0 ? sc_.run.steps : static_cast<int64_t>(std::ceil(sc_.run.time / dt_ - 1e-9));
  double d_min = INFINITY;
  for (const ParticleInit& q : sc_.particles) d_min = std::min(d_min, 2.0 * q.radius);
  skin_ = sc_.neighbor_skin > 0.0 ? sc_.neighbor_skin : 0.25 * d_min;
  n_walls_ = sc_.walls.size();
  walls_.resize(n_walls_ + sc_.tools.size());
  for (size_t w = 0; w < n_walls_; ++w) walls_[w].z = sc_.walls[w].z;
  for (size_t t = 0; t < sc_.tools.size(); ++t)
    walls_[n_walls_ + t].z = sc_.tools[t].kind == ToolSpec::Kind::roll ? sc_.tools[t].axis_x : sc_.tools[t].z;
  wall_h_.resize(walls_.size());
  wall_f_.resize(walls_.size());
  wall_touch_.resize(walls_.size());
  if (from) {
    adopt(*from);
    return;
  }
  // Before the first rebuild rank r holds a share of the ids (index = id, as
  // the single process has them); the first rebuild gives them to their slabs.
  const size_t lo = n_total_ * me_ / P_, hi = n_total_ * (me_ + 1) / P_;
  resize_owned(hi - lo);
  for (size_t k = 0; k < hi - lo; ++k) {
    const ParticleInit& init = sc_.particles[lo + k];
    const double r = init.radius;
    const double mass = sc_.materials[init.material].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p_.id[k] = static_cast<uint32_t>(lo + k);
    g_[k] = static_cast<uint32_t>(lo + k);
    p_.material[k] = static_cast<uint16_t>(init.material);
    p_.radius[k] = r;
    p_.inv_mass[k] = 1.0 / mass;
    p_.inv_inertia[k] = 1.0 / (0.4 * mass * r * r);
    p_.position[k] = init.position;
    p_.image[k] = {0, 0};
    p_.velocity[k] = init.velocity;
    p_.angular_velocity[k] = init.angular_velocity;
    p_.start_position[k] = init.position;
  }
  // Engine::initialise_bonds: load-free at their separation across the
  // nearest image; each rank keeps those with an end among its first share.
  for (size_t k = 0; k < sc_.bonds.size(); ++k) {
    const BondInit& init = sc_.bonds[k];
    const uint32_t a = std::min(init.a, init.b), c = std::max(init.a, init.b);
    if (!((a >= lo && a < hi) || (c >= lo && c < hi))) continue;
    const Vec3 d = sc_.particles[c].position - sc_.particles[a].position;
    const double wx = -std::round(d.x / sc_.box_x), wy = -std::round(d.y / sc_.box_y);
    HeldBond bond{};
    bond.id = static_cast<uint32_t>(k), bond.a = a, bond.b = c;
    bond.image_shift = {static_cast<int8_t>(wx), static_cast<int8_t>(wy)};
    bond.law = static_cast<uint16_t>(model_.index(sc_.particles[a].material, sc_.particles[c].material));
    const double disk = model_.bond_law(bond.law).disk_radius;
    bond.radius = disk > 0.0 ? disk : init.radius;
    bond.rest_length = norm(d + Vec3{wx * sc_.box_x, wy * sc_.box_y, 0.0});
    bond.intact = 1;
    bonds_.push_back(bond);
  }
  rebuild();
  pair_pass();
  bond_pass();
  gather_cross();
  finish(false);
}

void Decomposed::resize_owned(size_t n) {
  p_.resize(n);
  g_.resize(n);
  n_own_ = n;
  for (size_t w = 0; w < walls_.size(); ++w) {
    wall_h_[w].assign(n, ContactHistory{});
    wall_f_[w].assign(n, Vec3{});
    wall_touch_[w].assign(n, 0);
  }
}

// NeighborList::rebuild, decomposed: the histories to carry, the wrap, the
// grid from the whole bed's extent, the particles to the ranks of their cell
// columns, the single process's order, the ghosts, the pairs.
void Decomposed::rebuild() {
  // check_domain: a particle flung out stops the run on every rank.
  double bad = INFINITY;
  for (size_t k = 0; k < n_own_; ++k) {
    const Vec3& x = p_.position[k];
    if (!(std::abs(x.x / sc_.box_x) <= limits::kWrapsPerBox && std::abs(x.y / sc_.box_y) <= limits::kWrapsPerBox &&
          std::abs(x.z) <= 1000.0))
      bad = std::min(bad, static_cast<double>(p_.id[k]));
  }
  bad = all_min(bad, comm_);
  if (bad < INFINITY) {
    std::ostringstream s;
    s << "particle " << static_cast<uint64_t>(bad) << " left the domain at step " << step_ << " (t = " << time_
      << " s); the time step may be too large or a velocity too high";
    throw SimulationError(s.str());
  }
  // The contacts held, keyed before the wrap (the key does not change with it).
  std::vector<HeldContact> held;
  for (size_t k = 0; k < pi_.size(); ++k) {
    const Vec3& s = hist_[k].tangential_spring;
    if (!(s.x != 0.0 || s.y != 0.0 || s.z != 0.0 || touching_[k])) continue;
    const uint32_t i = pi_[k], j = pj_[k];
    held.push_back({p_.id[i], p_.id[j], shift_[k][0] + p_.image[i][0] - p_.image[j][0],
                    shift_[k][1] + p_.image[i][1] - p_.image[j][1], hist_[k]});
  }
  measure_bonds();
  // The ghosts go; the owned particles wrap (wrap_and_sort's arithmetic).
  p_.resize(n_own_);
  g_.resize(n_own_);
  double r_min = INFINITY, r_max = 0.0, z_min = INFINITY, z_max = -INFINITY;
  for (size_t k = 0; k < n_own_; ++k) {
    Vec3& x = p_.position[k];
    const double wx = std::floor(x.x / sc_.box_x), wy = std::floor(x.y / sc_.box_y);
    x.x -= wx * sc_.box_x;
    x.y -= wy * sc_.box_y;
    if (x.x >= sc_.box_x) x.x -= sc_.box_x;
    if (x.y >= sc_.box_y) x.y -= sc_.box_y;
    p_.image[k][0] += static_cast<int32_t>(wx);
    p_.image[k][1] += static_cast<int32_t>(wy);
    r_min = std::min(r_min, p_.radius[k]);
    r_max = std::max(r_max, p_.radius[k]);
    z_min = std::min(z_min, x.z);
    z_max = std::max(z_max, x.z);
  }
  r_min = all_min(r_min, comm_), r_max = all_max(r_max, comm_);
  z_min = all_min(z_min, comm_), z_max = all_max(z_max, comm_);
  grid_.set_up(r_min, r_max, z_min, z_max, n_total_, skin_, sc_.box_x, sc_.box_y);
  if (grid_.nx < P_) {
    std::ostringstream s;
    s << "the box cannot be cut into " << P_ << " slabs: its neighbour grid has " << grid_.nx
      << " cell columns in x (box " << sc_.box_x << " m, cells of " << grid_.hx << " m); run on at most " << grid_.nx
      << " ranks";
    throw DecompositionRefused(s.str());
  }
  column_first_.resize(P_ + 1);
  for (int s = 0; s <= P_; ++s) column_first_[s] = static_cast<int>(static_cast<int64_t>(grid_.nx) * s / P_);
  std::vector<HeldBond> bonds_in;
  migrate(held, bonds_in);
  order_owned();
  reference_.assign(p_.position.begin(), p_.position.begin() + static_cast<std::ptrdiff_t>(n_own_));
  r_max_ = r_max;
  derive_zones(r_max);
  exchange_ghosts();
  place_bonds(bonds_in);
  // The contacts held before, from this rank and from those its particles
  // came from (copies of one contact are the same bits).
  std::sort(held.begin(), held.end());
  held.erase(std::unique(held.begin(), held.end(),
                         [](const HeldContact& a, const HeldContact& b) { return a.same_key(b); }),
             held.end());
  find_pairs(held);
  ++rebuilds_;
}

// Each owned particle to the rank of its cell column, with its wall contacts
// and the contacts it holds with any particle.
void Decomposed::migrate(std::vector<HeldContact>& held, std::vector<HeldBond>& bonds_in) {
  std::vector<int> dest(n_own_);
  for (size_t k = 0; k < n_own_; ++k) dest[k] = owner_of_column(grid_.coords_of(p_.position[k])[0]);
  std::vector<std::vector<Moving>> out(P_);
  std::vector<std::vector<WallSlot>> slots_out(P_);
  std::vector<std::vector<HeldContact>> held_out(P_);
  std::vector<int> dest_of_id;  // sparse: only for the particles that leave
  std::vector<std::pair<uint32_t, int>> leaving;
  for (size_t k = 0; k < n_own_; ++k) {
    if (dest[k] == me_) continue;
    out[dest[k]].push_back({p_.id[k],
                            g_[k],
                            p_.material[k],
                            0,
                            {p_.image[k][0], p_.image[k][1]},
                            p_.radius[k],
                            p_.inv_mass[k],
                            p_.inv_inertia[k],
                            p_.position[k],
                            p_.velocity[k],
                            p_.angular_velocity[k],
                            p_.start_position[k]});
    for (size_t w = 0; w < walls_.size(); ++w)
      if (wall_touch_[w][k])
        slots_out[dest[k]].push_back({p_.id[k], static_cast<uint32_t>(w), wall_h_[w][k], wall_f_[w][k]});
    leaving.push_back({p_.id[k], dest[k]});
  }
  std::sort(leaving.begin(), leaving.end());
  for (const HeldContact& c : held)
    for (const uint32_t id : {c.a, c.b}) {
      const auto it = std::lower_bound(leaving.begin(), leaving.end(), std::pair<uint32_t, int>{id, -1});
      if (it != leaving.end() && it->first == id) held_out[it->second].push_back(c);
    }
  const std::vector<Moving> in = all_to_all(out, comm_);
  if (rebuilds_ > 0) migrated_ += static_cast<int64_t>(in.size());  // not the first share-out
  const std::vector<WallSlot> slots_in = all_to_all(slots_out, comm_);
  const std::vector<HeldContact> held_in = all_to_all(held_out, comm_);
  std::vector<std::vector<HeldBond>> bonds_out(P_);
  for (const HeldBond& bond : bonds_)
    for (const uint32_t id : {bond.a, bond.b}) {
      const auto it = std::lower_bound(leaving.begin(), leaving.end(), std::pair<uint32_t, int>{id, -1});
      if (it != leaving.end() && it->first == id) bonds_out[it->second].push_back(bond);
    }
  bonds_in = all_to_all(bonds_out, comm_);
  held.insert(held.end(), held_in.begin(), held_in.end());
  // The staying particles first (compacted in place), then the arrivals.
  size_t kept = 0;
  for (size_t k = 0; k < n_own_; ++k) {
    if (dest[k] != me_) continue;
    if (kept != k) {
      p_.id[kept] = p_.id[k], g_[kept] = g_[k], p_.material[kept] = p_.material[k], p_.image[kept] = p_.image[k];
      p_.radius[kept] = p_.radius[k], p_.inv_mass[kept] = p_.inv_mass[k], p_.inv_inertia[kept] = p_.inv_inertia[k];
      p_.position[kept] = p_.position[k], p_.velocity[kept] = p_.velocity[k];
      p_.angular_velocity[kept] = p_.angular_velocity[k], p_.start_position[kept] = p_.start_position[k];
      for (size_t w = 0; w < walls_.size(); ++w)
        wall_h_[w][kept] = wall_h_[w][k], wall_f_[w][kept] = wall_f_[w][k], wall_touch_[w][kept] = wall_touch_[w][k];
    }
    ++kept;
  }
  const size_t n = kept + in.size();
  p_.resize(n);
  g_.resize(n);
  for (size_t w = 0; w < walls_.size(); ++w) {
    wall_h_[w].resize(kept), wall_f_[w].resize(kept), wall_touch_[w].resize(kept);
    wall_h_[w].resize(n, ContactHistory{}), wall_f_[w].resize(n, Vec3{}), wall_touch_[w].resize(n, 0);
  }
  std::vector<std::pair<uint32_t, uint32_t>> arrived;  // id, index
  for (size_t a = 0; a < in.size(); ++a) {
    const Moving& m = in[a];
    const size_t k = kept + a;
    p_.id[k] = m.id, g_[k] = m.g, p_.material[k] = m.material, p_.image[k] = {m.image[0], m.image[1]};
    p_.radius[k] = m.radius, p_.inv_mass[k] = m.inv_mass, p_.inv_inertia[k] = m.inv_inertia;
    p_.position[k] = m.position, p_.velocity[k] = m.velocity, p_.angular_velocity[k] = m.angular_velocity;
    p_.start_position[k] = m.start_position;
    arrived.push_back({m.id, static_cast<uint32_t>(k)});
  }
  std::sort(arrived.begin(), arrived.end());
  for (const WallSlot& s : slots_in) {
    const auto it = std::lower_bound(arrived.begin(), arrived.end(), std::pair<uint32_t, uint32_t>{s.id, 0});
    wall_h_[s.w][it->second] = s.h, wall_f_[s.w][it->second] = s.force, wall_touch_[s.w][it->second] = 1;
  }
  n_own_ = n;
}

// The single process's new order (wrap_and_sort: a stable counting sort by
// cell of the old order): g = the particles of all ranks in the cells
// before, plus those of the same cell before in the old order. A cell column
// is one rank's, so the order within a cell is known here; the counts of the
// other cells come from a sum over the ranks.
void Decomposed::order_owned() {
  const size_t cells = grid_.cells();
  std::vector<uint32_t> cell(n_own_), count(cells + 1, 0);
  for (size_t k = 0; k < n_own_; ++k) {
    const auto [cx, cy, cz] = grid_.coords_of(p_.position[k]);
    cell[k] = static_cast<uint32_t>(grid_.cell_index(cx, cy, cz));
    ++count[cell[k] + 1];
  }
  MPI_Allreduce(MPI_IN_PLACE, count.data(), static_cast<int>(cells + 1), MPI_UINT32_T, MPI_SUM, comm_);
  for (size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  cell_start_ = count;  // for a saved state's continuation
  std::vector<uint32_t> order(n_own_);
  for (size_t k = 0; k < n_own_; ++k) order[k] = static_cast<uint32_t>(k);
  std::sort(order.begin(), order.end(),
            [&](uint32_t a, uint32_t b) { return cell[a] != cell[b] ? cell[a] < cell[b] : g_[a] < g_[b]; });
  std::vector<uint32_t> new_g(n_own_);
  for (size_t q = 0; q < n_own_; ++q) {
    const uint32_t k = order[q];
    const uint32_t first = (q > 0 && cell[order[q - 1]] == cell[k]) ? new_g[q - 1] + 1 : count[cell[k]];
    new_g[q] = first;
  }
  auto permute = [&](auto& v) {
    auto copy = v;
    for (size_t q = 0; q < n_own_; ++q) v[q] = copy[order[q]];
  };
  permute(p_.id), permute(p_.material), permute(p_.image), permute(p_.radius), permute(p_.inv_mass);
  permute(p_.inv_inertia), permute(p_.position), permute(p_.velocity), permute(p_.angular_velocity);
  permute(p_.start_position);
  for (size_t w = 0; w < walls_.size(); ++w) permute(wall_h_[w]), permute(wall_f_[w]), permute(wall_touch_[w]);
  g_ = new_g;
}

// Engine::derive_zones: even slabs in y at least kZoneReaches pair reaches
// wide (at most kMaxZones, one below kParallelMinimum particles), a block's
// zone by the mean y of its particles in order. The sum needs every
// particle of the block, and a block of the cell order lies across the
// slabs' cuts, so every rank gets every particle's y (8 bytes a particle per
// rebuild; docs/parallel.md, open questions).
void Decomposed::derive_zones(double r_max) {
  constexpr double kZoneReaches = 24.0;  // engine_internal.h
  constexpr size_t kMaxZones = 64;
  const double ly = sc_.box_y;
  zones_ = 1;
  if (n_total_ >= kParallelMinimum) {
    double pairs_of_slabs = std::floor(ly / (2.0 * kZoneReaches * (2.0 * r_max + skin_)));
    if (!(pairs_of_slabs >= 1.0)) pairs_of_slabs = 1.0;
    zones_ = 2 * static_cast<size_t>(std::min(pairs_of_slabs, kMaxZones / 2.0));
  }
  if (zones_ == 1) return;
  std::vector<double> y(n_total_, 0.0);  // one rank's nonzero per entry: the sum over ranks is exact
  for (size_t k = 0; k < n_own_; ++k) y[g_[k]] = reference_[k].y;
  MPI_Allreduce(MPI_IN_PLACE, y.data(), static_cast<int>(n_total_), MPI_DOUBLE, MPI_SUM, comm_);
  const size_t blocks = (n_total_ + kBlock - 1) / kBlock;
  block_zone_.resize(blocks);
  for (size_t b = 0; b < blocks; ++b) {
    const size_t begin = b * kBlock, end = std::min(n_total_, begin + kBlock);
    double sum = 0.0;
    for (size_t k = begin; k < end; ++k) sum += y[k];
    const double slab = std::floor(sum / static_cast<double>(end - begin) / ly * static_cast<double>(zones_));
    block_zone_[b] = slab >= 1.0 ? static_cast<uint32_t>(std::min(slab, zones_ - 1.0)) : 0;
  }
}

// Ghosts: every particle of the cell columns within the widest stencil's
// reach in x of a rank's slab (periodic), whole columns, so that each cell a
// rank searches holds all its particles.
void Decomposed::exchange_ghosts() {
  double r_max = 0.0;
  for (size_t k = 0; k < n_own_; ++k) r_max = std::max(r_max, p_.radius[k]);
  r_max = all_max(r_max, comm_);
  // Bonded partners too: the longest bond now (its far end as of the last
  // step), which grows by less than a skin before the next rebuild.
  const int reach =
      std::max(grid_.reach_of(r_max, skin_)[0], static_cast<int>(std::ceil((longest_bond_ + 2.0 * skin_) / grid_.hx)));
  const int nx = grid_.nx;
  auto ghost_of = [&](int column, int s) {  // column is within reach of rank s's slab, not in it
    const int a = column_first_[s], b = column_first_[s + 1];
    if (column >= a && column < b) return false;
    const int left = ((a - column) % nx + nx) % nx, right = ((column - (b - 1)) % nx + nx) % nx;
    return std::min(left, right) <= reach;
  };
  send_.assign(P_, {});
  std::vector<std::vector<GhostInit>> out(P_);
  for (size_t k = 0; k < n_own_; ++k) {
    const int column = grid_.coords_of(reference_[k])[0];  // where it was at the rebuild
    for (int s = 0; s < P_; ++s) {
      if (s == me_ || !ghost_of(column, s)) continue;
      send_[s].push_back(static_cast<uint32_t>(k));
      out[s].push_back({p_.id[k],
                        g_[k],
                        p_.material[k],
                        0,
                        {p_.image[k][0], p_.image[k][1]},
                        p_.radius[k],
                        p_.inv_mass[k],
                        p_.inv_inertia[k],
                        p_.position[k],
                        p_.velocity[k],
                        p_.angular_velocity[k]});
    }
  }
  // The counts per source, to place each source's ghosts in a run.
  std::vector<int> send_count(P_), recv_count(P_);
  for (int s = 0; s < P_; ++s) send_count[s] = static_cast<int>(out[s].size());
  MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, comm_);
  const std::vector<GhostInit> in = all_to_all(out, comm_);
  ghost_from_.assign(P_ + 1, n_own_);
  for (int s = 0; s < P_; ++s) ghost_from_[s + 1] = ghost_from_[s] + recv_count[s];
  const size_t n = n_own_ + in.size();
  most_ghosts_ = std::max(most_ghosts_, static_cast<int64_t>(in.size()));
  p_.resize(n);
  g_.resize(n);
  for (size_t a = 0; a < in.size(); ++a) {
    const GhostInit& q = in[a];
    const size_t k = n_own_ + a;
    p_.id[k] = q.id, g_[k] = q.g, p_.material[k] = q.material, p_.image[k] = {q.image[0], q.image[1]};
    p_.radius[k] = q.radius, p_.inv_mass[k] = q.inv_mass, p_.inv_inertia[k] = q.inv_inertia;
    p_.position[k] = q.position, p_.velocity[k] = q.velocity, p_.angular_velocity[k] = q.angular_velocity;
  }
}

// The ghosts' positions, velocities and spins after the drift (every step
// without a rebuild; the lists are the rebuild's).
void Decomposed::forward_ghosts() {
  if (P_ == 1) return;
  std::vector<std::vector<GhostMotion>> out(P_);
  for (int s = 0; s < P_; ++s)
    for (const uint32_t k : send_[s]) out[s].push_back({p_.position[k], p_.velocity[k], p_.angular_velocity[k]});
  const std::vector<GhostMotion> in = all_to_all(out, comm_);
  for (size_t a = 0; a < in.size(); ++a) {
    const size_t k = n_own_ + a;
    p_.position[k] = in[a].position, p_.velocity[k] = in[a].velocity, p_.angular_velocity[k] = in[a].angular_velocity;
  }
}

// NeighborList::find_pairs on this rank's particles (owned and ghosts, whole
// cells): per cell its stencil's candidates in the stencil's order, each
// particle of the cell tested against them by the same rule (found from the
// larger particle, ties by index, here the global index g, and image), the
// pairs with an owned end kept. The single process lists a particle's pairs
// in the order they were found: sorting by (g of i, g of the finder, place in
// the finder's stencil) gives its order restricted to the pairs here.
void Decomposed::find_pairs(const std::vector<HeldContact>& held) {
  const size_t n = p_.size();
  const size_t cells = grid_.cells();
  std::vector<uint32_t> cell(n), start(cells + 1, 0), sorted(n);
  for (size_t k = 0; k < n; ++k) {
    const auto [cx, cy, cz] = grid_.coords_of(p_.position[k]);
    cell[k] = static_cast<uint32_t>(grid_.cell_index(cx, cy, cz));
    ++start[cell[k] + 1];
  }
  for (size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  for (size_t k = 0; k < n; ++k) sorted[k] = static_cast<uint32_t>(k);
  std::sort(sorted.begin(), sorted.end(),
            [&](uint32_t a, uint32_t b) { return cell[a] != cell[b] ? cell[a] < cell[b] : g_[a] < g_[b]; });
  struct Found {
    uint32_t gi, gf, place;  // the sort key
    uint32_t i, j;
    int8_t sx, sy;
  };
  std::vector<Found> found;
  struct Candidate {
    Vec3 x;
    double r;
    uint32_t k;
    uint8_t ahead;
    std::array<int8_t, 2> image;
    std::array<int, 3> offset;
  };
  std::vector<Candidate> stencil;
  auto wrap = [](int c, int n, int& w) {
    w = c >= 0 && c < n ? 0 : static_cast<int>(std::floor(static_cast<double>(c) / n));
    return c - w * n;
  };
  const double box_x = sc_.box_x, box_y = sc_.box_y;
  for (size_t c = 0; c < cells; ++c) {
    const uint32_t a = start[c], b = start[c + 1];
    if (a == b) continue;
    // The cell's coordinates, from any of its particles.
    const auto [cx, cy, cz] = grid_.coords_of(p_.position[sorted[a]]);
    double r_small = INFINITY, r_large = 0.0;
    for (uint32_t q = a; q < b; ++q)
      r_small = std::min(r_small, p_.radius[sorted[q]]), r_large = std::max(r_large, p_.radius[sorted[q]]);
    const std::array<int, 3> cell_reach = grid_.reach_of(r_large, skin_);
    const auto [rx, ry, rz] = cell_reach;
    stencil.clear();
    for (int dz = -rz; dz <= rz; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= grid_.nz) continue;
      for (int dy = -ry; dy <= ry; ++dy) {
        int wy;
        const int y = wrap(cy + dy, grid_.ny, wy);
        for (int dx = -rx; dx <= rx; ++dx) {
          int wx;
          const int x = wrap(cx + dx, grid_.nx, wx);
          const size_t other = grid_.cell_index(x, y, z);
          const Vec3 shift{wx * box_x, wy * box_y, 0.0};
          const uint8_t ahead = wx > 0 || (wx == 0 && wy > 0);
          for (uint32_t q = start[other]; q < start[other + 1]; ++q) {
            const uint32_t k = sorted[q];
            stencil.push_back({p_.position[k] + shift,
                               p_.radius[k],
                               k,
                               ahead,
                               {static_cast<int8_t>(wx), static_cast<int8_t>(wy)},
                               {dx, dy, dz}});
          }
        }
      }
    }
    for (uint32_t q = a; q < b; ++q) {
      const uint32_t i = sorted[q];
      const std::array<int, 3> reach = grid_.reach_of(p_.radius[i], skin_);
      const bool own_reach = reach != cell_reach;
      const Vec3& xi = p_.position[i];
      const double ri = p_.radius[i];
      for (size_t s = 0; s < stencil.size(); ++s) {
        const Candidate& cand = stencil[s];
        const uint32_t j = cand.k;
        if (!owned(i) && !owned(j)) continue;
        const double rj = cand.r;
        const bool from_here = (rj < ri) | ((rj == ri) & ((g_[j] > g_[i]) | ((g_[j] == g_[i]) & (cand.ahead != 0))));
        const double dx = cand.x.x - xi.x, dy = cand.x.y - xi.y, dz = cand.x.z - xi.z;
        const double range = ri + rj + skin_;
        bool pass = from_here & (dx * dx + dy * dy + dz * dz < range * range);
        if (own_reach)
          pass = pass & (std::abs(cand.offset[0]) <= reach[0]) & (std::abs(cand.offset[1]) <= reach[1]) &
                 (std::abs(cand.offset[2]) <= reach[2]);
        if (!pass) continue;
        Found f{0, g_[i], static_cast<uint32_t>(s), i, j, cand.image[0], cand.image[1]};
        if (p_.id[j] < p_.id[i]) {
          std::swap(f.i, f.j);
          f.sx = static_cast<int8_t>(-f.sx);
          f.sy = static_cast<int8_t>(-f.sy);
        }
        f.gi = g_[f.i];
        found.push_back(f);
      }
    }
  }
  std::sort(found.begin(), found.end(), [](const Found& x, const Found& y) {
    return std::tie(x.gi, x.gf, x.place) < std::tie(y.gi, y.gf, y.place);
  });
  const size_t m = found.size();
  pi_.resize(m), pj_.resize(m), shift_.resize(m), hist_.assign(m, ContactHistory{}), touching_.assign(m, 0);
  result_.assign(m, PairArrays::Force{});
  for (size_t k = 0; k < m; ++k) {
    const Found& f = found[k];
    pi_[k] = f.i, pj_[k] = f.j, shift_[k] = {f.sx, f.sy};
    // restore_contacts: the history of the same contact, if one was held.
    HeldContact key{p_.id[f.i],
                    p_.id[f.j],
                    f.sx + p_.image[f.i][0] - p_.image[f.j][0],
                    f.sy + p_.image[f.i][1] - p_.image[f.j][1],
                    {}};
    const auto it = std::lower_bound(held.begin(), held.end(), key);
    if (it != held.end() && it->same_key(key)) {
      hist_[k] = it->h;
      touching_[k] = 1;
    }
  }
}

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
      if (owned(i)) {
        p_.force[i] += r.force_on_i;
        p_.torque[i] += r.torque_on_i;
      }
      if (owned(j)) {
        if (zone_of(i) == zone_of(j)) {
          p_.force[j] -= r.force_on_i;
          p_.torque[j] += r.torque_on_j;
        } else {
          bond_cross_.push_back({j, r.force_on_i, r.torque_on_j});
        }
      }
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
    if (owned(i)) {
      p_.force[i] += f.force_on_i;
      p_.torque[i] += f.torque_on_i;
    }
    if (owned(j)) {
      if (zone_of(i) == zone_of(j)) {
        p_.force[j] -= f.force_on_i;
        p_.torque[j] += f.torque_on_j;
      } else {
        cross_.push_back({j, f.force_on_i, f.torque_on_j});
      }
    }
  }
  pair_excess_ = all_max(max_excess, comm_);
  pair_max_fn_ = all_max(max_fn, comm_);
}

// Engine::finish_forces: the walls on each owned particle, their totals
// summed per fixed block of the single process's order and then over the
// blocks in order, and the second half kick.
void Decomposed::finish(bool kick) {
  const double h = 0.5 * dt_;
  const Vec3 h_gravity = h * sc_.gravity;
  const bool gravity = sc_.gravity.x != 0.0 || sc_.gravity.y != 0.0 || sc_.gravity.z != 0.0;
  double max_ratio = 0.0;
  bool finite = true;
  std::vector<WallForce> contributions;
  for (size_t k = 0; k < n_own_; ++k) {
    for (size_t w = 0; w < walls_.size(); ++w) {  // walls, then tools (Engine::wall_block, tool_block)
      const WallState& surface = walls_[w];
      const double r = p_.radius[k];
      const Vec3& x = p_.position[k];
      double overlap;
      Vec3 normal, surface_velocity;
      if (w < n_walls_) {
        const WallSpec& spec = sc_.walls[w];
        const double s = spec.normal_sign;
        overlap = r - s * (x.z - surface.z);
        normal = {0.0, 0.0, -s};
        surface_velocity = {spec.surface_velocity_x, 0.0, surface.velocity};
      } else {
        const ToolSpec& spec = sc_.tools[w - n_walls_];
        const ToolState tool = tool_state_at(spec, surface.z);
        double dx = 0.0;
        const ToolContact tc = tool_contact(spec, tool, x, r, p_.image[k][0], sc_.box_x, sc_.box_y, &dx);
        overlap = tc.overlap;
        normal = tc.normal;
        surface_velocity = {0.0, 0.0, surface.velocity};
        if (overlap > 0.0) surface_velocity = tool_surface_velocity(spec, tool, surface.velocity, tc, x, dx);
      }
      if (overlap <= 0.0) {
        if (wall_touch_[w][k]) wall_h_[w][k] = ContactHistory{}, wall_f_[w][k] = Vec3{}, wall_touch_[w][k] = 0;
        continue;
      }
      const ContactKinematics c = surface_kinematics(normal, overlap, r, p_.inv_mass[k], p_.velocity[k],
                                                     p_.angular_velocity[k], surface_velocity, dt_);
      const ContactForce f = model_.evaluate_surface<true>(c, model_.surface_cell(w, p_.material[k]), wall_h_[w][k]);
      p_.force[k] += f.force_on_i;
      p_.torque[k] += f.torque_on_i;
      wall_f_[w][k] = f.force_on_i;
      wall_touch_[w][k] = 1;
      contributions.push_back({g_[k], static_cast<uint32_t>(w), f.force_on_i});
      max_ratio = std::max(max_ratio, overlap / r);
    }
    if (!kick) continue;
    p_.velocity[k] += (h * p_.inv_mass[k]) * p_.force[k];
    if (gravity) p_.velocity[k] += h_gravity;
    p_.angular_velocity[k] += (h * p_.inv_inertia[k]) * p_.torque[k];
    const Vec3& x = p_.position[k];
    const Vec3& v = p_.velocity[k];
    finite = finite && std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z);
  }
  surface_ratio_ = all_max(max_ratio, comm_);
  int ok = finite ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm_);
  finite_ = ok != 0;
  // The totals: every rank gets the contacts' forces, sorted into the single
  // process's order; each block's sum, then the blocks' in order (a block
  // without a contact adds nothing: its sum is +0).
  std::vector<WallForce> all = gather(contributions, comm_);
  std::sort(all.begin(), all.end(),
            [](const WallForce& a, const WallForce& b) { return a.w != b.w ? a.w < b.w : a.g < b.g; });
  for (size_t w = 0; w < walls_.size(); ++w) {
    Vec3 total, block_sum;
    size_t block = SIZE_MAX;
    for (const WallForce& c : all) {
      if (c.w != w) continue;
      if (c.g / kBlock != block) {
        if (block != SIZE_MAX) total += block_sum;
        block = c.g / kBlock;
        block_sum = Vec3{};
      }
      block_sum += c.f;
    }
    if (block != SIZE_MAX) total += block_sum;
    walls_[w].force = -total;
  }
}

void Decomposed::check_state() {
  if (!finite_) {
    std::ostringstream s;
    s << "the state became NaN or infinite at step " << step_ << " (t = " << time_ << " s); the time step " << dt_
      << " s may be too large";
    throw SimulationError(s.str());
  }
  double ratio = surface_ratio_;
  if (pair_excess_ > 0.0) {  // largest_pair_overlap_ratio over the pairs here, then the ranks
    double worst = 0.0;
    for (size_t k = 0; k < pi_.size(); ++k) {
      if (!touching_[k]) continue;
      const double r_sum = p_.radius[pi_[k]] + p_.radius[pj_[k]];
      const double overlap =
          r_sum -
          std::sqrt(norm2(separation(p_.position[pi_[k]], p_.position[pj_[k]], shift_[k], sc_.box_x, sc_.box_y)));
      if (overlap > 0.0) worst = std::max(worst, overlap / std::min(p_.radius[pi_[k]], p_.radius[pj_[k]]));
    }
    ratio = std::max(ratio, all_max(worst, comm_));
  }
  if (ratio > sc_.checks.max_overlap_fraction) {
    std::ostringstream s;
    s << "runaway overlap at step " << step_ << " (t = " << time_ << " s): an overlap of " << ratio
      << " of the smaller radius exceeds checks.max_overlap_fraction = " << sc_.checks.max_overlap_fraction
      << "; the time step may be too large, the tool too fast or the load too high";
    throw SimulationError(s.str());
  }
}

// Engine::step, decomposed.
void Decomposed::step() {
  const double h = 0.5 * dt_;
  const Vec3 h_gravity = h * sc_.gravity;
  const bool gravity = sc_.gravity.x != 0.0 || sc_.gravity.y != 0.0 || sc_.gravity.z != 0.0;
  double max_d2 = 0.0;
  for (size_t k = 0; k < n_own_; ++k) {
    p_.velocity[k] += (h * p_.inv_mass[k]) * p_.force[k];
    if (gravity) p_.velocity[k] += h_gravity;
    p_.angular_velocity[k] += (h * p_.inv_inertia[k]) * p_.torque[k];
    p_.position[k] += dt_ * p_.velocity[k];
    max_d2 = std::max(max_d2, norm2(p_.position[k] - reference_[k]));
  }
  max_d2 = all_max(max_d2, comm_);
  const bool rebuild_due = std::sqrt(max_d2) + 0.0 > 0.5 * skin_;  // NeighborList::exceeds_skin, radii constant
  for (size_t w = 0; w < walls_.size(); ++w)
    advance_wall(w < n_walls_ ? sc_.walls[w].stages : sc_.tool_stages[w - n_walls_], walls_[w], step_, time_, dt_);
  if (rebuild_due) rebuild();
  else forward_ghosts();
  pair_pass();
  bond_pass();
  gather_cross();
  finish(true);
  time_ += dt_;
  ++step_;
  check_state();
}

// The state in the single process's order on rank 0: particles by g, pairs
// by (g of i, the order of i's pairs), the walls' contacts; what the outputs
// and Engine's diagnostics read of it.
void Decomposed::gathered(State& out, Diagnostics& d, bool whole) const {
  std::vector<Moving> mine(n_own_);
  for (size_t k = 0; k < n_own_; ++k)
    mine[k] = {p_.id[k],
               g_[k],
               p_.material[k],
               0,
               {p_.image[k][0], p_.image[k][1]},
               p_.radius[k],
               p_.inv_mass[k],
               p_.inv_inertia[k],
               p_.position[k],
               p_.velocity[k],
               p_.angular_velocity[k],
               p_.start_position[k]};
  std::vector<PairRecord> pairs;
  for (size_t k = 0; k < pi_.size(); ++k)
    if (owned(pi_[k]))
      pairs.push_back({hist_[k], result_[k], g_[pi_[k]], g_[pj_[k]], {shift_[k][0], shift_[k][1]}, touching_[k]});
  std::vector<WallSlot> slots;  // by g here
  for (size_t w = 0; w < walls_.size(); ++w)
    for (size_t k = 0; k < n_own_; ++k)
      if (wall_touch_[w][k]) slots.push_back({g_[k], static_cast<uint32_t>(w), wall_h_[w][k], wall_f_[w][k]});
  std::vector<Spent> spent;
  if (whole)
    for (size_t k = 0; k < n_own_; ++k) spent.push_back({p_.force[k], p_.torque[k], reference_[k], g_[k]});
  const std::vector<Spent> all_spent = gather(spent, comm_, 0);
  struct GatheredBond {
    HeldBond bond;
    uint32_t gi, gj;
  };
  std::vector<GatheredBond> bonds;
  for (size_t k = 0; k < bonds_.size(); ++k)
    if (owned(bi_[k])) bonds.push_back({bonds_[k], g_[bi_[k]], g_[bj_[k]]});
  std::vector<GatheredBond> all_bonds = gather(bonds, comm_, 0);
  std::vector<BrokenRecord> all_broken = gather(broken_, comm_, 0);
  const std::vector<Moving> all = gather(mine, comm_, 0);
  std::vector<PairRecord> all_pairs = gather(pairs, comm_, 0);
  const std::vector<WallSlot> all_slots = gather(slots, comm_, 0);
  if (me_ != 0) return;
  const size_t n = all.size();
  ParticleArrays& p = out.particles;
  p.resize(n);
  for (const Moving& m : all) {
    const size_t k = m.g;
    p.id[k] = m.id, p.material[k] = m.material, p.image[k] = {m.image[0], m.image[1]};
    p.radius[k] = m.radius, p.inv_mass[k] = m.inv_mass, p.inv_inertia[k] = m.inv_inertia;
    p.position[k] = m.position, p.velocity[k] = m.velocity, p.angular_velocity[k] = m.angular_velocity;
    p.start_position[k] = m.start_position;
  }
  // A particle's pairs all come from its owner, in order: a stable sort by i.
  std::stable_sort(all_pairs.begin(), all_pairs.end(),
                   [](const PairRecord& a, const PairRecord& b) { return a.gi < b.gi; });
  PairArrays& q = out.pairs;
  const size_t m = all_pairs.size();
  q.i.resize(m), q.j.resize(m), q.shift.resize(m), q.touching.resize(m), q.force.resize(m);
  std::vector<ContactHistory> histories(m);
  for (size_t k = 0; k < m; ++k) {
    q.i[k] = all_pairs[k].gi, q.j[k] = all_pairs[k].gj;
    q.shift[k] = {all_pairs[k].shift[0], all_pairs[k].shift[1]};
    q.touching[k] = all_pairs[k].touching;
    q.force[k] = all_pairs[k].result;
    histories[k] = all_pairs[k].h;
  }
  q.history.assign(histories);
  q.results_current = true;
  for (const Spent& x : all_spent) p.force[x.g] = x.force, p.torque[x.g] = x.torque;
  std::sort(all_bonds.begin(), all_bonds.end(), [](const GatheredBond& x, const GatheredBond& y) {
    return std::tie(x.gi, x.bond.id) < std::tie(y.gi, y.bond.id);
  });
  BondArrays& b = out.bonds;
  const size_t mb = all_bonds.size();
  b.i.resize(mb), b.j.resize(mb), b.image_shift.resize(mb), b.shift.resize(mb), b.radius.resize(mb);
  b.rest_length.resize(mb), b.law.resize(mb), b.intact.resize(mb), b.load.resize(mb);
  for (size_t k = 0; k < mb; ++k) {
    const HeldBond& x = all_bonds[k].bond;
    b.i[k] = all_bonds[k].gi, b.j[k] = all_bonds[k].gj, b.image_shift[k] = x.image_shift;
    b.shift[k] = {static_cast<int8_t>(x.image_shift[0] - p.image[b.i[k]][0] + p.image[b.j[k]][0]),
                  static_cast<int8_t>(x.image_shift[1] - p.image[b.i[k]][1] + p.image[b.j[k]][1])};
    b.radius[k] = x.radius, b.rest_length[k] = x.rest_length, b.law[k] = x.law, b.intact[k] = x.intact;
    b.load[k] = x.load;
  }
  std::sort(all_broken.begin(), all_broken.end(), [](const BrokenRecord& x, const BrokenRecord& y) {
    return std::tie(x.rec.step, x.gi, x.id) < std::tie(y.rec.step, y.gi, y.id);
  });
  out.broken_bonds.clear();
  for (const BrokenRecord& r : all_broken) out.broken_bonds.push_back(r.rec);
  out.walls.assign(walls_.begin(), walls_.begin() + static_cast<std::ptrdiff_t>(n_walls_));
  out.tools.assign(walls_.begin() + static_cast<std::ptrdiff_t>(n_walls_), walls_.end());
  for (auto* group : {&out.walls, &out.tools})
    for (WallState& w : *group) {
      w.history.with_eepa = model_.any_plastic_history();
      w.cover_all(n);
    }
  for (const WallSlot& s : all_slots) {
    WallState& surface = s.w < n_walls_ ? out.walls[s.w] : out.tools[s.w - n_walls_];
    surface.force_on_particle[s.id] = s.force;
    surface.history.set(s.id, s.h);
    surface.touching[s.id] = 1;
  }
  out.time = time_;
  out.step = step_;
  d = diagnostics_of(sc_, model_, out, pair_max_fn_);
}

void Decomposed::save(const std::string& path) const {
  State st;
  Diagnostics d;
  gathered(st, d, true);
  struct Reference {
    Vec3 x;
    uint32_t g;
  };
  std::vector<Reference> mine(n_own_);
  for (size_t k = 0; k < n_own_; ++k) mine[k] = {reference_[k], g_[k]};
  const std::vector<Reference> all = gather(mine, comm_, 0);
  if (me_ != 0) return;
  Continuation& c = st.continuation;
  c.reference_position.resize(n_total_);
  for (const Reference& r : all) c.reference_position[r.g] = r.x;
  c.reference_radius = st.particles.radius;  // radii do not change in a decomposed run
  c.cell_start = cell_start_;
  c.cells = {grid_.nx, grid_.ny, grid_.nz};
  c.grid = {grid_.hx, grid_.hy, grid_.hz, grid_.z0, r_max_};
  c.rebuilds = rebuilds_;
  // The walls' loops of a run resumed from it visit every particle's slot
  // at first (the slots cover them all): no range of the last step.
  c.surface_range.assign(walls_.size(), {0, 0});
  c.surface_range_valid.assign(walls_.size(), 0);
  c.rebuild_due = 0;  // the next step's drift decides
  write_state_file(path, st, sc_.box_x, sc_.box_y);
}

// Engine::adopt, decomposed: the saved order is the single process's (g is
// the index in the file), the grid and the owners those of its last rebuild
// (the columns of the reference positions), its pairs and bonds in the
// file's order, the forces of its last step for the next half kick. The
// zones are those of the last rebuild, from the reference positions.
void Decomposed::adopt(const SavedState& from) {
  const State& st = from.state;
  const Continuation& c = st.continuation;
  const size_t n = st.particles.size();
  if (st.bonds.rest_length.size() != st.bonds.size())
    throw DecompositionRefused("the saved state's bonds have no rest lengths (a state file before version 6): "
                               "resume it as a single process (without mpirun)");
  if (n != n_total_ || c.reference_position.size() != n || st.walls.size() != n_walls_ ||
      st.tools.size() != walls_.size() - n_walls_)
    throw DecompositionRefused("the saved state does not belong to this scenario (another number of particles, "
                               "walls or tools)");
  grid_.nx = c.cells[0], grid_.ny = c.cells[1], grid_.nz = c.cells[2];
  grid_.hx = c.grid[0], grid_.hy = c.grid[1], grid_.hz = c.grid[2], grid_.z0 = c.grid[3];
  r_max_ = c.grid[4];
  grid_.derive_bands(n);
  cell_start_ = c.cell_start;
  if (grid_.nx < P_) {
    std::ostringstream s;
    s << "the box cannot be cut into " << P_ << " slabs: the saved state's neighbour grid has " << grid_.nx
      << " cell columns in x; run on at most " << grid_.nx << " ranks";
    throw DecompositionRefused(s.str());
  }
  column_first_.resize(P_ + 1);
  for (int r = 0; r <= P_; ++r) column_first_[r] = static_cast<int>(static_cast<int64_t>(grid_.nx) * r / P_);
  const ParticleArrays& q = st.particles;
  std::vector<uint32_t> mine;
  for (size_t k = 0; k < n; ++k)
    if (owner_of_column(grid_.coords_of(c.reference_position[k])[0]) == me_) mine.push_back(static_cast<uint32_t>(k));
  resize_owned(mine.size());
  reference_.resize(mine.size());
  for (size_t a = 0; a < mine.size(); ++a) {
    const size_t k = mine[a];
    p_.id[a] = q.id[k], g_[a] = static_cast<uint32_t>(k), p_.material[a] = q.material[k], p_.image[a] = q.image[k];
    p_.radius[a] = q.radius[k], p_.inv_mass[a] = q.inv_mass[k], p_.inv_inertia[a] = q.inv_inertia[k];
    p_.position[a] = q.position[k], p_.velocity[a] = q.velocity[k], p_.angular_velocity[a] = q.angular_velocity[k];
    p_.start_position[a] = q.start_position[k], p_.force[a] = q.force[k], p_.torque[a] = q.torque[k];
    reference_[a] = c.reference_position[k];
    for (size_t w = 0; w < walls_.size(); ++w) {
      const WallState& surface = w < n_walls_ ? st.walls[w] : st.tools[w - n_walls_];
      if (!surface.in_window(k) || !surface.touching[k - surface.first]) continue;
      wall_h_[w][a] = surface.history_of(k), wall_f_[w][a] = surface.force_on(k), wall_touch_[w][a] = 1;
    }
  }
  for (size_t w = 0; w < walls_.size(); ++w) {
    const WallState& x = w < n_walls_ ? st.walls[w] : st.tools[w - n_walls_];
    WallState& y = walls_[w];
    y.z = x.z, y.velocity = x.velocity, y.stage = x.stage, y.stage_start_step = x.stage_start_step;
    y.stage_start_time = x.stage_start_time, y.force = x.force;
  }
  time_ = st.time, step_ = st.step, rebuilds_ = c.rebuilds;
  derive_zones(r_max_);
  // The longest bond, for the ghosts' reach (every rank has the whole state).
  longest_bond_ = 0.0;
  for (size_t k = 0; k < st.bonds.size(); ++k)
    if (st.bonds.intact[k])
      longest_bond_ = std::max(longest_bond_, norm(separation(q.position[st.bonds.i[k]], q.position[st.bonds.j[k]],
                                                              st.bonds.shift[k], sc_.box_x, sc_.box_y)));
  exchange_ghosts();
  std::vector<int64_t> local(n, -1);  // by g
  for (size_t k = 0; k < p_.size(); ++k) local[g_[k]] = static_cast<int64_t>(k);
  const PairArrays& pairs = st.pairs;
  pi_.clear(), pj_.clear(), shift_.clear(), hist_.clear(), touching_.clear(), result_.clear();
  double max_fn = 0.0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const int64_t i = local[pairs.i[k]], j = local[pairs.j[k]];
    const bool own_i = i >= 0 && owned(static_cast<uint32_t>(i)), own_j = j >= 0 && owned(static_cast<uint32_t>(j));
    if (!own_i && !own_j) continue;
    if (i < 0 || j < 0) throw DecompositionRefused("a pair of the saved state reaches beyond the ranks' ghosts");
    pi_.push_back(static_cast<uint32_t>(i)), pj_.push_back(static_cast<uint32_t>(j)), shift_.push_back(pairs.shift[k]);
    hist_.push_back(pairs.history.get(k)), touching_.push_back(pairs.touching[k]);
    result_.push_back(pairs.result(k));
    if (own_i) max_fn = std::max(max_fn, pair_normal_force(st, k, sc_.box_x, sc_.box_y));
  }
  pair_max_fn_ = all_max(max_fn, comm_);  // as Engine::adopt: from the file's record of the last pass
  bonds_.clear();
  const BondArrays& b = st.bonds;
  for (size_t k = 0; k < b.size(); ++k) {
    const int64_t i = local[b.i[k]], j = local[b.j[k]];
    if (!((i >= 0 && owned(static_cast<uint32_t>(i))) || (j >= 0 && owned(static_cast<uint32_t>(j))))) continue;
    HeldBond bond{};
    bond.load = b.load[k], bond.radius = b.radius[k], bond.rest_length = b.rest_length[k];
    bond.id = static_cast<uint32_t>(k);  // the file's order is the bond order; it keeps it from here on
    bond.a = q.id[b.i[k]], bond.b = q.id[b.j[k]];
    bond.image_shift = b.image_shift[k];
    bond.law = b.law[k];
    bond.intact = b.intact[k];
    bonds_.push_back(bond);
  }
  std::vector<HeldBond> none;
  place_bonds(none);
  if (me_ == 0)
    for (size_t k = 0; k < st.broken_bonds.size(); ++k)
      broken_.push_back({st.broken_bonds[k], 0, static_cast<uint32_t>(k)});
}

std::array<int64_t, 2> Decomposed::traffic() const {
  int64_t v[2] = {migrated_, most_ghosts_};
  MPI_Allreduce(MPI_IN_PLACE, &v[0], 1, MPI_INT64_T, MPI_SUM, comm_);
  MPI_Allreduce(MPI_IN_PLACE, &v[1], 1, MPI_INT64_T, MPI_MAX, comm_);
  return {v[0], v[1]};
}

// What the decomposed run does not do yet: refused by name before any step.
void refuse_unsupported(const Scenario& s) {
  auto refuse = [](const std::string& what) {
    throw DecompositionRefused("caldem under MPI does not support " + what +
                               " yet; run it as a single process (without mpirun)");
  };
  if (s.process.kind == ProcessSpec::Kind::nip) refuse("the nip process");
  if (s.thermal.enabled) refuse("heat conduction");
  if (s.checks.on_overlap == CheckSpec::OnOverlap::warn) refuse("checks.on_overlap: warn (the overlap census)");
  if (s.render.snapshot_every > 0 || s.render.snapshot_strain > 0.0 || s.render.snapshot_travel > 0.0 ||
      s.render.paraview_every > 0)
    refuse("snapshots and ParaView files during the run (render.snapshot_*, render.paraview_every)");
  for (const WallSpec& w : s.walls)
    if (w.surface_velocity_x != 0.0) refuse("walls with a surface velocity (a nip element)");
}

}  // namespace

int mpi_rank() {
  int on = 0;
  MPI_Initialized(&on);
  if (!on) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

void finalize_mpi() {
  int on = 0, off = 0;
  MPI_Initialized(&on);
  MPI_Finalized(&off);
  if (on && !off) MPI_Finalize();
}

RunResult run_decomposed(const Scenario& scenario, const RunOptions& options) {
  int on = 0;
  MPI_Initialized(&on);
  if (!on) MPI_Init(nullptr, nullptr);
  MPI_Comm comm = MPI_COMM_WORLD;
  int me = 0, P = 1;
  MPI_Comm_rank(comm, &me);
  MPI_Comm_size(comm, &P);
  if (options.threads > 0) omp_set_num_threads(options.threads);  // rank 0's engine for a process's recorder
  refuse_unsupported(scenario);
  // A saved state: every rank reads the file (each takes its part of it).
  std::unique_ptr<SavedState> saved;
  if (!options.resume_from.empty()) {
    saved = std::make_unique<SavedState>(read_state_file(options.resume_from));
    if (!saved->state.has_continuation())
      throw std::runtime_error(options.resume_from + ": a version 1 state file, which cannot be resumed");
    if (saved->box_x != scenario.box_x || saved->box_y != scenario.box_y)
      throw std::runtime_error(options.resume_from + ": saved in a box of another size than the scenario's");
  }
  const auto start = std::chrono::steady_clock::now();
  Decomposed run(scenario, comm, saved.get());  // throws DecompositionRefused on every rank for too many ranks
  // The output folder, made and locked by rank 0; every rank learns whether it could.
  std::unique_ptr<OutputFolderLock> folder;
  std::string folder_error;
  if (me == 0) try {
      folder = std::make_unique<OutputFolderLock>(options.out_dir);
    } catch (const std::exception& e) {
      folder_error = e.what();
    }
  int folder_ok = folder_error.empty() ? 1 : 0;
  MPI_Bcast(&folder_ok, 1, MPI_INT, 0, comm);
  if (!folder_ok) throw std::runtime_error(me == 0 ? folder_error : "rank 0 could not take the output folder");
  const bool with_bonds = !scenario.bonds.empty();
  TimeSeries series(scenario, with_bonds);
  State st;
  Diagnostics d;
  // A process's recorder reads an Engine: rank 0 keeps one set up from the
  // scenario as the single process is, and gives it the gathered state (the
  // walls alone between rows, which every rank has). Its own stepping is
  // never used.
  std::unique_ptr<Engine> mirror;
  std::unique_ptr<ProcessRecorder> process;
  const bool with_process = scenario.process.kind != ProcessSpec::Kind::none;
  if (with_process && me == 0) {
    mirror = saved ? std::make_unique<Engine>(scenario, saved->state) : std::make_unique<Engine>(scenario);
    process = make_recorder(scenario.process, *mirror);
  }
  saved.reset();
  auto show_walls = [&] {
    State& m = mirror->mutable_state();
    for (size_t w = 0; w < run.walls().size(); ++w) {
      const WallState& x = run.walls()[w];
      WallState& y = w < m.walls.size() ? m.walls[w] : m.tools[w - m.walls.size()];
      y.z = x.z, y.velocity = x.velocity, y.stage = x.stage;
      y.stage_start_step = x.stage_start_step, y.stage_start_time = x.stage_start_time;
      y.force = x.force;
    }
    m.time = run.time();
    m.step = run.steps_done();
  };
  auto record = [&] {
    run.gathered(st, d);
    if (me != 0) return;
    series.record(d, st);
    if (process) {
      mirror->mutable_state() = st;
      process->sample(*mirror);
    }
  };
  if (process) {
    mirror->mutable_state() = State{};
    run.gathered(mirror->mutable_state(), d);
    process->track(*mirror);
  } else if (with_process) {
    run.gathered(st, d);  // collective: rank 0's gather above
  }
  record();
  // RunDriver::at_end: the run's length, or the process's motion done (rank 0 asks its recorder's engine).
  auto at_end = [&] {
    int done = run.at_end() ? 1 : 0;
    if (with_process) {
      if (me == 0 && !done) done = process_done(scenario.process, *mirror) ? 1 : 0;
      MPI_Bcast(&done, 1, MPI_INT, 0, comm);
    }
    return done != 0;
  };
  const int64_t every = std::max<int64_t>(1, scenario.output.every);
  RunResult result;
  result.out_dir = options.out_dir;
  result.stats.threads = 1;  // each rank steps its particles on one thread (docs/parallel.md, open)
  result.stats.ranks = P;
  result.stats.first_step = run.steps_done();
  result.stats.resumed_from = options.resume_from;
  // RunDriver::save_state_if_due: states/state_<step>.cdst every state_every steps.
  auto save_if_due = [&] {
    const int64_t each = scenario.output.state_every;
    if (each <= 0 || run.steps_done() % each != 0) return;
    char name[48];
    std::snprintf(name, sizeof name, "state_%09lld.cdst", static_cast<long long>(run.steps_done()));
    const std::string states = (fs::path(options.out_dir) / "states").string();
    if (me == 0) ensure_directory(states);
    run.save((fs::path(states) / name).string());
  };
  auto write = [&] {
    const std::array<int64_t, 2> traffic = run.traffic();
    result.stats.migrations = traffic[0];
    result.stats.most_ghosts = traffic[1];
    result.stats.steps = run.steps_done();
    result.stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (me != 0) return;
    result.files = {"timeseries.csv", "particles_final.csv", "summary.json"};
    const std::string& dir = options.out_dir;
    write_file_atomically((fs::path(dir) / "timeseries.csv").string(), series.csv());
    write_file_atomically((fs::path(dir) / "particles_final.csv").string(), particles_csv(scenario, st.particles));
    if (process) {
      for (const std::string& f : process->write(dir, result.stats.process_json)) result.files.push_back(f);
      for (const std::string& w : process->warnings()) result.stats.warnings.push_back(w);
    }
    write_file_atomically((fs::path(dir) / "summary.json").string(),
                          summary_json(scenario, st, d, run.time_step(), run.rebuilds(), result.stats));
    if (with_bonds) {
      write_file_atomically((fs::path(dir) / "bonds_broken.csv").string(), broken_bonds_csv(st.broken_bonds));
      result.files.push_back("bonds_broken.csv");
    }
  };
  try {
    std::vector<size_t> stages;
    for (const WallState& w : run.walls()) stages.push_back(w.stage);
    while (!at_end()) {
      run.step();
      if (with_process) {
        // A recorder writes a row when a stage ends (ProcessRecorder::track):
        // then it needs the whole state, which every rank sees coming.
        bool stage_ended = false;
        for (size_t w = 0; w < stages.size(); ++w)
          if (run.walls()[w].stage != stages[w]) stage_ended = true, stages[w] = run.walls()[w].stage;
        if (stage_ended) {
          State full;
          run.gathered(full, d);
          if (me == 0) mirror->mutable_state() = std::move(full);
        }
        if (me == 0) {
          show_walls();
          process->track(*mirror);
        }
      }
      if (run.steps_done() % every == 0 || at_end()) record();
      save_if_due();
      if (me == 0 && options.progress && run.steps_done() % 500 == 0)
        *options.progress << "\r" << scenario.name << ": step " << run.steps_done() << "/" << run.total_steps()
                          << " on " << P << " ranks   " << std::flush;
    }
  } catch (const SimulationError& e) {
    result.stats.error = e.what();
    record();
    write();
    throw;
  }
  if (me == 0 && options.progress) *options.progress << '\n';
  write();
  return result;
}

}  // namespace caldem
