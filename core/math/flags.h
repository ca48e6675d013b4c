// Lists of the set entries of byte-flag arrays (0 or 1 per item): the inner
// loops that vectorise write one flag per item without branches, and the
// items that pass are listed afterwards in order.
#pragma once

#include <cstddef>
#include <cstdint>

namespace caldem {

// Writes base + k for the k < end with flag[k] != 0 to list, in order;
// returns how many. With AVX-512, sixteen flags at a time by a compress of
// their indices (a scalar loop of this was a tenth of a step of the force
// loop); with AVX2, eight at a time from a table. list must have room for end
// entries.
size_t compact_flags(const uint8_t* flag, size_t end, uint32_t base, uint32_t* list);

}  // namespace caldem
