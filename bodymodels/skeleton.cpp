#include "bodymodels/skeleton.h"

#include "core/error.h"

namespace posebench::bodymodels {
namespace {

constexpr std::array<std::string_view, kNumJoints> kNames = {
    "HipCenter",  "Spine",     "ShoulderCenter", "Head",          "ShoulderLeft",
    "ElbowLeft",  "WristLeft", "HandLeft",       "ShoulderRight", "ElbowRight",
    "WristRight", "HandRight", "HipLeft",        "KneeLeft",      "AnkleLeft",
    "FootLeft",   "HipRight",  "KneeRight",      "AnkleRight",    "FootRight"};
constexpr std::array<int, kNumJoints> kParents = {-1, 0,  1, 2,  2,  4,  5, 6,  2,  8,
                                                  9,  10, 0, 12, 13, 14, 0, 16, 17, 18};
constexpr std::array<int, kNumJoints> kMirror = {0, 1, 2,  3,  8,  9,  10, 11, 4,  5,
                                                 6, 7, 16, 17, 18, 19, 12, 13, 14, 15};

constexpr std::array<int, 19> kMsigJoints = {0,  2,  3,  4,  5,  6,  7,  8,  9, 10,
                                             11, 12, 13, 14, 15, 16, 17, 18, 19};
constexpr std::array<std::string_view, 19> kMsigNames = {
    "hip centre", "neck",       "head",           "left shoulder", "left elbow",
    "left wrist", "left hand",  "right shoulder", "right elbow",   "right wrist",
    "right hand", "left hip",   "left knee",      "left ankle",    "left foot",
    "right hip",  "right knee", "right ankle",    "right foot"};
constexpr std::array<int, 18> kStereoJoints = {2, 4,  5,  6,  7,  8,  9,  10, 11,
                                               0, 12, 13, 14, 15, 16, 17, 18, 19};
constexpr std::array<std::string_view, 18> kStereoNames = {
    "Neck",     "l. Shoulder", "l. Elbow", "l. Wrist", "l. Hand", "r. Shoulder",
    "r. Elbow", "r. Wrist",    "r. Hand",  "Pelvis",   "l. Hip",  "l. Knee",
    "l. Heel",  "l. Foot",     "r. Hip",   "r. Knee",  "r. Heel", "r. Foot"};

void CheckJoint(int joint) {
  if (joint < 0 || joint >= kNumJoints)
    throw core::Error::Internal(core::StrCat("joint index out of range: ", joint));
}

}  // namespace

std::string_view JointName(int joint) {
  CheckJoint(joint);
  return kNames[static_cast<size_t>(joint)];
}

int JointParent(int joint) {
  CheckJoint(joint);
  return kParents[static_cast<size_t>(joint)];
}

int MirrorJoint(int joint) {
  CheckJoint(joint);
  return kMirror[static_cast<size_t>(joint)];
}

int NumChildren(int joint) {
  CheckJoint(joint);
  int n = 0;
  for (int parent : kParents) n += parent == joint ? 1 : 0;
  return n;
}

const JointSubset& MsigEvaluationJoints() {
  static const JointSubset subset{"msig19", kMsigJoints, kMsigNames};
  return subset;
}

const JointSubset& StereoEvaluationJoints() {
  static const JointSubset subset{"stereo18", kStereoJoints, kStereoNames};
  return subset;
}

}  // namespace posebench::bodymodels
