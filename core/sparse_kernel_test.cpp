#include "core/sparse_kernel.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench::core {
namespace {

TEST(SparseKernel, TransposeHoldsEveryEntryOnceWithItsColumnSums) {
  // Rows: 0 -> {0: 0.5, 2: 0.5}, 1 -> {1: 1}, 2 -> {0: 0.25, 2: 0.75}.
  const SparseKernel k =
      SparseKernel::FromRows(3, {0, 2, 3, 5}, {0, 2, 1, 0, 2}, {0.5, 0.5, 1.0, 0.25, 0.75});
  EXPECT_EQ(k.num_nonzeros(), 5u);
  EXPECT_EQ(k.col_begin, (std::vector<int32_t>{0, 2, 3, 5}));
  EXPECT_EQ(k.col_row, (std::vector<int32_t>{0, 2, 1, 0, 2}));
  EXPECT_EQ(k.col_weight, (std::vector<double>{0.5, 0.25, 1.0, 0.5, 0.75}));
  EXPECT_EQ(k.col_sum, (std::vector<double>{0.75, 1.0, 1.25}));
}

TEST(SparseKernel, EuclideanRowsSumToOneWithinTheCutoff) {
  const std::vector<float> points = {0.0f, 0.1f, 0.2f, 5.0f};  // Four points on a line.
  const SparseKernel k = SparseKernel::FromEuclideanPoints(points, 1, 0.1);
  ASSERT_EQ(k.num_points, 4);
  for (int i = 0; i < k.num_points; ++i) {
    double sum = 0.0;
    for (int32_t m = k.row_begin[static_cast<size_t>(i)];
         m < k.row_begin[static_cast<size_t>(i) + 1]; ++m)
      sum += k.weight[static_cast<size_t>(m)];
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  // The far point is its own only neighbour.
  EXPECT_EQ(k.row_begin[4] - k.row_begin[3], 1);
}

TEST(SparseKernel, InconsistentRowsAreRefused) {
  EXPECT_THROW(SparseKernel::FromRows(2, {0, 1, 3}, {0, 1}, {1.0, 1.0}), Error);
  EXPECT_THROW(SparseKernel::FromRows(2, {0, 1, 2}, {0, 2}, {1.0, 1.0}), Error);
  EXPECT_THROW(SparseKernel::FromRows(2, {0, 1, 2}, {0, 1}, {1.0, -1.0}), Error);
}

}  // namespace
}  // namespace posebench::core
