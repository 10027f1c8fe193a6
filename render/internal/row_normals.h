// RowNormals: a whole image row's standard normal draws from one core::Rng stream at once, bit for
// bit the values that calling rng.Normal() once per value gives, for the sensor models' per-row
// noise.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "core/rng.h"

namespace posebench::render::internal {

// The first n values of rng.Normal() on a fresh stream, bit for bit (Marsaglia's polar method as
// core/rng.cpp computes it: value 2i is u_i s_i, value 2i + 1 is v_i s_i for the i-th accepted
// pair), drawn for a whole row at once: the rejection loop without a branch per candidate, and
// the logarithm and square root only for the pairs whose values are used.
class RowNormals {
 public:
  // Values n .. n + 5 exist (as 0), so that the row loops can read a padding pixel's three.
  explicit RowNormals(int n)
      : n_(n), pairs_((n + 1) / 2), u_(pairs_ + 1), v_(pairs_ + 1), s_(pairs_ + 1), value_(n + 6) {}

  // Draws the values from `rng`; used(i) says whether value i will be read (the others are
  // consumed from the stream all the same but left undefined).
  template <typename Used>
  void Draw(core::Rng& rng, const Used& used) {
    for (size_t count = 0; count < pairs_;) {
      const double u = 2.0 * rng.Uniform() - 1.0;
      const double v = 2.0 * rng.Uniform() - 1.0;
      const double s = u * u + v * v;
      u_[count] = u, v_[count] = v, s_[count] = s;
      count += (s < 1.0 && s != 0.0) ? 1 : 0;
    }
    for (size_t i = 0; i < pairs_; ++i) {
      const int first = static_cast<int>(2 * i);
      if (!used(first) && !(first + 1 < n_ && used(first + 1))) continue;
      const double s = s_[i];
      const double scale = std::sqrt(-2.0 * std::log(s) / s);
      value_[2 * i] = u_[i] * scale;
      if (first + 1 < n_) value_[2 * i + 1] = v_[i] * scale;
    }
  }
  double operator[](int i) const { return value_[static_cast<size_t>(i)]; }

 private:
  int n_;
  size_t pairs_;
  std::vector<double> u_, v_, s_, value_;
};

}  // namespace posebench::render::internal
