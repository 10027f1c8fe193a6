#include "core/rng.h"

#include <cmath>

namespace posebench::core {

Rng Rng::ForItem(uint64_t seed, uint64_t stream, uint64_t item) {
  const uint64_t key = HashCombine(HashCombine(seed, stream), item);
  return Rng(key, Mix64(key ^ 0xD1B54A32D192ED03ull));
}

Rng::Rng(uint64_t seed, uint64_t sequence) {
  // PCG32's seeding procedure; the increment must be odd.
  increment_ = (sequence << 1u) | 1u;
  state_ = 0;
  NextU32();
  state_ += Mix64(seed);
  NextU32();
}

Rng Rng::FromPcgReferenceSeed(uint64_t initstate, uint64_t initseq) {
  Rng rng(0);
  rng.increment_ = (initseq << 1u) | 1u;
  rng.state_ = 0;
  rng.NextU32();
  rng.state_ += initstate;
  rng.NextU32();
  return rng;
}

uint32_t Rng::UniformInt(uint32_t n) {
  // Lemire's nearly divisionless method: multiply, reject the small biased band.
  uint64_t m = uint64_t{NextU32()} * n;
  auto low = static_cast<uint32_t>(m);
  if (low < n) {
    const uint32_t threshold = (0u - n) % n;
    while (low < threshold) {
      m = uint64_t{NextU32()} * n;
      low = static_cast<uint32_t>(m);
    }
  }
  return static_cast<uint32_t>(m >> 32);
}

int64_t Rng::UniformInt(int64_t lo, int64_t hi) {
  const uint64_t range = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo);  // hi - lo.
  if (range < std::numeric_limits<uint32_t>::max()) {
    return lo + static_cast<int64_t>(UniformInt(static_cast<uint32_t>(range + 1)));
  }
  if (range == std::numeric_limits<uint64_t>::max()) return static_cast<int64_t>(NextU64());
  // Rejection sampling on the smallest power-of-two mask covering the range.
  uint64_t mask = range;
  mask |= mask >> 1;
  mask |= mask >> 2;
  mask |= mask >> 4;
  mask |= mask >> 8;
  mask |= mask >> 16;
  mask |= mask >> 32;
  uint64_t value = 0;
  do {
    value = NextU64() & mask;
  } while (value > range);
  return static_cast<int64_t>(static_cast<uint64_t>(lo) + value);
}

double Rng::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double scale = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * scale;
  has_spare_normal_ = true;
  return u * scale;
}

}  // namespace posebench::core
