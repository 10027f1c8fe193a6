#include "forest/forest.h"

#include <algorithm>

namespace posebench::forest {

std::vector<int> ArgMaxRows(std::span<const float> scores, int row_size) {
  std::vector<int> out;
  if (row_size <= 0) return out;
  const size_t rows = scores.size() / static_cast<size_t>(row_size);
  out.assign(rows, 0);
  for (size_t r = 0; r < rows; ++r) {
    const float* row = scores.data() + r * static_cast<size_t>(row_size);
    out[r] = static_cast<int>(std::max_element(row, row + row_size) - row);
  }
  return out;
}

}  // namespace posebench::forest
