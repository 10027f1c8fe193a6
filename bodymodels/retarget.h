// Retargeting BVH mocap to the canonical skeleton: a joint-name map per source topology picks the
// BVH joint (or end site) that plays each canonical joint; every frame becomes a θ (lbs.h) whose
// bone directions follow the BVH's. Only directions are copied, so the rest poses of source and
// target may differ (CMU's T-pose vs the MakeHuman A-pose); the root trajectory is scaled by the
// ratio of leg lengths.
//
// Bones and what they follow (bone = parent joint -> child joint of the canonical tree):
//  * "axial" bones (every bone except the four below): the BVH's own world direction between the
//    two mapped BVH joints;
//  * "lateral" bones HipCenter->HipLeft/HipRight and ShoulderCenter->ShoulderLeft/ShoulderRight:
//    their rest directions are part of each skeleton's shape (CMU's hip joints sit 48° below its
//    root, Boxing's beside it, ours beside it; CMU's and Boxing's collarbones rise or lie level,
//    ours fall) and no rotation can change the angle between two bones of one joint, so they follow
//    the BVH's *rotation* of that bone: our rest bone, turned as our axial bone (Spine, Head) must
//    turn to meet the BVH's at rest, then by the world rotation of the BVH joint whose frame
//    carries the bone (BvhBoneFrameJoint).
// The collarbones have their own clavicle rotations in θ (lbs.h), so the neck and both
// collarbones match their targets exactly; the hip bones turn rigidly with the pelvis (HipCenter).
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

// True for the four lateral bones (the bone ending at `joint`): HipLeft, HipRight, ShoulderLeft,
// ShoulderRight.
bool IsLateralBone(int joint);

// World rotations of every BVH joint in frame `frame` (-1: the rest pose, all identity), in the
// convention of BvhMotion::GlobalPositions (R = R_parent R_channels).
std::vector<Eigen::Matrix3d> BvhGlobalRotations(const BvhMotion& motion, int frame);

// The BVH joint whose frame carries the canonical bone ending at `joint` (mapped BVH joint
// `child`, parent mapped to `ancestor`): the parent of the last joint on the path with a non-zero
// offset (CMU's Neck sits at Spine1's end with a zero offset, so Spine carries that bone).
int BvhBoneFrameJoint(const BvhMotion& motion, int ancestor, int child);

struct MotionClip {
  std::string name;  // E.g. "bvh_01_01".
  double frame_time_s = 0.0;
  std::vector<PoseVector> poses;  // One θ per frame.
  // The mapped BVH joints per frame, scaled to metres (the targets the poses follow).
  std::vector<std::array<Eigen::Vector3d, kNumJoints>> targets_m;
};

// Retargets every frame of `motion` to `rig` by direction matching. For each single-child joint j
// with child c: g_j = S · F · Q, where Q is the smallest rotation from our rest bone to the BVH's
// rest bone (the rest-pose difference), F the world rotation of the BVH frame carrying the bone
// (it supplies the twist about the bone, so limbs do not candy-wrap) and S the smallest rotation
// that puts F Q a exactly onto the BVH's bone direction; so every such bone matches exactly.
// ShoulderCenter puts the neck exactly on the BVH's and takes the turn about the neck that best
// fits the two collarbone targets (least squares); each clavicle rotation is then the smallest
// rotation putting its collarbone exactly on its target. HipCenter (three bones of one rigid
// pelvis) takes the minimax rotation (Lawson's reweighting of Wahba's least-squares problem, each
// solved by Horn's quaternion method) onto the Spine's BVH direction and the two hip bones'
// targets. Leaves turn relative to their parent as the BVH's joint does.
// Deterministic (no iteration depends on timing or threads).
MotionClip Retarget(const BvhMotion& motion, const RetargetMap& map, const Rig& rig,
                    const std::string& name);

// Reads the data file `id` ("bvh_01_01", "bvh_01_03", "bvh_boxing_toes") and retargets it.
MotionClip LoadMocapClip(const std::string& id, const Rig& rig);
// The three data-file ids, in a fixed order.
const std::vector<std::string>& MocapClipIds();

}  // namespace posebench::bodymodels
