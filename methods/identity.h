// The `identity` method: another method's joint estimates, unchanged. It is the uncorrected
// baseline a pose-correction method must beat, and the simplest chained run (a suite feeds it a
// run's predictions as input `estimates`). Training reads nothing; the model file only names the
// format, {"format": "posebench.identity", "version": 1}, so a chain caches it like any model.
#pragma once

#include <memory>

#include "methods/method.h"

namespace posebench::methods {

inline constexpr int kIdentityModelVersion = 1;

std::unique_ptr<Method> MakeIdentityMethod();

}  // namespace posebench::methods
