// The chunk queue (core/engine/parallel.h): every chunk of a loop is taken
// exactly once, a thread takes its own share first and in its order, and a
// thread done with its share takes what is left of the others'.
#include <gtest/gtest.h>

#include <vector>

#include "core/engine/parallel.h"

namespace caldem {
namespace {

std::vector<size_t> drain(ChunkQueue& queue, int thread) {
  ChunkQueue::Cursor cursor(thread);
  std::vector<size_t> taken;
  for (size_t c; queue.take(cursor, c);) taken.push_back(c);
  return taken;
}

TEST(ChunkQueue, ContiguousRangesGiveEachThreadItsRangeInOrder) {
  ChunkQueue queue;
  queue.reset(10, 2);
  EXPECT_EQ(drain(queue, 1), (std::vector<size_t>{5, 6, 7, 8, 9, 0, 1, 2, 3, 4}));
}

TEST(ChunkQueue, AnOrderGivesEachThreadItsShareThenTheOthers) {
  // Thread 0 owns chunks 0, 1, 4, 5; thread 1 owns 2, 3, 6 (slabs of a bed).
  const std::vector<uint32_t> order{0, 1, 4, 5, 2, 3, 6};
  const std::vector<uint32_t> starts{0, 4, 7};
  ChunkQueue queue;
  queue.reset(order.data(), starts.data(), 2);
  ChunkQueue::Cursor zero(0);
  size_t c = 0;
  ASSERT_TRUE(queue.take(zero, c));
  EXPECT_EQ(c, 0u);
  // Thread 1 runs alone from here: its share, then what thread 0 left.
  EXPECT_EQ(drain(queue, 1), (std::vector<size_t>{2, 3, 6, 1, 4, 5}));
  EXPECT_FALSE(queue.take(zero, c));
}

TEST(ChunkQueue, APlainResetAfterAnOrderCountsTheChunksAgain) {
  const std::vector<uint32_t> order{3, 2, 1, 0};
  const std::vector<uint32_t> starts{0, 2, 4};
  ChunkQueue queue;
  queue.reset(order.data(), starts.data(), 2);
  EXPECT_EQ(drain(queue, 0), (std::vector<size_t>{3, 2, 1, 0}));
  queue.reset(4, 2);
  EXPECT_EQ(drain(queue, 0), (std::vector<size_t>{0, 1, 2, 3}));
}

}  // namespace
}  // namespace caldem
