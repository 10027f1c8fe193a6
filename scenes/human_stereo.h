// Dataset kind human_stereo (Lallemand et al., stereo paper): bodies in procedural clothing in
// front of textured floors and walls, seen by a rectified stereo rig out to >= 10 m; SGBM
// disparity and depth, ground-truth disparity and depth, a foreground mask taken from the stereo
// depth (with its errors) next to the true silhouette, part labels, joints and the torso yaw label.
// Config keys and files: docs/datasets.md, section human_stereo.
#pragma once

#include <memory>

#include "scenes/generators.h"

namespace posebench::scenes {

std::unique_ptr<KindGenerator> CreateHumanStereoGenerator(GeneratorConfig& config,
                                                          const GeneratorContext& context);

}  // namespace posebench::scenes
