// The `skeleton_simulator` method: the estimated skeletons (ES) a skeleton_pairs dataset stores —
// the dataset's systematic-error simulator standing in for a depth-based skeleton tracker — as a
// joint prediction file, so that the simulator is an estimator like any other and its predictions
// feed pose correction through a chain (input `estimates`). It reads no input; training writes
// only {"format": "posebench.skeleton_simulator", "version": 1}.
#pragma once

#include <memory>

#include "methods/method.h"

namespace posebench::methods {

inline constexpr int kSkeletonSimulatorModelVersion = 1;

std::unique_ptr<Method> MakeSkeletonSimulatorMethod();

}  // namespace posebench::methods
