// What the files of the decomposed run share (core/parallel/, private; the
// interface is decomposed_run.h): the records that travel between ranks and
// the class that steps one rank's part of the bed. Its stages live in files
// of their own: exchange.cpp (migration, the single process's order,
// ghosts), pair_search.cpp (the pairs of the cell walk), force_passes.cpp
// (pairs and bonds), surfaces.cpp (walls and tools, the second half kick),
// states.cpp (the gathered state, saved states and their resume) and
// decomposed.cpp (set-up and the step); decomposed_run.cpp drives it.
//
// Each rank steps its own particles with the engine's arithmetic, particle
// by particle, and adds every force to a particle in the order the single
// process adds it: the single process's pair order is its cell order
// (neighbor/neighbor_list.h) restricted to the pairs a rank holds, so each
// rank sorts its pairs by the key of that order (the global index of i, of
// the particle that found the pair, and the place of the other in the
// finder's stencil).
#pragma once

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "core/engine/engine.h"
#include "core/engine/engine_internal.h"
#include "core/io/state_file.h"
#include "core/model/scenario.h"
#include "core/neighbor/cell_grid.h"
#include "core/parallel/collectives.h"
#include "core/parallel/decomposed_run.h"

namespace caldem::decomposed_detail {

using engine_detail::kBlock;

// What travels between ranks.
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

// Particle k of p as it travels, with its index g in the single process's
// order; and a record put into place k of p (g is the caller's).
inline Moving as_moving(const ParticleArrays& p, size_t k, uint32_t g) {
  return {p.id[k],
          g,
          p.material[k],
          0,
          {p.image[k][0], p.image[k][1]},
          p.radius[k],
          p.inv_mass[k],
          p.inv_inertia[k],
          p.position[k],
          p.velocity[k],
          p.angular_velocity[k],
          p.start_position[k]};
}
inline GhostInit as_ghost(const ParticleArrays& p, size_t k, uint32_t g) {
  const Moving m = as_moving(p, k, g);
  return {m.id,       m.g,           m.material, 0,          {m.image[0], m.image[1]}, m.radius,
          m.inv_mass, m.inv_inertia, m.position, m.velocity, m.angular_velocity};
}
template <class Record>  // Moving or GhostInit
void put(ParticleArrays& p, size_t k, const Record& q) {
  p.id[k] = q.id, p.material[k] = q.material, p.image[k] = {q.image[0], q.image[1]};
  p.radius[k] = q.radius, p.inv_mass[k] = q.inv_mass, p.inv_inertia[k] = q.inv_inertia;
  p.position[k] = q.position, p.velocity[k] = q.velocity, p.angular_velocity[k] = q.angular_velocity;
  if constexpr (requires { q.start_position; }) p.start_position[k] = q.start_position;
}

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

// What the decomposition did over a run (summary.json's `decomposition`).
struct DecompositionStats {
  int64_t migrations = 0;   // particles that changed rank (not the first share-out)
  int64_t most_ghosts = 0;  // the most ghosts a rank held after a rebuild
  int64_t recuts = 0;       // rebuilds that moved the cuts to follow the work
  // The most loaded rank's work over the mean at a rebuild: with the cuts
  // in use after the last rebuild, and the largest found at a rebuild with
  // the cuts the ranks had stepped with (before a re-cut; the first share-out's).
  double imbalance = 1.0, most_imbalance = 1.0;
  // Per rank: the seconds it spent in MPI calls (waiting for the others
  // included) and the bytes it handed to MPI for the others (collectives.h).
  std::vector<double> mpi_seconds, mpi_bytes;
};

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
  // Collective: what the decomposition did over the run.
  DecompositionStats traffic() const;
  // The slabs are re-cut at a rebuild when the most loaded rank has more
  // than kRecutAbove times the mean work and the new cuts lower it by
  // kRecutGain of the mean (`cut_columns`).
  static constexpr double kRecutAbove = 1.1, kRecutGain = 0.05;

 private:
  const Scenario& sc_;
  MPI_Comm comm_;
  int me_ = 0, P_ = 1;
  size_t n_total_ = 0;
  double dt_ = 0, skin_ = 0;
  Model model_;
  int64_t step_ = 0, total_steps_ = 0, rebuilds_ = 0;
  double time_ = 0;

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

  CellGrid grid_;                            // the single process's (core/neighbor/cell_grid.h), from the whole bed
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
  void add_to_ends(uint32_t i, uint32_t j, const Vec3& force_on_i, const Vec3& torque_on_i, const Vec3& torque_on_j,
                   std::vector<CrossEnd>& cross);

  int64_t migrated_ = 0, most_ghosts_ = 0, recuts_ = 0;
  double imbalance_ = 1.0, most_imbalance_ = 1.0;
  // The cuts that follow the work: a column's work is its particles' 1 +
  // half the pairs and intact bonds each is an end of (as of the last rebuild).
  void cut_columns(const std::vector<double>& weight);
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
  template <bool kOneLaw, bool kPlastic, class Evaluate>
  void pair_batch(const uint32_t* list, size_t count, Evaluate& evaluate_law, double& max_excess, double& max_fn);
  void finish(bool kick);
  void check_state();
  void resize_owned(size_t n);
  void adopt(const SavedState& from);

  // Per pair, the ends this rank adds (derive_pair_ends, after the pairs are set).
  enum PairEnds : uint8_t { kAddI = 1, kAddJ = 2, kCrossJ = 4 };
  std::vector<uint8_t> pair_ends_;
  void derive_pair_ends();

  // The step loop's buffers, kept so that it allocates nothing: the
  // collectives', forward_ghosts' and finish's (the walls' contacts of this
  // rank, of all ranks, merged, and each wall's running sums).
  CollectiveScratch scratch_;
  std::vector<std::vector<GhostMotion>> ghost_out_;
  std::vector<GhostMotion> ghost_in_;
  std::vector<WallForce> wall_mine_, wall_all_, wall_merged_;
  std::vector<size_t> run_bounds_;
  struct WallSums {
    Vec3 total, block_sum;
    size_t block = SIZE_MAX;
  };
  std::vector<WallSums> wall_sums_;
  void merge_rank_runs();

  // find_pairs' scratch: a pair as found; a candidate of a cell's stencil
  // (shifted to the image of the cell's particles).
  struct Found {
    uint32_t i, j;
    int8_t sx, sy;
  };
  struct Candidate {
    Vec3 x;
    double r;
    uint32_t k;
    uint8_t ahead;
    std::array<int8_t, 2> image;
    std::array<int, 3> offset;
  };
  std::vector<uint32_t> search_cell_, search_start_, search_sorted_, search_fill_;
  std::vector<Found> found_, found_ordered_;
  std::vector<Candidate> stencil_;
};

}  // namespace caldem::decomposed_detail
