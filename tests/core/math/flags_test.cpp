// compact_flags (core/math/flags.h): the listed indices are those of the set
// flags, in order, whatever the vector path of the build (AVX-512, AVX2 or
// scalar) and however the set flags fall across its groups of 8 and 16.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "core/math/flags.h"

namespace caldem {
namespace {

std::vector<uint32_t> listed(const std::vector<uint8_t>& flag, uint32_t base) {
  std::vector<uint32_t> list(flag.size() + 16, 0xdeadbeefu);  // the caller's room, and some
  list.resize(compact_flags(flag.data(), flag.size(), base, list.data()));
  return list;
}

std::vector<uint32_t> expected(const std::vector<uint8_t>& flag, uint32_t base) {
  std::vector<uint32_t> list;
  for (size_t k = 0; k < flag.size(); ++k)
    if (flag[k] != 0) list.push_back(base + static_cast<uint32_t>(k));
  return list;
}

TEST(CompactFlags, ListsTheSetFlagsInOrderForEveryLengthAndDensity) {
  std::mt19937 random(7);
  for (size_t n = 0; n <= 70; ++n) {
    for (const double density : {0.0, 0.1, 0.5, 0.9, 1.0}) {
      std::vector<uint8_t> flag(n);
      for (uint8_t& f : flag) f = std::uniform_real_distribution<double>(0.0, 1.0)(random) < density ? 1 : 0;
      const uint32_t base = static_cast<uint32_t>(1000 * n);
      EXPECT_EQ(listed(flag, base), expected(flag, base)) << "n = " << n << ", density " << density;
    }
  }
}

TEST(CompactFlags, EachOfEightPositionsAloneAndEveryByteOfEightFlags) {
  // All 256 patterns of one group of eight, in the low and the high half of a
  // group of sixteen, so that every entry of a table of positions is used.
  for (unsigned pattern = 0; pattern < 256; ++pattern) {
    for (const size_t offset : {size_t{0}, size_t{8}, size_t{19}}) {
      std::vector<uint8_t> flag(40, 0);
      for (unsigned b = 0; b < 8; ++b) flag[offset + b] = (pattern >> b & 1u) ? 1 : 0;
      EXPECT_EQ(listed(flag, 5), expected(flag, 5)) << "pattern " << pattern << ", offset " << offset;
    }
  }
}

}  // namespace
}  // namespace caldem
