// Procedural training poses: every pose rotation drawn within its anatomical joint limits, centred
// on the rest pose, with self-intersecting poses (the legs' intersection spheres overlapping, a
// forearm, hand or shin inside the torso or head) rejected. It covers the pose space beyond the
// mocap clips, so test sets can come from held-out mocap motion. Deterministic per (seed, item).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "bodymodels/lbs.h"
#include "bodymodels/pose_sampler.h"
#include "bodymodels/rig.h"
#include "bodymodels/spheres.h"

namespace posebench::bodymodels {

// PoseSample::clip of every procedural pose.
inline constexpr std::string_view kProceduralClip = "procedural";

struct ProceduralPoseOptions {
  uint64_t seed = 0;
  int num_poses = 0;
  // Pose k is item first_item + k (one RNG stream each), so a longer draw extends a shorter one.
  int64_t first_item = 0;
  // Distribution of one angle with range [lo, hi] (lo <= 0 <= hi, relative to the rest pose): a
  // side is chosen with probability 1/2, then the angle is amplitude * |u|^exponent * (hi or lo),
  // u uniform in [-1, 1] and the pose's amplitude uniform in [min_amplitude, 1]. A uniform draw
  // within the limits gives mostly extreme, contorted poses; this one puts the median at the rest
  // pose and still reaches every limit. Twists (about the bone) are scaled by twist_scale, the
  // extremities (hands, fingers, feet, toes) by extremity_scale: large values there look broken
  // more than they add pose variety. The trunk (Spine, ShoulderCenter, Head, whose bends add up
  // along the chain) and the clavicles (whose elevation range is widened to absorb the neck's bend)
  // are scaled by trunk_scale: at full range a pose often had its head bent sideways by 100
  // degrees or more, or a shoulder shrugged to the ear.
  double exponent = 1.5;
  double min_amplitude = 0.3;
  double twist_scale = 0.5;
  double extremity_scale = 0.5;
  double trunk_scale = 0.6;
  // Self-intersection tests. Leg spheres (LegIntersectionSpheres of the body's rest mesh; empty:
  // not tested): no sphere of the left leg may overlap one of the right. Capsules about the
  // skeleton: forearms, hands and shins must keep limb_radius_m + torso_radius_m from the torso
  // axis (HipCenter - Spine - ShoulderCenter), forearms and hands limb_radius_m + head_radius_m
  // from the Head joint.
  std::vector<IntersectionSphere> leg_spheres;
  double torso_radius_m = 0.10;
  double head_radius_m = 0.10;
  double limb_radius_m = 0.04;
  // Draws per pose before giving up (an error: the limits or radii leave no valid pose).
  int max_attempts = 1000;
};

// θ of rotation kHipCenter = identity (upright, facing +z: the scene randomises the view), scale 1,
// no translation; every other pose rotation within `limits` (WithinJointLimits).
// PoseSample::clip is "procedural", frame the item index, mirrored false, perturbation -1.
std::vector<PoseSample> SampleProceduralPoses(const Rig& rig, const JointLimits& limits,
                                              const ProceduralPoseOptions& options);
// One pose: item `item` of Rng::ForItem(seed, kProceduralPose, item), its first accepted draw.
PoseVector SampleProceduralPose(const Rig& rig, const JointLimits& limits,
                                const ProceduralPoseOptions& options, int64_t item);

// Whether any sphere of the left leg overlaps one of the right leg in pose θ.
bool LegSpheresIntersect(const Rig& rig, const std::vector<IntersectionSphere>& spheres,
                         const PoseVector& theta);
// Whether a forearm, hand or shin enters the torso's or head's capsule (options' radii).
bool LimbsIntersectTorso(const Rig& rig, const PoseVector& theta,
                         const ProceduralPoseOptions& options);

}  // namespace posebench::bodymodels
