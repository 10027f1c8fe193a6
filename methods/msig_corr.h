// The `msig_corr` method (MSIG in the MSIG paper §5.1.1): the correspondence forest of
// `vitruvian_parts` (methods/correspondence_forest.h) with the same data and settings, but the
// trees grown with Metric Space Information Gain (Eq. 11-14) on the canonical body's discretisation
// with the geodesic kernel of Eq. 9-10 (sigma 3 cm); predicts human_correspondences and
// human_parts.
#pragma once

#include <memory>

#include "methods/method.h"

namespace posebench::methods {

std::unique_ptr<Method> MakeMsigCorrMethod();

}  // namespace posebench::methods
