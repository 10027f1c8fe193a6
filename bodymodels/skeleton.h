// The canonical 20-joint skeleton every body in posebench shares (the Kinect v1 SDK's joint order):
// a kinematic tree rooted at HipCenter, plus the named evaluation subsets of the MSIG paper
// (19 joints) and the stereo paper (Fig. 3). Joint indices are stable: files and datasets store
// them.
#pragma once

#include <array>
#include <span>
#include <string_view>

namespace posebench::bodymodels {

enum class Joint : int {
  kHipCenter = 0,
  kSpine,
  kShoulderCenter,
  kHead,
  kShoulderLeft,
  kElbowLeft,
  kWristLeft,
  kHandLeft,
  kShoulderRight,
  kElbowRight,
  kWristRight,
  kHandRight,
  kHipLeft,
  kKneeLeft,
  kAnkleLeft,
  kFootLeft,
  kHipRight,
  kKneeRight,
  kAnkleRight,
  kFootRight,
};

inline constexpr int kNumJoints = 20;

constexpr int Index(Joint joint) {
  return static_cast<int>(joint);
}

// "HipCenter", "Spine", ... as in the Kinect SDK.
std::string_view JointName(int joint);
// The parent of each joint; -1 for HipCenter. Parents precede their children in index order.
int JointParent(int joint);
// The joint on the other side of the body (ShoulderLeft <-> ShoulderRight); itself on the midline.
int MirrorJoint(int joint);
// Number of children of a joint in the tree.
int NumChildren(int joint);

// An evaluation subset: canonical joint indices and the names the paper scores them under.
struct JointSubset {
  std::string_view name;
  std::span<const int> joints;
  std::span<const std::string_view> paper_names;
};

// MSIG paper, §5: 19 joints, every canonical joint except Spine; "neck" is ShoulderCenter.
const JointSubset& MsigEvaluationJoints();
// Stereo paper, Fig. 3: neck, shoulders, elbows, wrists, hands, pelvis, hips, knees, heels, feet.
// Fig. 3 names 18 joints (docs/bodymodels.md); "heel" is the ankle joint, "pelvis" HipCenter.
const JointSubset& StereoEvaluationJoints();

}  // namespace posebench::bodymodels
