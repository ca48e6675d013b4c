// Below this many items a loop runs on one thread: entering an OpenMP region
// costs microseconds, which dominates small beds (tests, the GUI's small
// scenes). Results do not depend on it: every parallel loop here is
// deterministic for any thread count.
#pragma once

#include <cstddef>

namespace caldem {
inline constexpr std::size_t kParallelMinimum = 2048;
}
