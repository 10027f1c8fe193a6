// Training poses from mocap: near-duplicate frames removed by furthest-point selection (no two kept
// poses within a mean joint distance of 5 cm, as in Shotton et al. 2011), random perturbations
// clamped into per-joint anatomical limits, and left/right mirroring. Samples remember their clip,
// so motions stay separable (train on one clip, test on another).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bodymodels/lbs.h"
#include "bodymodels/retarget.h"
#include "bodymodels/rig.h"

namespace posebench::bodymodels {

// Mean Euclidean distance between corresponding joints, root-relative (translation removed).
double MeanJointDistance(const std::array<Eigen::Vector3d, kNumJoints>& a,
                         const std::array<Eigen::Vector3d, kNumJoints>& b);

// Whether frame f of a clip of `num_frames` frames lies in the range [begin, end) of fractions of
// the clip's length: begin <= f / num_frames < end. Ranges [0, a) and [a, 1) of one clip split its
// frames into two disjoint sets (a train and a test motion), and [0, 1) keeps every frame.
bool InFrameRange(int frame, size_t num_frames, double begin_fraction, double end_fraction);

// Furthest-point selection over the clip's frames in [begin_fraction, end_fraction)
// (InFrameRange): starts from the range's first frame, repeatedly keeps the frame furthest
// (MeanJointDistance of posed joints) from every kept frame, and stops when that distance drops
// below min_distance_m. Returns kept frame indices (of the whole clip) in selection order; empty
// when no frame lies in the range.
std::vector<int> SelectDistinctFrames(const Rig& rig, const MotionClip& clip, double min_distance_m,
                                      double begin_fraction = 0.0, double end_fraction = 1.0);

// θ of the mirror image (x -> -x in the body frame): left and right joints (and clavicles) swap,
// each quaternion (w, x, y, z) becomes (w, x, -y, -z), the translation's x flips. Exact for a
// symmetric rig.
PoseVector MirrorPose(const PoseVector& theta);

// Joint limits, per pose rotation of θ (lbs.h: the 20 joints, then the two clavicles). A rotation
// q (relative to its parent's frame) turns one bone: the child bone (Head's bone for
// ShoulderCenter, the collarbone for a clavicle), or the tip segment of a leaf. Angles are
// measured about that bone's canonical A-pose direction d (LimitedBoneAxis: up for chest, neck and
// head; down for thigh and shin; 40 degrees out from down for the arm, forearm, hand and fingers;
// forward for the foot and toes; sideways, +x, for the left collarbone), so they do not depend on
// a particular rig: q = swing * twist, twist about d, swing about an axis perpendicular to d with
// rotation vector flex * e_x + abduct * e_z, where e_x is the body's left-right axis x made
// perpendicular to d (the vertical axis y for the sideways collarbone) and e_z = d x e_x. A right
// rotation is measured on its mirror image (x -> -x, as MirrorPose), so one range serves both
// sides.
//   flex > 0: a bone pointing down (thigh, shin, arm, forearm) swings backwards (hip or shoulder
//             extension, knee flexion, elbow extension); a bone pointing up (chest, neck, head)
//             bends forwards; the foot's and toes' tips move down (plantar flexion); the
//             collarbone's outer end moves backwards (retraction).
//   abduct > 0: a left limb moves outwards, away from the midline (for the feet: toes out; for the
//             collarbone: its outer end moves up, elevation).
//   twist > 0: right-handed about d (thigh, shin: toes turn inwards).
struct JointAngles {
  double flex_deg = 0.0;
  double abduct_deg = 0.0;
  double twist_deg = 0.0;
};
struct JointRange {
  JointAngles min, max;
};
using JointLimits = std::array<JointRange, kNumPoseRotations>;

// `rotation` below is a pose rotation index (a joint, kClavicleLeft or kClavicleRight).
// Unit canonical direction of the bone that the rotation turns (left-side rotations as listed;
// right ones the mirror image).
Eigen::Vector3d LimitedBoneAxis(int rotation);
JointAngles DecomposeJointRotation(int rotation, const Eigen::Quaterniond& q);
Eigen::Quaterniond ComposeJointRotation(int rotation, const JointAngles& angles);
// Each angle clamped into the rotation's range. HipCenter (the body's orientation) is never
// limited.
Eigen::Quaterniond ClampJointRotation(const JointLimits& limits, int rotation,
                                      const Eigen::Quaterniond& q);
bool WithinJointLimits(const JointLimits& limits, int rotation, const Eigen::Quaterniond& q,
                       double tolerance_deg = 1e-6);

// Anatomical ranges of motion relative to the A-pose rest (table in pose_sampler.cpp and
// docs/bodymodels_motion.md): own estimates after standard clinical range-of-motion values
// (AAOS), with the A-pose's 40 degrees of shoulder abduction taken off. HipCenter: unlimited.
const JointLimits& AnatomicalJointLimits();

// The limits perturbations are clamped into: per rotation and angle, the range the clips' frames
// cover (a rotation and its mirror pooled; midline joints' abduction and twist made symmetric, so
// that mirrored poses respect them too), intersected with AnatomicalJointLimits().
JointLimits JointLimitsFromClips(const std::vector<const MotionClip*>& clips);

struct PoseSamplerOptions {
  uint64_t seed = 0;
  double min_mean_joint_distance_m = 0.05;
  // Largest extra rotation per pose rotation (joints and clavicles; random axis), then clamped.
  double perturbation_deg = 8.0;
  int perturbations_per_pose = 0;  // Extra perturbed copies of each kept frame.
  bool mirror = true;              // Also add the mirror image of every pose.
  // Only the clip's frames in [frame_begin, frame_end) (fractions of its length, InFrameRange) are
  // selected from; perturbed and mirrored copies come from those frames only.
  double frame_begin = 0.0;
  double frame_end = 1.0;
};

struct PoseSample {
  std::string clip;
  int frame = 0;
  bool mirrored = false;
  int perturbation = -1;  // -1: the mocap frame itself.
  PoseVector theta;
};

struct PoseSamplerSummary {
  size_t input_frames = 0;
  size_t distinct_frames = 0;
  size_t samples = 0;
};

// Samples from one clip. Perturbation k of frame f draws from Rng::ForItem(seed, kPoseSampler,
// hash(clip, f, k)), so the result does not depend on threads or on other clips.
std::vector<PoseSample> SamplePoses(const Rig& rig, const MotionClip& clip,
                                    const JointLimits& limits, const PoseSamplerOptions& options,
                                    PoseSamplerSummary* summary = nullptr);

}  // namespace posebench::bodymodels
