#include "forest/internal/x_log_x.h"

#include <vector>

namespace posebench::forest::internal {

const double* XLogXTable() {
  static const std::vector<double> table = [] {
    std::vector<double> t(kXLogXTableSize);
    for (int i = 0; i < kXLogXTableSize; ++i) t[static_cast<size_t>(i)] = XLogX(i);
    return t;
  }();
  return table.data();
}

}  // namespace posebench::forest::internal
