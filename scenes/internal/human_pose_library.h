// The human scenes' pose library: bodymodels' sampler over the frames of pose.clips within
// pose.frame_range, and pose.procedural_fraction's share of procedural poses after them; and the
// reading of those keys, recorded only when not at their defaults.
#pragma once

#include <cstdint>
#include <vector>

#include "bodymodels/body_model.h"
#include "bodymodels/pose_sampler.h"
#include "scenes/generator_config.h"
#include "scenes/human_scene.h"

namespace posebench::scenes::internal {

// Reads pose.frame_range, pose.procedural_fraction and pose.procedural_poses into `options`.
void ReadPoseSourceKeys(GeneratorConfig& config, HumanSceneOptions* options);

// The mocap samples (unless procedural_fraction is 1), then the procedural ones; a bad-input
// error when it would be empty.
std::vector<bodymodels::PoseSample> BuildPoseLibrary(const HumanSceneOptions& options,
                                                     const bodymodels::BodyModel& base,
                                                     uint64_t seed);

}  // namespace posebench::scenes::internal
