// The threshold bin of many responses at once (how many of a candidate's sorted thresholds are <=
// each response), the inner loop of scoring a candidate's thresholds.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

namespace posebench::forest::internal {

// "How many of the sorted thresholds are <= r" for many responses r: the bin of r. Up to
// kMaxBlockedThresholds thresholds (without NaN) use two levels of SIMD comparisons: blocks of 8
// thresholds, first against the last threshold of every block (which full blocks lie <= r), then
// against the 8 thresholds of the block r falls in; sorted thresholds make each comparison mask a
// prefix of ones, so a count is one bit scan. More thresholds use a fixed-depth branch-free search
// over the thresholds padded with +inf to 2^k - 1 entries. Both equal a binary search over the
// thresholds for every r, NaN included (0).
//
// Built for many responses (Build's num_responses >= kMinBucketResponses), 33 to 128 thresholds
// without NaN and with a finite range may instead be bucketed: j(x) = trunc(clamp((x - t_0) * s,
// 0, B - 1)) with s = B / (t_last - t_0), the same SSE2 operations for thresholds and responses,
// is non-decreasing in x, so a threshold in a lower bucket than r is < r and one in a higher
// bucket is > r. The bin of r is then start[j(r)] (the thresholds in lower buckets) plus how many
// of the <= 8 thresholds from there on are <= r, one 8-wide comparison (later thresholds in the
// window are > r; bucketing is used only when no bucket holds more than 8).
class ThresholdBins {
 public:
  static constexpr size_t kBlock = 8;
  static constexpr size_t kMaxBlockedThresholds = 16 * kBlock;

  static constexpr size_t kMaxCountedThresholds = 32;
  static constexpr size_t kBuckets = 256;
  static constexpr size_t kMinBucketResponses = 4 * kBuckets;

  // num_responses: how many responses will be binned (bucketing pays for its table only for many).
  void Build(std::span<const float> thresholds, size_t num_responses = 0) {
    t_ = thresholds.size();
    blocked_ = t_ <= kMaxBlockedThresholds && std::none_of(thresholds.begin(), thresholds.end(),
                                                           [](float v) { return std::isnan(v); });
#if defined(__SSE2__)
    bucketed_ = blocked_ && t_ > kMaxCountedThresholds && num_responses >= kMinBucketResponses &&
                BuildBuckets(thresholds);
#endif
#if defined(__SSE2__)
    // Few thresholds: Bin4 counts them directly, four responses per comparison.
    counted_ = blocked_ && t_ <= kMaxCountedThresholds;
    if (counted_) {
      // Padded with NaN (never <= r) to whole groups of four thresholds.
      broadcast_.assign(16 * ((t_ + 3) / 4), std::numeric_limits<float>::quiet_NaN());
      for (size_t k = 0; k < 4 * t_; ++k) broadcast_[k] = thresholds[k / 4];
    }
#endif
    if (blocked_) {
      // Blocks 0..num_blocks-1 hold thresholds; block num_blocks is all +inf, for r above them.
      const size_t num_blocks = (t_ + kBlock - 1) / kBlock;
      coarse_groups_ = (num_blocks + 3) / 4;
      padded_.assign((num_blocks + 1) * kBlock, std::numeric_limits<float>::infinity());
      std::copy(thresholds.begin(), thresholds.end(), padded_.begin());
      // Unused coarse lanes are NaN, which is never <= r.
      coarse_.assign(coarse_groups_ * 4, std::numeric_limits<float>::quiet_NaN());
      for (size_t b = 0; b < num_blocks; ++b) coarse_[b] = padded_[b * kBlock + kBlock - 1];
      return;
    }
    size_t size = 1;
    while (size - 1 < t_) size *= 2;
    top_ = size / 2;
    padded_.assign(size - 1, std::numeric_limits<float>::infinity());
    std::copy(thresholds.begin(), thresholds.end(), padded_.begin());
  }
  bool bucketed() const {
#if defined(__SSE2__)
    return bucketed_;
#else
    return false;
#endif
  }
  size_t Bin(float r) const {
#if defined(__SSE2__)
    if (bucketed_) {
      const float four[4] = {r, r, r, r};
      size_t out[4];
      BucketBin4(four, out);
      return out[0];
    }
#endif
    if (blocked_) return BlockedBin(r);
    const float* p = padded_.data();
    size_t lo = 0;
    for (size_t step = top_; step > 0; step >>= 1)
      lo += step & (size_t{0} - static_cast<size_t>(p[lo + step - 1] <= r));
    return lo < t_ ? lo : t_;  // r = +inf counts the padding too.
  }
  // Bin of four responses at once: four independent search chains keep the loads overlapped.
  void Bin4(const float* r, size_t* out) const {
#if defined(__SSE2__)
    if (bucketed_) {
      BucketBin4(r, out);
      return;
    }
    if (counted_) {
      // bin = the number of thresholds <= r: each all-ones comparison lane subtracts 1. Sorted
      // thresholds without NaN make this the bin of the searches (a NaN r counts 0, +inf all).
      const __m128 v = _mm_loadu_ps(r);
      const float* t = broadcast_.data();
      __m128i m0 = _mm_setzero_si128(), m1 = m0, m2 = m0, m3 = m0;  // Four independent sums.
      for (size_t k = 0; k < broadcast_.size(); k += 16) {
        m0 = _mm_add_epi32(m0, _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(t + k), v)));
        m1 = _mm_add_epi32(m1, _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(t + k + 4), v)));
        m2 = _mm_add_epi32(m2, _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(t + k + 8), v)));
        m3 = _mm_add_epi32(m3, _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(t + k + 12), v)));
      }
      const __m128i minus_bin = _mm_add_epi32(_mm_add_epi32(m0, m1), _mm_add_epi32(m2, m3));
      alignas(16) int32_t bins[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(bins),
                      _mm_sub_epi32(_mm_setzero_si128(), minus_bin));
      for (int q = 0; q < 4; ++q) out[q] = static_cast<size_t>(bins[q]);
      return;
    }
