// A sparse kernel matrix over a discretised metric space U' = {u'_1..u'_V} (MSIG paper Eq. 10):
// row i lists the neighbours J_i,m of u'_i and their weights K_i,m, with the transpose alongside.
// Any metric works: the body surface with geodesic distances (bodymodels) or Euclidean points.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace posebench::core {

struct SparseKernel {
  int num_points = 0;              // V
  std::vector<int32_t> row_begin;  // V + 1 offsets into neighbour / weight.
  std::vector<int32_t> neighbour;  // J_i,m
  std::vector<double> weight;      // K_i,m
  // The transpose, for scattering one bin's mass to the rows that read it.
  std::vector<int32_t> col_begin;
  std::vector<int32_t> col_row;
  std::vector<double> col_weight;
  std::vector<double>
      col_sum;  // Per column j: sum_i K_i,j, the smoothed mass one sample at j adds.

  size_t num_nonzeros() const { return weight.size(); }

  // From rows given as (neighbour, weight) lists; builds the transpose. Weights must be >= 0.
  // Throws a bad-input core::Error when the rows are inconsistent.
  static SparseKernel FromRows(int num_points, std::vector<int32_t> row_begin,
                               std::vector<int32_t> neighbour, std::vector<double> weight);
  // Euclidean point set (num_points x dim), kernel of Eq. 9 k = exp(-d^2 / (2 sigma^2)) truncated
  // at cutoff_sigmas * sigma, each row normalised to sum to one.
  static SparseKernel FromEuclideanPoints(std::span<const float> points, int dim, double sigma,
                                          double cutoff_sigmas = 3.0);
};

}  // namespace posebench::core
