// What identifies a correspondence-forest model file (methods/correspondence_forest.h): the
// forest tags and the metadata format name of each objective's method.
#pragma once

#include <string_view>

#include "forest/forest.h"
#include "methods/correspondence_forest.h"

namespace posebench::methods::internal {

// Depth comparisons, the objective's tag, mean-shift-mode leaves.
forest::ForestTags CorrespondenceForestTags(CorrespondenceObjective objective);
// "posebench.vitruvian_parts" or "posebench.msig_corr".
std::string_view CorrespondenceFormatName(CorrespondenceObjective objective);

}  // namespace posebench::methods::internal
