// Cell list plus Verlet list with a skin.
//
// The list holds every pair closer than r_i + r_j + skin and is rebuilt only
// when the largest displacement plus the largest radius growth since the last
// build exceeds skin / 2 (then no pair can have come into contact unseen).
//
// Wide size ratios (carbon-binder 3.4 um beside NMC 20 um) must not make the
// search quadratic: each pair is found from its larger particle, which scans
// the cells within 2 r_i + skin, on a grid whose cells are a fraction of the
// largest interaction range. A small particle scans a few small cells; a large
// one scans more, but only large particles pay for their reach.
//
// Periodic images: a pair stores the image shift of j relative to i (in box
// lengths, wrapped coordinates), so a box only a few diameters wide, where one
// particle meets several images of another, is handled exactly. Contact
// history is matched across rebuilds by (id_i, id_j, shift in unwrapped
// coordinates), which is invariant when particles wrap.
//
// Cell order: the particles are sorted by cell, and the cells are ordered in
// bands of cell layers in z, from the bottom up: layer 0, layers 1-2, then
// bands of at least kBandParticles particles each (CellGrid::derive_bands). Within a
// band come first the cells of the front half of the rows in y
// (y < L_y / 2), layer by layer upwards, then those of the back half, layer
// by layer upwards in the two bottom bands and downwards above them; each
// layer row by row, x fastest. The engine's two threads each take one half of
// the width (Engine::derive_shares), so each thread's particles lie in one
// run of memory per band. Long runs matter even where the threads share no
// data: a core's prefetchers read on past the end of its run into the other
// core's lines, and short runs made a streaming pass 1.4 times as long on
// two threads as on one (bench/run_boundaries).
// The order does not depend on the number of threads. A wall reaches a few
// layers at the bottom or the top; its window (z_range) is one run of
// particles: a floor's the layers it reaches and at most the front half of
// one more (while it reaches no higher than layer 2), a top wall's just the
// layers it reaches (while they lie in the top band: where the back halves go
// downwards, the upper layers of both halves of a band meet in its middle).
//
// Determinism: particles are processed in cell order in contiguous chunks per
// thread and the chunks are concatenated in order, so the pair list is the
// same for any thread count.
//
// Owner order: the pairs are grouped by their particle i (the lower id, the
// one that gets force.on_i), in the order they were found, so the pairs of
// particle k are [owned_start()[k], owned_start()[k + 1]). The force pass
// adds each pair to both its particles as it evaluates them, in list order
// (the engine's zones, Engine::derive_zones).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/model/state.h"
#include "core/neighbor/cell_grid.h"

namespace caldem {

class NeighborList {
 public:
  void set_skin(double skin) { skin_ = skin; }
  double skin() const { return skin_; }

  // True when a rebuild is due, from the largest squared displacement and
  // radius growth since the last rebuild (the engine measures them while it
  // moves the particles, against the reference of State::continuation).
  bool exceeds_skin(double max_d2, double max_growth) const { return std::sqrt(max_d2) + max_growth > 0.5 * skin_; }

  // Wraps positions, sorts particles by cell, rebuilds the pair list and carries
  // the history of pairs in contact. Builds the per-particle pair lists, and
  // leaves its reference state in state.continuation.
  void rebuild(State& state, double box_x, double box_y);

  int64_t rebuild_count() const { return rebuilds_; }
  // The re-sort of the last rebuild: the particle now at index k was at last_order()[k].
  const std::vector<uint32_t>& last_order() const { return order_; }

  // The list of a state's last rebuild (state.continuation, a resumed run) on
  // the same particle order and pair list; the per-particle pair lists are
  // rebuilt from the pairs. A pair list that is not in owner order (a state
  // file of an older caldem) is put in it, stably.
  void restore(State& state);

  // Index range [first, last) of the particles that can be within `reach`
  // above z_lo and below z_hi (particles are sorted by bands of cell layers
  // in z, and move and grow less than skin / 2 between rebuilds): a wall loop
  // visits only these. `reach` should be the largest radius. All particles
  // after a restore, until the next rebuild: the state may have been saved
  // by a caldem whose cells were in another order.
  std::array<size_t, 2> z_range(double z_lo, double z_hi, double reach) const;
  double largest_radius() const { return r_max_; }
  // The farthest apart two particles' centres can be and still be a pair.
  double pair_reach() const { return 2.0 * r_max_ + skin_; }

  // Pairs whose i is particle k: [owned_start()[k], owned_start()[k + 1]).
  const std::vector<uint32_t>& owned_start() const { return owned_start_; }
  // With heat conduction (pairs.with_heat), the pairs whose j is particle k,
  // in pair order: partners()[partner_start()[k] ...  partner_start()[k + 1]).
  // Both empty without.
  const std::vector<uint32_t>& partner_start() const { return partner_start_; }
  const std::vector<uint32_t>& partners() const { return partners_; }

