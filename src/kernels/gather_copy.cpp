#include "kernels/gather_copy.hpp"

#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define ROTBENCH_GATHER_COPY 1
#endif

namespace rotbench {

#ifdef ROTBENCH_GATHER_COPY

bool gather_copy_supported() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
}

// Lane l of step i handles element i + l, as llvmpipe's invocation l of an 8-lane step does.
__attribute__((target("avx512f,avx512vl"))) void gather_scatter_copy(const float* src, float* dst,
                                                                     std::size_t n) {
  const __m512i lanes = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m512i index = _mm512_add_epi64(_mm512_set1_epi64(static_cast<std::int64_t>(i)), lanes);
    const __m256i v = _mm512_mask_i64gather_epi32(_mm256_setzero_si256(), 0xFF, index, src, 4);
    _mm512_i64scatter_epi32(dst, index, v, 4);
  }
  for (; i < n; ++i) dst[i] = src[i];
}

#else

bool gather_copy_supported() { return false; }

void gather_scatter_copy(const float* src, float* dst, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = src[i];
}

#endif

}  // namespace rotbench
