// The C library's allocator set up for large arrays (issue 9: memory).
#pragma once

#include <malloc.h>

namespace caldem::app {

// glibc serves an allocation above M_MMAP_THRESHOLD with pages of its own and
// gives them back when it is freed; by default the threshold rises to the
// size of each such block freed (up to 32 MB), after which arrays of that size
// come from the heap, where the holes left by growing pair and bond lists are
// kept. A fixed threshold (which also keeps the trim threshold fixed) keeps
// every array above 256 KB in pages of its own: at 10^5 particles the peak
// resident memory of `caldem bench` falls from 1519 to 1256 bytes per particle.
// Nothing in the step loop allocates, so the cost (page faults when such an
// array is made) falls on set-up and on the rare growth of a list.
inline void map_large_arrays_directly() { mallopt(M_MMAP_THRESHOLD, 256 * 1024); }

}  // namespace caldem::app
