// Below this many items a loop runs on one thread: entering an OpenMP region
// costs microseconds, which dominates small beds (tests, the GUI's small
// scenes). Results do not depend on it: every parallel loop here is
// deterministic for any thread count.
#pragma once

#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace caldem {
inline constexpr std::size_t kParallelMinimum = 2048;

// Chunks of a loop for a team of threads: each thread owns a range of chunks
// (a contiguous one, what schedule(static) would give it, or its part of a
// given order of the chunks: the same share in every loop keeps its data in
// its core's cache) and takes them from the front; a thread done with its own
// takes what is left of the others'. A thread the system holds back (the
// GUI, another process) thus does not stall the team at the loop's end.
// Every chunk is taken exactly once; a loop whose chunks write only their
// own slots gives the same result whoever runs them.
//
//   queue.reset(chunks, threads);            // serial, before the region
//   #pragma omp parallel
//   { ChunkQueue::Cursor cur(omp_get_thread_num());
//     for (size_t c; queue.take(cur, c);) work(c); }
class ChunkQueue {
 public:
  struct Cursor {
    explicit Cursor(int thread) : thread(thread) {}
    int thread;
    int tried = 0;  // ranges found empty, from the thread's own on
  };

  // Allocates only when the team grows.
  void reset(std::size_t chunks, int threads) {
    if (threads < 1) threads = 1;
    if (static_cast<int>(ranges_.size()) < threads) ranges_ = std::vector<Range>(threads);
    threads_ = threads;
    order_ = nullptr;
    for (int t = 0; t < threads; ++t) {
      ranges_[t].next.store(chunks * t / threads, std::memory_order_relaxed);
      ranges_[t].end = chunks * (t + 1) / threads;
    }
  }

  // Thread t owns chunks order[starts[t]], ..., order[starts[t + 1] - 1];
  // `order` lists every chunk once (starts[0] = 0, starts[threads] = the
  // number of chunks) and must outlive the loop.
  void reset(const std::uint32_t* order, const std::uint32_t* starts, int threads) {
    assert(threads >= 1 && starts[0] == 0);
    if (static_cast<int>(ranges_.size()) < threads) ranges_ = std::vector<Range>(threads);
    threads_ = threads;
    order_ = order;
    for (int t = 0; t < threads; ++t) {
      ranges_[t].next.store(starts[t], std::memory_order_relaxed);
      ranges_[t].end = starts[t + 1];
    }
  }

  bool take(Cursor& cur, std::size_t& chunk) {
    while (cur.tried < threads_) {
      Range& r = ranges_[(cur.thread + cur.tried) % threads_];
      if (r.next.load(std::memory_order_relaxed) < r.end) {
        const std::size_t c = r.next.fetch_add(1, std::memory_order_relaxed);
        if (c < r.end) {
          chunk = order_ ? order_[c] : c;
          return true;
        }
      }
      ++cur.tried;
    }
    return false;
  }

 private:
  struct alignas(64) Range {
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  std::vector<Range> ranges_;
  int threads_ = 1;
  const std::uint32_t* order_ = nullptr;  // null: chunk c is the c-th
};

}  // namespace caldem
