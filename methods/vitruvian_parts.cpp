#include "methods/vitruvian_parts.h"

#include "methods/internal/correspondence_forest.h"

namespace posebench::methods {

std::unique_ptr<Method> MakeVitruvianPartsMethod() {
  return internal::MakeCorrespondenceForestMethod(
      CorrespondenceObjective::kParts,
      "MSIG paper PARTS (Taylor et al. 2012): body-part forest (depth comparisons, Shannon, 31 "
      "parts), leaves repopulated with Vitruvian mean-shift modes -> per-pixel correspondences");
}

}  // namespace posebench::methods
