// Bodies users bring themselves (SMPL exports, scans): any rigged glTF 2.0 file, read with
// tinygltf. A joint-name map gives the glTF node playing each canonical joint; the file's own
// skinning weights are folded onto the canonical joints (a node without an entry passes its weight
// to its nearest mapped ancestor) and cut to the 4 largest. Joint rest positions come from the
// skin's inverse bind matrices.
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "bodymodels/body_model.h"
#include "bodymodels/skeleton.h"

namespace posebench::bodymodels {

struct GltfBodyOptions {
  // glTF node name per canonical joint; nodes without a name are called "node<index>".
  std::array<std::string, kNumJoints> joint_nodes;
};

// Reads the options from a YAML config: `joint_map: {HipCenter: pelvis, Spine: spine1, ...}` with
// every canonical joint name as a key; unknown keys are errors naming the file and key.
GltfBodyOptions LoadGltfBodyConfig(const std::filesystem::path& config_path);

// The skinned mesh of the first node with a mesh and a skin (positions in the mesh node's world
// frame, metres assumed). Bad-input Errors name the file, or the joint_map key that is wrong.
BodyModel LoadGltfBody(const std::filesystem::path& path, const GltfBodyOptions& options);

}  // namespace posebench::bodymodels
