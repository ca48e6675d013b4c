#include "core/math/flags.h"

#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

namespace caldem {

size_t compact_flags(const uint8_t* __restrict flag, size_t end, uint32_t base, uint32_t* __restrict list) {
  size_t count = 0, k = 0;
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (; k + 16 <= end; k += 16) {
    const __m128i f = _mm_loadu_si128(reinterpret_cast<const __m128i*>(flag + k));
    const __mmask16 set = _mm_test_epi8_mask(f, f);
    const __m512i index = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(base + k)), lanes);
    // A full 16-lane store: the lanes past the count are overwritten later or
    // lie within the caller's room for end entries.
    _mm512_storeu_si512(list + count, _mm512_maskz_compress_epi32(set, index));
    count += static_cast<size_t>(__builtin_popcount(set));
  }
#endif
  for (; k < end; ++k) {
    list[count] = base + static_cast<uint32_t>(k);
    count += flag[k] != 0;
  }
  return count;
}

}  // namespace caldem
