#include "forest/internal/x_log_x.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"

namespace posebench::forest::internal {
namespace {

TEST(XLogX, TableCountsAndWeightsEqualXLogXBitForBit) {
  const double* table = XLogXTable();
  EXPECT_EQ(XLogX(0.0), 0.0);
  EXPECT_EQ(XLogX(-1.0), 0.0);
  for (int64_t c : {int64_t{0}, int64_t{1}, int64_t{2}, int64_t{1000}, int64_t{kXLogXTableSize - 1},
                    int64_t{kXLogXTableSize}, int64_t{1} << 40}) {
    const auto x = static_cast<double>(c);
    EXPECT_EQ(XLogXOfCount(c, table), XLogX(x)) << c;
    EXPECT_EQ(XLogXOfWeight(x, table), XLogX(x)) << c;
  }
  for (double w : {0.5, 2.25, 1e-300, 70000.5}) EXPECT_EQ(XLogXOfWeight(w, table), XLogX(w)) << w;
}

TEST(PortableLog, MatchesStdLogAndIsExactAtZero) {
  // Log-uniform over the normal range, plus the edges of the mantissa reduction (1, sqrt(2)).
  core::Rng rng = core::Rng::ForItem(13, core::RngStream::kTest, 0);
  std::vector<double> xs = {1.0,
                            2.0,
                            0.5,
                            std::sqrt(2.0),
                            std::nextafter(std::sqrt(2.0), 0.0),
                            std::nextafter(1.0, 0.0),
                            std::nextafter(1.0, 2.0),
                            0x1p-1022,
                            1e308};
  for (int i = 0; i < 20000; ++i) xs.push_back(std::exp(rng.Uniform(-700.0, 700.0)));
  for (int i = 0; i < 20000; ++i) xs.push_back(rng.Uniform(0.5, 2.0));
  double worst = 0.0;
  for (double x : xs) {
    const double want = std::log(x);
    worst = std::max(worst, std::abs(PortableLog(x) - want) / std::max(std::abs(want), 1.0));
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_EQ(PortableXLogX(0.0), 0.0);
  EXPECT_EQ(PortableLog(1.0), 0.0);
  // The same bits whether the compiler vectorises the loop (release builds) or not: one call at a
  // time through a pointer the optimiser cannot see through.
  std::vector<double> batch(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) batch[i] = PortableXLogX(xs[i]);
  double (*volatile one)(double) = PortableXLogX;
  size_t differ = 0;
  for (size_t i = 0; i < xs.size(); ++i) differ += batch[i] != one(xs[i]);
  EXPECT_EQ(differ, 0u);
}

}  // namespace
}  // namespace posebench::forest::internal
