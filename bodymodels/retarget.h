// Retargeting BVH mocap to the canonical skeleton: a joint-name map per source topology picks the
// BVH joint (or end site) that plays each canonical joint; every frame becomes a θ (lbs.h) whose
// bone directions follow the BVH's. Only directions are copied, so the rest poses of source and
// target may differ (CMU's T-pose vs the MakeHuman A-pose); the root trajectory is scaled by the
// ratio of leg lengths.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/bvh.h"
#include "bodymodels/lbs.h"
#include "bodymodels/rig.h"

namespace posebench::bodymodels {

struct RetargetMap {
  std::string topology;                           // "cmu31", "boxing21".
  std::array<std::string, kNumJoints> bvh_joint;  // BVH joint name per canonical joint.
};

// The maps of the two topologies of assimp-testmodels: CMU 01_01/01_03 (31 joints) and
// Boxing_Toes (21 joints).
const RetargetMap& CmuRetargetMap();
const RetargetMap& BoxingRetargetMap();
// The map whose joint names all exist in `motion`; bad-input Error naming the file otherwise.
const RetargetMap& DetectRetargetMap(const BvhMotion& motion);

struct MotionClip {
  std::string name;  // E.g. "bvh_01_01".
  double frame_time_s = 0.0;
  std::vector<PoseVector> poses;  // One θ per frame.
  // The mapped BVH joints per frame, scaled to metres (the targets the poses follow).
  std::vector<std::array<Eigen::Vector3d, kNumJoints>> targets_m;
};

// Retargets every frame of `motion` to `rig`. Root: rotation by Kabsch on the root's three bones;
// single-child joints: the shortest rotation taking the bone onto the target direction (twist
// inherited from the parent); Spine: Kabsch on the vectors to ShoulderCenter and both shoulders
// (it carries the torso's twist); ShoulderCenter: Kabsch on its three bones; leaves: identity.
MotionClip Retarget(const BvhMotion& motion, const RetargetMap& map, const Rig& rig,
                    const std::string& name);

// Reads the data file `id` ("bvh_01_01", "bvh_01_03", "bvh_boxing_toes") and retargets it.
MotionClip LoadMocapClip(const std::string& id, const Rig& rig);
// The three data-file ids, in a fixed order.
const std::vector<std::string>& MocapClipIds();

}  // namespace posebench::bodymodels
