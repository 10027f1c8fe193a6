#include "forest/internal/x_log_x_array.h"

#include "forest/internal/x_log_x.h"

namespace posebench::forest::internal {
namespace {

void XLogXLoop(double* x, size_t n) {
  for (size_t i = 0; i < n; ++i) x[i] = PortableXLogX(x[i]);
}

#if defined(__x86_64__) && defined(__GNUC__)
// The same loop with 4-wide AVX2 lanes instead of SSE2's 2. The build contracts no a * b + c into
// a fused multiply-add (-ffp-contract=off) and AVX2 alone has none to offer, so each lane rounds
// exactly as the scalar code does.
[[gnu::target("avx2")]] void XLogXLoopAvx2(double* x, size_t n) {
  for (size_t i = 0; i < n; ++i) x[i] = PortableXLogX(x[i]);
}

// And 8-wide AVX-512 lanes.
[[gnu::target("avx512f")]] void XLogXLoopAvx512(double* x, size_t n) {
  for (size_t i = 0; i < n; ++i) x[i] = PortableXLogX(x[i]);
}
#endif

}  // namespace

void PortableXLogXInPlace(double* x, size_t n) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx512) {
    XLogXLoopAvx512(x, n);
    return;
  }
  if (avx2) {
    XLogXLoopAvx2(x, n);
    return;
  }
#endif
  XLogXLoop(x, n);
}

}  // namespace posebench::forest::internal
