// x ln x over a whole array for MSIG's threshold sweep (forest/msig.cpp): PortableXLogX in place,
// on the widest vector unit the CPU has. Every lane runs the scalar code's IEEE operations, so the
// values are the same bits whichever unit runs them.
#pragma once

#include <cstddef>

namespace posebench::forest::internal {

// x[i] = PortableXLogX(x[i]) for i < n.
void PortableXLogXInPlace(double* x, size_t n);

}  // namespace posebench::forest::internal
