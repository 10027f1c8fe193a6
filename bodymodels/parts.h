// The 31 body parts of Shotton et al. 2011 ("Real-Time Human Pose Recognition in Parts from
// Single Depth Images") as one label per vertex, derived
// deterministically from the rig: each vertex takes its nearest bone segment, the position along
// the bone picks joint blobs (shoulder, elbow, wrist, knee, ankle) or limb parts, and midline parts
// split at x = 0 and at heights. Islands are then merged into a neighbouring part, so every part is
// one connected region.
#pragma once

#include <string_view>
#include <vector>

#include "bodymodels/rig.h"
#include "core/mesh.h"

namespace posebench::bodymodels {

enum class BodyPart : int {
  kLeftUpperHead = 0,
  kRightUpperHead,
  kLeftLowerHead,
  kRightLowerHead,
  kNeck,
  kLeftShoulder,
  kRightShoulder,
  kLeftUpperArm,
  kRightUpperArm,
  kLeftLowerArm,
  kRightLowerArm,
  kLeftElbow,
  kRightElbow,
  kLeftWrist,
  kRightWrist,
  kLeftHand,
  kRightHand,
  kLeftUpperTorso,
  kRightUpperTorso,
  kLeftLowerTorso,
  kRightLowerTorso,
  kLeftUpperLeg,
  kRightUpperLeg,
  kLeftLowerLeg,
  kRightLowerLeg,
  kLeftKnee,
  kRightKnee,
  kLeftAnkle,
  kRightAnkle,
  kLeftFoot,
  kRightFoot,
};
inline constexpr int kNumBodyParts = 31;

std::string_view BodyPartName(int part);
// The part on the other side (LeftHand <-> RightHand); itself for the neck.
int MirrorBodyPart(int part);

// One part label (0..30) per vertex of `mesh` (rest pose, body frame: left is +x).
std::vector<int32_t> LabelBodyParts(const core::TriangleMesh& mesh, const Rig& rig);

}  // namespace posebench::bodymodels
