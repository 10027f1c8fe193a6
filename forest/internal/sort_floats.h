// Sorting floats by their bits: the threshold pools of ChooseThresholds (candidate_thresholds.h).
#pragma once

#include <vector>

namespace posebench::forest::internal {

// Ascending sort by the floats' order-preserving bit keys (-0 before +0; NaNs below -inf or
// above +inf by their sign bit), so equal keys are equal bits: an SSE2 bitonic network on up to
// 256 values, a radix sort above.
void SortFloats(std::vector<float>& values);

}  // namespace posebench::forest::internal
