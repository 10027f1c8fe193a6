// Body shapes as in MSIG §5.1.1: the base body deformed by stretching and shrinking limbs along
// their bones and scaling girth, from a small child (1.0 m) to a tall adult (2.0 m). Every shape
// keeps the base mesh's vertex indexing and skinning weights, so a vertex index is the same
// surface point on all shapes.
#pragma once

#include <string>
#include <vector>

#include "bodymodels/body_model.h"

namespace posebench::bodymodels {

struct BodyShape {
  std::string name;
  double height_m = 1.66;  // Height of the shaped rest mesh (feet to top of head).
  double leg_scale = 1.0;  // Bone-length factors relative to a uniform scaling to height_m.
  double arm_scale = 1.0;
  double torso_scale = 1.0;
  double head_scale = 1.0;  // Neck and head.
  double girth = 1.0;       // Scaling across the bones.
};

// The 15 standard shapes, heights 1.0 m to 2.0 m in equal steps: child proportions (large head,
// short legs) at the small end, three girths in turn.
const std::vector<BodyShape>& StandardBodyShapes();

// The base body deformed to `shape`: per limb l with rest bone direction u_l and length factor s_l,
// v' = sum_k w_k (J'_l + (g I + (s_l - g) u_l u_l^T)(v - J_l)), then scaled about the feet to the
// exact height. Joints and tips follow; weights are copied.
BodyModel ApplyBodyShape(const BodyModel& base, const BodyShape& shape);

}  // namespace posebench::bodymodels
