#include "methods/msig_corr.h"

#include "methods/internal/correspondence_forest.h"

namespace posebench::methods {

std::unique_ptr<Method> MakeMsigCorrMethod() {
  return internal::MakeCorrespondenceForestMethod(
      CorrespondenceObjective::kMsig,
      "MSIG paper: correspondence forest grown with Metric Space Information Gain (geodesic "
      "kernel, sigma 3 cm), leaves repopulated with Vitruvian mean-shift modes");
}

}  // namespace posebench::methods
