#include "forest/internal/sort_floats.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace posebench::forest::internal {
namespace {

// Order-preserving integer keys of floats, as signed 32-bit integers: the sign bit stays, and
// for negative floats the other bits flip, so larger magnitudes compare lower. The map is its own
// inverse; -0 < +0, and NaNs sort below -inf (negative sign) or above +inf.
inline int32_t SignedKey(uint32_t u) {
  return static_cast<int32_t>(u ^ (static_cast<uint32_t>(static_cast<int32_t>(u) >> 31) >> 1));
}

// LSD radix sort on the unsigned form of the keys (4 passes of 8 bits, passes where every key
// has the same digit skipped).
void RadixSortFloats(std::vector<float>& values) {
  const size_t n = values.size();
  thread_local std::vector<uint32_t> keys, scratch;
  keys.resize(n);
  scratch.resize(n);
  uint32_t histogram[4][256] = {};
  for (size_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, &values[i], sizeof(u));
    u = static_cast<uint32_t>(SignedKey(u)) ^ 0x80000000u;
    keys[i] = u;
    for (int d = 0; d < 4; ++d) ++histogram[d][(u >> (8 * d)) & 0xffu];
  }
  uint32_t* from = keys.data();
  uint32_t* to = scratch.data();
  for (int d = 0; d < 4; ++d) {
    uint32_t* h = histogram[d];
    if (h[(from[0] >> (8 * d)) & 0xffu] == n) continue;  // One digit value: nothing moves.
    uint32_t sum = 0;
    for (int b = 0; b < 256; ++b) {
      const uint32_t c = h[b];
      h[b] = sum;
      sum += c;
    }
    for (size_t i = 0; i < n; ++i) to[h[(from[i] >> (8 * d)) & 0xffu]++] = from[i];
    std::swap(from, to);
  }
  for (size_t i = 0; i < n; ++i) {
    const auto u = static_cast<uint32_t>(SignedKey(from[i] ^ 0x80000000u));
    std::memcpy(&values[i], &u, sizeof(u));
  }
}

#if defined(__SSE2__)
// Compare-exchange of four key pairs: a gets the minima, b the maxima.
inline void CompareExchange(__m128i& a, __m128i& b) {
  const __m128i swap = _mm_and_si128(_mm_xor_si128(a, b), _mm_cmpgt_epi32(a, b));
  a = _mm_xor_si128(a, swap);
  b = _mm_xor_si128(b, swap);
}
inline __m128i Reverse(__m128i v) {
  return _mm_shuffle_epi32(v, _MM_SHUFFLE(0, 1, 2, 3));
}
inline void Transpose(__m128i& a, __m128i& b, __m128i& c, __m128i& d) {
  const __m128i ab_lo = _mm_unpacklo_epi32(a, b), ab_hi = _mm_unpackhi_epi32(a, b);
  const __m128i cd_lo = _mm_unpacklo_epi32(c, d), cd_hi = _mm_unpackhi_epi32(c, d);
  a = _mm_unpacklo_epi64(ab_lo, cd_lo);
  b = _mm_unpackhi_epi64(ab_lo, cd_lo);
  c = _mm_unpacklo_epi64(ab_hi, cd_hi);
  d = _mm_unpackhi_epi64(ab_hi, cd_hi);
}
// The last two steps of a bitonic merge inside one vector: lanes (0, 2), (1, 3), then (0, 1),
// (2, 3).
inline __m128i MergeInVector(__m128i v) {
  __m128i a = _mm_unpacklo_epi64(v, v), b = _mm_unpackhi_epi64(v, v);
  CompareExchange(a, b);
  v = _mm_unpacklo_epi64(a, b);
  a = _mm_shuffle_epi32(v, _MM_SHUFFLE(3, 1, 2, 0));
  b = _mm_shuffle_epi32(v, _MM_SHUFFLE(2, 0, 3, 1));
  CompareExchange(a, b);
  return _mm_unpacklo_epi32(a, b);
}

// Ascending bitonic sort of `count` signed keys (a power of two >= 16, 16-byte aligned): columns
// of 4 x 4 blocks by a 4-key network, transposed into sorted runs of 4, then merges of run pairs
// (the first step against the mirrored partner, so every step sorts ascending).
void BitonicSortKeys(__m128i* v, size_t count) {
  const size_t vectors = count / 4;
  for (size_t g = 0; g < vectors; g += 4) {
    __m128i a = v[g], b = v[g + 1], c = v[g + 2], d = v[g + 3];
    CompareExchange(a, b);
    CompareExchange(c, d);
    CompareExchange(a, c);
    CompareExchange(b, d);
    CompareExchange(b, c);
    Transpose(a, b, c, d);
    v[g] = a;
    v[g + 1] = b;
    v[g + 2] = c;
    v[g + 3] = d;
  }
  for (size_t run = 1; run < vectors; run *= 2) {  // Runs of `run` vectors, sorted.
    for (size_t block = 0; block < vectors; block += 2 * run) {
      __m128i* x = v + block;
      for (size_t i = 0; i < run; ++i) {
        __m128i lo = x[i], hi = Reverse(x[2 * run - 1 - i]);
        CompareExchange(lo, hi);
        x[i] = lo;
        x[2 * run - 1 - i] = Reverse(hi);
      }
      for (size_t step = run / 2; step > 0; step /= 2)
        for (size_t sub = 0; sub < 2 * run; sub += 2 * step)
          for (size_t i = sub; i < sub + step; ++i) CompareExchange(x[i], x[i + step]);
      for (size_t i = 0; i < 2 * run; ++i) x[i] = MergeInVector(x[i]);
    }
  }
}
#endif

}  // namespace

// Small sets go through an SSE2 bitonic network on the keys (padded with the largest key),
// larger ones through the radix sort; both give the keys' order, so equal keys are equal bits.
void SortFloats(std::vector<float>& values) {
  const size_t n = values.size();
  if (n < 2) return;
#if defined(__SSE2__)
  constexpr size_t kMaxNetwork = 256;
  if (n <= kMaxNetwork) {
    size_t count = 16;
    while (count < n) count *= 2;
    alignas(16) int32_t keys[kMaxNetwork];
    for (size_t i = 0; i < n; ++i) {
      uint32_t u;
      std::memcpy(&u, &values[i], sizeof(u));
      keys[i] = SignedKey(u);
    }
    std::fill(keys + n, keys + count, std::numeric_limits<int32_t>::max());
    BitonicSortKeys(reinterpret_cast<__m128i*>(keys), count);
    for (size_t i = 0; i < n; ++i) {
      const auto u = static_cast<uint32_t>(SignedKey(static_cast<uint32_t>(keys[i])));
      std::memcpy(&values[i], &u, sizeof(u));
    }
    return;
  }
#endif
  RadixSortFloats(values);
}

}  // namespace posebench::forest::internal