  // Whether a position is within limits::kWrapsPerBox box lengths in x and y
  // and kFarZ in z: one beyond (a particle flung out, a runaway the other
  // checks miss) would overflow the image counters and the cell grid.
  static bool in_domain(const Vec3& x, double box_x, double box_y);

  // Whether particle i (centre xi, radius ri) lists its pair with candidate j
  // of its stencil (centre (xj, yj, zj) in the candidate's image): each pair
  // is found once, from its larger particle, ties by index and then by the
  // image that lies ahead, and only when closer than r_i + r_j + skin. The
  // indices may be of any order both ends share (the decomposed run's
  // global indices). No branch: flag_candidates vectorises its loop over it.
  static bool finds_pair(uint32_t i, const Vec3& xi, double ri, uint32_t j, double xj, double yj, double zj, double rj,
                         bool ahead, double skin) {
    const bool from_here = (rj < ri) | ((rj == ri) & ((j > i) | ((j == i) & ahead)));
    // The same operations as Vec3 d = (x_j + image offset) - x_i and norm2(d).
    const double dx = xj - xi.x, dy = yj - xi.y, dz = zj - xi.z;
    const double range = ri + rj + skin;
    return from_here & (dx * dx + dy * dy + dz * dz < range * range);
  }

 private:
  // A contact's key within the bucket of its i's id (old_start_): the id of j
  // and the image shift in unwrapped coordinates.
  struct ContactKey {
    uint32_t b;
    int32_t sx, sy;
    bool operator==(const ContactKey&) const = default;
  };
  static ContactKey contact_key(const ParticleArrays& p, const PairArrays& pairs, size_t k);

  double skin_ = 0.0;
  int64_t rebuilds_ = 0;

  CellGrid grid_;
  bool restored_ = false;  // cells and particles as a state file had them, until the next rebuild
  double r_max_ = 0;
  std::vector<uint32_t> cell_of_, cell_start_, order_;  // the cell order (see the top): CellGrid

  // Per-thread pair buffers, concatenated in thread order.
  struct Candidate {
    uint32_t i, j;
    int8_t sx, sy;
  };
  std::vector<std::vector<Candidate>> thread_pairs_;

  // The candidates of one cell's stencil (find_pairs): the particles of the
  // cells within reach of its largest particle, in the order of the scan,
  // their positions shifted to the image of the stencil's cell. Scratch of
  // one thread; it only grows. A line of its own: `count` is written often.
  struct alignas(64) Stencil {
    size_t count = 0;
    std::vector<double> x, y, z, r;
    std::vector<uint32_t> j;
    std::vector<uint8_t> image_ahead;           // the image lies ahead of i's: ties are found from here
    std::vector<std::array<int8_t, 2>> image;   // (wx, wy)
    std::array<std::vector<int8_t>, 3> offset;  // cell offset from the stencil's centre (set when mixed)
    std::vector<uint8_t> flag;                  // per candidate, for the particle being tested
    std::vector<uint32_t> hit;                  // the candidates that pass
    void append(const ParticleArrays& p, uint32_t first, uint32_t last, int wx, int wy, double box_x, double box_y);
    void mark(size_t from, const std::array<int, 3>& cell_offset);
  };
  std::vector<Stencil> thread_stencil_;
  template <bool kReach>
  static void flag_candidates(const Stencil& c, size_t count, uint32_t i, const Vec3& xi, double ri, double skin,
                              const std::array<int, 3>& reach, uint8_t* flag);

  // History carried over: the contacts whose i has id a are records
  // [old_start_[a], old_start_[a + 1]) (save_contacts), packed as bytes: the
  // key, the tangential spring and, with EEPA, its part (carried_bytes_ each).
  // They lie in the storage of the pair list's results, which a rebuild does
  // not need (the force pass after it writes every result), so carrying costs
  // no memory of its own (at 10^6 particles ~90 MB); in carry_spill_
  // only when they do not fit there (EEPA beds where nearly every pair touches).
  static constexpr size_t kKeyBytes = sizeof(ContactKey), kSpringBytes = sizeof(Vec3),
                          kEepaBytes = sizeof(HistoryArrays::Eepa);
  std::vector<uint32_t> old_start_;
  std::byte* carried_ = nullptr;
  size_t carried_bytes_ = 0;
  bool carried_eepa_ = false;
  std::vector<std::byte> carry_spill_;
  ContactKey carried_key(size_t s) const;
  ContactHistory carried_history(size_t s) const;

  std::vector<uint32_t> owned_start_, partner_start_, partners_, fill_;

  // Throws SimulationError for a particle outside in_domain, before a
  // rebuild changes the state.
  void check_domain(const State& state, double box_x, double box_y) const;
  static constexpr double kFarZ = 1000.0;  // m: 100 times the geometry's limit (io/limits.h)
  void save_contacts(State& state);        // into the storage of state.pairs.force
  void wrap_and_sort(State& state, double box_x, double box_y);
  void find_pairs(State& state, double box_x, double box_y);
  void restore_contacts(State& state);
  void build_partners(State& state);
};

}  // namespace caldem
