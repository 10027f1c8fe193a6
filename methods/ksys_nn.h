// The `ksys_nn` method, the K-SYS baseline of "Regularity Guaranteed Human Pose Correction"
// (§5.2): the nearest training ES in the skeleton-feature space (Eq. 1, ranked by the cosine
// similarity of Eq. 7), whose GS is merged onto the input ES: the neighbour's GS bone directions
// laid along the ES's own bone lengths from the ES's root. Reads input `estimates` like the other
// correction methods (correction_methods.h). Model file: JSON,
// {"format": "posebench.ksys_nn", "version": 1, "estimate_features": [N x 57],
//  "ground_truth_features": [N x 57]}.
#pragma once

#include <memory>
#include <span>

#include "fitting/skeleton_feature.h"
#include "methods/method.h"

namespace posebench::methods {

inline constexpr int kKsysNnModelVersion = 1;

// The merge: C_root = E_root, C_j = C_parent(j) + |E_j - E_parent(j)| d_j for the other joints in
// index order (parents come first), d the neighbour's GS bone directions.
fitting::JointPositions MergeBoneDirections(const fitting::JointPositions& estimate,
                                            const fitting::BoneDirections& directions);

// The index of the feature in `features` most similar to `query` by Eq. 7; ties go to the lowest
// index. `features` must not be empty.
size_t NearestSkeletonFeature(std::span<const fitting::BoneDirections> features,
                              const fitting::BoneDirections& query);

std::unique_ptr<Method> MakeKsysNnMethod();

}  // namespace posebench::methods
