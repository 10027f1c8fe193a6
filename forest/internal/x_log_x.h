// x ln x, the term of every entropy the objectives score (Shannon, PARTS, MSIG Eq. 14), with
// 0 ln 0 = 0. One family, two roundings, each bit-identical wherever it is used:
//  - XLogX and its integer table (XLogXOfCount, XLogXOfWeight): libm's std::log; a table entry
//    is exactly XLogX of its integer, so integer counts and double weights score bit for bit
//    alike (the trainer's integer class counts rely on it).
//  - PortableLog / PortableXLogX: IEEE double operations only, the same on every x86-64 machine
//    and for any vector width the compiler gives the loops that call it (MSIG's sweep).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace posebench::forest::internal {

// x ln x for x > 0, else 0 (std::log).
inline double XLogX(double x) {
  return x > 0.0 ? x * std::log(x) : 0.0;
}

// XLogX of the integers 0..kXLogXTableSize-1: the logarithm dominates the scoring of integer
// class counts otherwise.
constexpr int kXLogXTableSize = 1 << 16;
const double* XLogXTable();

// XLogX of an integer count c >= 0, from the table where it has the value.
inline double XLogXOfCount(int64_t c, const double* table) {
  if (c < kXLogXTableSize) return table[c];
  const auto x = static_cast<double>(c);
  return x * std::log(x);
}

// XLogX of a weight w, from the table when w is an integer it holds.
inline double XLogXOfWeight(double w, const double* table) {
  if (w < kXLogXTableSize) {
    const auto i = static_cast<int>(w);
    if (static_cast<double>(i) == w) return table[i];
  }
  return XLogX(w);
}

// ln x for normal x > 0, from IEEE double operations only (no libm, no table): x = 2^e m with m
// in [sqrt(1/2), sqrt(2)), and ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| < 0.1716, summed to
// s^19 (truncation < 1e-16 relative).
inline double PortableLog(double x) {
  // With t = bits(x) + 2^63 - bits(sqrt(1/2)), the top 12 bits of t are e + 2048, where e is the
  // exponent of x plus one where its mantissa is >= sqrt(2) (the carry); only 64-bit adds, masks
  // and logical shifts, which SSE2 has for every lane.
  constexpr uint64_t kBias = 0x8000000000000000ULL - 0x3fe6a09e667f3bcdULL;
  constexpr uint64_t kTop12 = 0xfff0000000000000ULL;
  const auto bits = std::bit_cast<uint64_t>(x);
  const uint64_t t = bits + kBias;
  const double m = std::bit_cast<double>(bits - (t & kTop12) + 0x8000000000000000ULL);
  // e as a double, exactly: 2^52 + (e + 2048) has those integer bits as its mantissa.
  const double e = std::bit_cast<double>((t >> 52) | 0x4330000000000000ULL) - (0x1p52 + 2048.0);
  const double f = m - 1.0;  // Exact (Sterbenz).
  const double s = f / (2.0 + f);
  const double z = s * s;
  // 2 atanh(s) = 2 s (1 + z / 3 + z^2 / 5 + ...), z = s^2 < 0.0295: to z^9 (Horner).
  double series = 1.0 / 19.0;
  for (double c :
       {1.0 / 17.0, 1.0 / 15.0, 1.0 / 13.0, 1.0 / 11.0, 1.0 / 9.0, 1.0 / 7.0, 1.0 / 5.0, 1.0 / 3.0})
    series = c + z * series;
  const double log_m = 2.0 * s + 2.0 * s * (z * series);
  constexpr double kLn2 = 0.6931471805599453094;
  return e * kLn2 + log_m;
}

// x ln x for x >= 0 with PortableLog, which is finite for 0 and subnormals (it reads them as
// numbers in [1, 2) times 2^-1023), so 0 gives exactly 0 without a branch and loops over it
// vectorise.
inline double PortableXLogX(double x) {
  return x * PortableLog(x);
}

}  // namespace posebench::forest::internal
