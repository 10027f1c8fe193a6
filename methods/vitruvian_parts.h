// The `vitruvian_parts` method (PARTS in the MSIG paper §5.1.1, after Taylor et al. 2012, "The
// Vitruvian manifold"): a correspondence forest (methods/correspondence_forest.h) whose trees are
// grown with the Shannon objective over the 31 body parts, the leaves repopulated with mean-shift
// modes of the Vitruvian-embedding points; predicts human_correspondences and human_parts (the
// part of each pixel's predicted vertex).
#pragma once

#include <memory>

#include "methods/method.h"

namespace posebench::methods {

std::unique_ptr<Method> MakeVitruvianPartsMethod();

}  // namespace posebench::methods