#endif
    if (blocked_) {
      for (int q = 0; q < 4; ++q) out[q] = BlockedBin(r[q]);
      return;
    }
    const float* p = padded_.data();
    size_t a = 0, b = 0, c = 0, d = 0;
    for (size_t step = top_; step > 0; step >>= 1) {
      const size_t m = step - 1;
      a += step & (size_t{0} - static_cast<size_t>(p[a + m] <= r[0]));
      b += step & (size_t{0} - static_cast<size_t>(p[b + m] <= r[1]));
      c += step & (size_t{0} - static_cast<size_t>(p[c + m] <= r[2]));
      d += step & (size_t{0} - static_cast<size_t>(p[d + m] <= r[3]));
    }
    out[0] = a < t_ ? a : t_;
    out[1] = b < t_ ? b : t_;
    out[2] = c < t_ ? c : t_;
    out[3] = d < t_ ? d : t_;
  }

 private:
#if defined(__SSE2__)
  // The buckets j(x) of four values (see the class comment); NaN gives 0 (maxps returns its
  // second operand for NaN).
  __m128i Buckets4(__m128 x) const {
    const __m128 scaled =
        _mm_mul_ps(_mm_sub_ps(x, _mm_set1_ps(bucket_origin_)), _mm_set1_ps(bucket_scale_));
    const __m128 clamped = _mm_min_ps(_mm_max_ps(scaled, _mm_setzero_ps()),
                                      _mm_set1_ps(static_cast<float>(kBuckets - 1)));
    return _mm_cvttps_epi32(clamped);
  }
  bool BuildBuckets(std::span<const float> thresholds) {
    bucket_origin_ = thresholds.front();
    bucket_scale_ = static_cast<float>(kBuckets) / (thresholds.back() - thresholds.front());
    if (!(bucket_scale_ > 0.0f) || !std::isfinite(bucket_scale_)) return false;
    bucket_start_.assign(kBuckets + 1, 0);
    for (size_t k = 0; k < t_; k += 4) {
      alignas(16) float x[4];
      for (size_t q = 0; q < 4; ++q) x[q] = thresholds[std::min(k + q, t_ - 1)];
      alignas(16) int32_t j[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(j), Buckets4(_mm_load_ps(x)));
      for (size_t q = 0; q < 4 && k + q < t_; ++q) ++bucket_start_[static_cast<size_t>(j[q]) + 1];
    }
    for (size_t b = 1; b <= kBuckets; ++b) {
      if (bucket_start_[b] > 8) return false;  // One 8-wide comparison must cover a bucket.
      bucket_start_[b] += bucket_start_[b - 1];
    }
    // The thresholds, then 8 x +inf so every window is readable.
    window_.assign(t_ + 8, std::numeric_limits<float>::infinity());
    std::copy(thresholds.begin(), thresholds.end(), window_.begin());
    return true;
  }
  void BucketBin4(const float* r, size_t* out) const {
    const __m128 v = _mm_loadu_ps(r);
    alignas(16) int32_t j[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(j), Buckets4(v));
    for (int q = 0; q < 4; ++q) {
      const auto start = static_cast<size_t>(bucket_start_[static_cast<size_t>(j[q])]);
      const unsigned in_window = LessEqualMask4(window_.data() + start, r[q]) |
                                 LessEqualMask4(window_.data() + start + 4, r[q]) << 4;
      const size_t bin = start + static_cast<size_t>(__builtin_ctz(~in_window));
      out[q] = bin < t_ ? bin : t_;  // r = +inf counts the padding too.
    }
  }
#endif
  // Bit i set when v[i] <= r, for four floats.
  static unsigned LessEqualMask4(const float* v, float r) {
#if defined(__SSE2__)
    return static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(v), _mm_set1_ps(r))));
#else
    return static_cast<unsigned>(v[0] <= r) | static_cast<unsigned>(v[1] <= r) << 1 |
           static_cast<unsigned>(v[2] <= r) << 2 | static_cast<unsigned>(v[3] <= r) << 3;
#endif
  }
  size_t BlockedBin(float r) const {
    unsigned full = 0;  // Bit b: block b lies entirely <= r.
    for (size_t g = 0; g < coarse_groups_; ++g)
      full |= LessEqualMask4(coarse_.data() + 4 * g, r) << (4 * g);
    const auto block = static_cast<size_t>(__builtin_ctz(~full));
    const float* f = padded_.data() + block * kBlock;
    const unsigned in_block = LessEqualMask4(f, r) | LessEqualMask4(f + 4, r) << 4;
    const size_t bin = block * kBlock + static_cast<size_t>(__builtin_ctz(~in_block));
    return bin < t_ ? bin : t_;  // r = +inf counts the padding too.
  }

  std::vector<float> padded_;
  std::vector<float> coarse_;
#if defined(__SSE2__)
  std::vector<float> broadcast_;  // Each threshold four times (counted_).
  bool counted_ = false;
  std::vector<int32_t> bucket_start_;  // Thresholds in lower buckets, per bucket (bucketed_).
  std::vector<float> window_;          // The thresholds padded with 8 x +inf (bucketed_).
  float bucket_origin_ = 0.0f, bucket_scale_ = 0.0f;
  bool bucketed_ = false;
#endif
  size_t top_ = 0, t_ = 0, coarse_groups_ = 0;
  bool blocked_ = false;
};

}  // namespace posebench::forest::internal
