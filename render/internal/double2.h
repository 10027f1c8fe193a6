// D2, two doubles in one SSE2 register, for the kinect_v1 model's row loops: the same IEEE
// operations as scalar code two pixels at a time, so the vector code's bytes are the scalar
// model's (see the comment on D2).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace posebench::render::internal {

// Two doubles at once, for the kinect_v1 row loops: SSE2 (the x86-64 baseline; no -march flag
// needed) where the compiler has it, else the same operations one element at a time. Addition,
// subtraction, multiplication, division and square root are correctly rounded IEEE operations at
// any vector width, and Min / Max / Select / the comparisons are defined lane by lane exactly as
// the scalar expressions they replace, so every result is bit for bit that of the scalar code.
struct D2 {
#if defined(__SSE2__)
  __m128d v;
  static D2 Set(double a) {
    return {_mm_set1_pd(a)};
  }
  static D2 Set(double lo, double hi) {
    return {_mm_set_pd(hi, lo)};
  }
  static D2 Load(const double* p) {
    return {_mm_loadu_pd(p)};
  }
  static D2 LoadFloats(const float* p) {  // (double) p[0], (double) p[1]
    return {_mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))))};
  }
  void Store(double* p) const {
    _mm_storeu_pd(p, v);
  }
  void StoreFloats(float* p) const {  // (float) of each lane, rounded to nearest as a cast is
    _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_castps_si128(_mm_cvtpd_ps(v)));
  }
  D2 RoundedToFloat() const {
    return {_mm_cvtps_pd(_mm_cvtpd_ps(v))};
  }  // (double) (float) a
  double Lo() const {
    return _mm_cvtsd_f64(v);
  }
  double Hi() const {
    return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v));
  }
  friend D2 operator+(D2 a, D2 b) {
    return {_mm_add_pd(a.v, b.v)};
  }
  friend D2 operator-(D2 a, D2 b) {
    return {_mm_sub_pd(a.v, b.v)};
  }
  friend D2 operator*(D2 a, D2 b) {
    return {_mm_mul_pd(a.v, b.v)};
  }
  friend D2 operator/(D2 a, D2 b) {
    return {_mm_div_pd(a.v, b.v)};
  }
  friend D2 Sqrt(D2 a) {
    return {_mm_sqrt_pd(a.v)};
  }
  friend D2 Abs(D2 a) {
    return {_mm_andnot_pd(_mm_set1_pd(-0.0), a.v)};
  }
  // a < b ? a : b and a > b ? a : b lane by lane (std::min(b, a) and std::max(b, a)).
  friend D2 Min(D2 a, D2 b) {
    return {_mm_min_pd(a.v, b.v)};
  }
  friend D2 Max(D2 a, D2 b) {
    return {_mm_max_pd(a.v, b.v)};
  }
  // Comparisons give all-ones or all-zero lanes.
  friend D2 operator<(D2 a, D2 b) {
    return {_mm_cmplt_pd(a.v, b.v)};
  }
  friend D2 operator<=(D2 a, D2 b) {
    return {_mm_cmple_pd(a.v, b.v)};
  }
  friend D2 operator>(D2 a, D2 b) {
    return {_mm_cmpgt_pd(a.v, b.v)};
  }
  friend D2 operator>=(D2 a, D2 b) {
    return {_mm_cmpge_pd(a.v, b.v)};
  }
  friend D2 operator&(D2 a, D2 b) {
    return {_mm_and_pd(a.v, b.v)};
  }
  friend D2 operator|(D2 a, D2 b) {
    return {_mm_or_pd(a.v, b.v)};
  }
  // mask ? a : b lane by lane.
  friend D2 Select(D2 mask, D2 a, D2 b) {
    return {_mm_or_pd(_mm_and_pd(mask.v, a.v), _mm_andnot_pd(mask.v, b.v))};
  }
  friend bool Any(D2 mask) {
    return _mm_movemask_pd(mask.v) != 0;
  }
  // The integer part (truncation towards zero) of lanes with |a| < 2^31.
  friend D2 Trunc31(D2 a) {
    return {_mm_cvtepi32_pd(_mm_cvttpd_epi32(a.v))};
  }
  // Lanes holding integers in [-2^31, 2^31) as int.
  void StoreInts(int* p) const {
    const __m128i i = _mm_cvttpd_epi32(v);
    p[0] = _mm_cvtsi128_si32(i);
    p[1] = _mm_cvtsi128_si32(_mm_shuffle_epi32(i, 1));
  }
#else
  double e[2];
  static D2 Set(double a) {
    return {{a, a}};
  }
  static D2 Set(double lo, double hi) {
    return {{lo, hi}};
  }
  static D2 Load(const double* p) {
    return {{p[0], p[1]}};
  }
  static D2 LoadFloats(const float* p) {
    return {{p[0], p[1]}};
  }
  void Store(double* p) const {
    p[0] = e[0], p[1] = e[1];
  }
  void StoreFloats(float* p) const {
    p[0] = static_cast<float>(e[0]), p[1] = static_cast<float>(e[1]);
  }
  D2 RoundedToFloat() const {
    return {{static_cast<float>(e[0]), static_cast<float>(e[1])}};
  }
  double Lo() const {
    return e[0];
  }
  double Hi() const {
    return e[1];
  }
  template <typename F>
  static D2 Map(D2 a, D2 b, F f) {
    return {{f(a.e[0], b.e[0]), f(a.e[1], b.e[1])}};
  }
  static double Mask(bool b) {
    return std::bit_cast<double>(b ? ~uint64_t{0} : uint64_t{0});
  }
  static bool IsSet(double m) {
    return std::bit_cast<uint64_t>(m) != 0;
  }
  friend D2 operator+(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x + y; });
  }
  friend D2 operator-(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x - y; });
  }
  friend D2 operator*(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x * y; });
  }
  friend D2 operator/(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x / y; });
  }
  friend D2 Sqrt(D2 a) {
    return {{std::sqrt(a.e[0]), std::sqrt(a.e[1])}};
  }
  friend D2 Abs(D2 a) {
    return {{std::abs(a.e[0]), std::abs(a.e[1])}};
  }
  friend D2 Min(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x < y ? x : y; });
  }
  friend D2 Max(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x > y ? x : y; });
  }
  friend D2 operator<(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(x < y); });
  }
  friend D2 operator<=(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(x <= y); });
  }
  friend D2 operator>(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(x > y); });
  }
  friend D2 operator>=(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(x >= y); });
  }
  friend D2 operator&(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(IsSet(x) && IsSet(y)); });
  }
  friend D2 operator|(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(IsSet(x) || IsSet(y)); });
  }
  friend D2 Select(D2 mask, D2 a, D2 b) {
    return {{IsSet(mask.e[0]) ? a.e[0] : b.e[0], IsSet(mask.e[1]) ? a.e[1] : b.e[1]}};
  }
  friend bool Any(D2 mask) {
    return IsSet(mask.e[0]) || IsSet(mask.e[1]);
  }
  friend D2 Trunc31(D2 a) {
    return {{static_cast<double>(static_cast<int>(a.e[0])),
             static_cast<double>(static_cast<int>(a.e[1]))}};
  }
  void StoreInts(int* p) const {
    p[0] = static_cast<int>(e[0]), p[1] = static_cast<int>(e[1]);
  }
#endif
};

}  // namespace posebench::render::internal
