#include "core/sparse_kernel.h"

#include <cmath>
#include <utility>

#include "core/error.h"

namespace posebench::core {

SparseKernel SparseKernel::FromRows(int num_points, std::vector<int32_t> row_begin,
                                    std::vector<int32_t> neighbour, std::vector<double> weight) {
  const char* key = "forest.metric_kernel";
  if (num_points < 1) throw core::Error::BadInput(key, "needs at least one point");
  if (row_begin.size() != static_cast<size_t>(num_points) + 1 || row_begin.front() != 0 ||
      static_cast<size_t>(row_begin.back()) != neighbour.size() ||
      neighbour.size() != weight.size())
    throw core::Error::BadInput(key, "row offsets do not match the neighbour lists");
  for (int i = 0; i < num_points; ++i)
    if (row_begin[static_cast<size_t>(i)] > row_begin[static_cast<size_t>(i) + 1])
      throw core::Error::BadInput(key, "row offsets must not decrease");
  for (size_t k = 0; k < neighbour.size(); ++k) {
    if (neighbour[k] < 0 || neighbour[k] >= num_points)
      throw core::Error::BadInput(key, "neighbour index out of range");
    if (!(weight[k] >= 0.0)) throw core::Error::BadInput(key, "weights must be >= 0");
  }
  SparseKernel k;
  k.num_points = num_points;
  k.col_begin.assign(static_cast<size_t>(num_points) + 1, 0);
  for (int32_t j : neighbour) ++k.col_begin[static_cast<size_t>(j) + 1];
  for (int j = 0; j < num_points; ++j)
    k.col_begin[static_cast<size_t>(j) + 1] += k.col_begin[static_cast<size_t>(j)];
  k.col_row.resize(neighbour.size());
  k.col_weight.resize(neighbour.size());
  std::vector<int32_t> fill(k.col_begin.begin(), k.col_begin.end() - 1);
  for (int i = 0; i < num_points; ++i) {
    for (int32_t m = row_begin[static_cast<size_t>(i)]; m < row_begin[static_cast<size_t>(i) + 1];
         ++m) {
      const auto slot =
          static_cast<size_t>(fill[static_cast<size_t>(neighbour[static_cast<size_t>(m)])]++);
      k.col_row[slot] = i;
      k.col_weight[slot] = weight[static_cast<size_t>(m)];
    }
  }
  k.row_begin = std::move(row_begin);
  k.neighbour = std::move(neighbour);
  k.col_sum.assign(static_cast<size_t>(num_points), 0.0);
  for (int j = 0; j < num_points; ++j)
    for (int32_t m = k.col_begin[static_cast<size_t>(j)];
         m < k.col_begin[static_cast<size_t>(j) + 1]; ++m)
      k.col_sum[static_cast<size_t>(j)] += k.col_weight[static_cast<size_t>(m)];
  k.weight = std::move(weight);
  return k;
}

SparseKernel SparseKernel::FromEuclideanPoints(std::span<const float> points, int dim, double sigma,
                                               double cutoff_sigmas) {
  if (dim < 1 || points.size() % static_cast<size_t>(dim) != 0)
    throw core::Error::BadInput("forest.metric_points", "size is not a multiple of dim");
  if (!(sigma > 0.0)) throw core::Error::BadInput("forest.metric_sigma", "must be positive");
  const int v = static_cast<int>(points.size() / static_cast<size_t>(dim));
  const double cutoff2 = cutoff_sigmas * cutoff_sigmas * sigma * sigma;
  std::vector<int32_t> row_begin{0}, neighbour;
  std::vector<double> weight;
  for (int i = 0; i < v; ++i) {
    double row_sum = 0.0;
    const size_t first = weight.size();
    for (int j = 0; j < v; ++j) {
      double d2 = 0.0;
      for (int d = 0; d < dim; ++d) {
        const double diff = static_cast<double>(points[static_cast<size_t>(i * dim + d)]) -
                            points[static_cast<size_t>(j * dim + d)];
        d2 += diff * diff;
      }
      if (d2 > cutoff2) continue;
      const double w = std::exp(-d2 / (2.0 * sigma * sigma));  // Eq. 9 before normalisation.
      neighbour.push_back(j);
      weight.push_back(w);
      row_sum += w;
    }
    for (size_t m = first; m < weight.size(); ++m) weight[m] /= row_sum;  // 1/Z of Eq. 9.
    row_begin.push_back(static_cast<int32_t>(neighbour.size()));
  }
  return FromRows(v, std::move(row_begin), std::move(neighbour), std::move(weight));
}

}  // namespace posebench::core
