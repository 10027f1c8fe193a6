// A procedural body with the canonical skeleton, generated in code: the surface of a union of
// capsules around the bones (an A-pose adult, 1.7 m), extracted by marching tetrahedra as one
// closed connected mesh, and rigged with the same bone-heat weights as the MakeHuman body. For
// unit tests (small and fast) and as a fallback when the Debian data is absent.
#pragma once

#include "bodymodels/body_model.h"

namespace posebench::bodymodels {

struct CapsuleBodyOptions {
  double grid_step_m = 0.025;  // Marching-tetrahedra cell size; smaller gives a finer mesh.
};

BodyModel MakeCapsuleBody(const CapsuleBodyOptions& options = {});

}  // namespace posebench::bodymodels
