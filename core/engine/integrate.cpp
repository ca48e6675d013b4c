// Velocity Verlet's first half kick and drift, and the neighbour update it triggers.
#include <algorithm>

#include <omp.h>

#include "core/engine/engine.h"
#include "core/engine/engine_internal.h"

namespace caldem {

using namespace engine_detail;

// The first half kick and the drift, and in the same pass the largest
// displacement and radius growth since the last neighbour rebuild.
void Engine::half_kick_and_drift() {
  ParticleArrays& p = state_.particles;
  const size_t n = p.size();
  const double h = 0.5 * dt_;
  const Vec3 h_gravity = h * scenario_.gravity;  // a body force: g in each half kick
  const bool gravity = scenario_.gravity.x != 0.0 || scenario_.gravity.y != 0.0 || scenario_.gravity.z != 0.0;
  Continuation& next = state_.continuation;
  const bool have_reference = state_.has_continuation();
  const Vec3* reference = next.reference_position.data();
  const double* reference_radius = next.reference_radius.data();
  double max_d2 = 0.0, max_growth = 0.0;
  reset_blocks();
#pragma omp parallel if (n >= kParallelMinimum) reduction(max : max_d2, max_growth)
  {
    ChunkQueue::Cursor cursor(omp_get_thread_num());
    for (size_t c; chunk_queue_.take(cursor, c);) {
      const size_t end = std::min(n, (c + 1) * kBlock);
      for (size_t k = c * kBlock; k < end; ++k) {
        half_kick(p, k, h, h_gravity, gravity);
        p.position[k] += dt_ * p.velocity[k];
        if (have_reference) {
          max_d2 = std::max(max_d2, norm2(p.position[k] - reference[k]));
          max_growth = std::max(max_growth, p.radius[k] - reference_radius[k]);
        }
      }
    }
  }
  next.rebuild_due = !have_reference || neighbors_.exceeds_skin(max_d2, max_growth);
}

void Engine::update_neighbors() {
  Continuation& next = state_.continuation;
  if (!next.rebuild_due) return;
  next.rebuild_due = 0;
  neighbors_.rebuild(state_, scenario_.box_x, scenario_.box_y);
  std::fill(next.surface_range_valid.begin(), next.surface_range_valid.end(), 0);
  zones_stale_ = true;
  refresh_bonds(true);
}

}  // namespace caldem
