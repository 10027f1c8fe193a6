#include "scenes/internal/human_pose_library.h"

#include <cmath>
#include <iterator>
#include <string_view>

#include "bodymodels/procedural_poses.h"
#include "bodymodels/retarget.h"
#include "bodymodels/spheres.h"
#include "core/error.h"
#include "core/strings.h"

namespace posebench::scenes::internal {
namespace {

// pose.frame_range, recorded in the resolved config only when it differs from [0, 1]: the
// resolved config.yaml is hashed into each dataset's manifest and the suites' cache keys, so
// datasets made before the key existed stay byte-identical.
void ReadFrameRange(GeneratorConfig& config, HumanSceneOptions* o) {
  constexpr std::string_view kKey = "pose.frame_range";
  const std::vector<double> fallback = {o->frame_begin, o->frame_end};
  const auto range = config.node().Get<std::vector<double>>(kKey, fallback);
  if (range.size() != 2 || !(range[0] >= 0.0) || !(range[0] < range[1]) || !(range[1] <= 1.0)) {
    throw core::Error::BadInput(config.Where(kKey),
                                "must be [begin, end] with 0 <= begin < end <= 1");
  }
  o->frame_begin = range[0];
  o->frame_end = range[1];
  if (range[0] != 0.0 || range[1] != 1.0) config.Record(kKey, core::Json(range));
}

// pose.procedural_fraction and pose.procedural_poses, recorded only when the fraction is not 0
// (as pose.frame_range, for byte-identical datasets without them).
void ReadProceduralKeys(GeneratorConfig& config, HumanSceneOptions* o) {
  constexpr std::string_view kFraction = "pose.procedural_fraction";
  constexpr std::string_view kCount = "pose.procedural_poses";
  o->procedural_fraction =
      config.node().GetInRange<double>(kFraction, o->procedural_fraction, 0.0, 1.0);
  if (o->procedural_fraction == 1.0) {
    o->procedural_poses = config.node().GetInRange<int>(kCount, o->procedural_poses, 1, 1000000);
  } else if (config.node().Has(kCount)) {
    throw core::Error::BadInput(config.Where(kCount),
                                "is only used with pose.procedural_fraction 1 (below 1 the count "
                                "follows from the fraction and the mocap poses)");
  }
  if (o->procedural_fraction != 0.0) {
    config.Record(kFraction, core::Json(o->procedural_fraction));
    if (o->procedural_fraction == 1.0) config.Record(kCount, core::Json(o->procedural_poses));
  }
}

// The clips' samples within pose.frame_range.
void AddMocapPoses(const HumanSceneOptions& options, const bodymodels::BodyModel& base,
                   uint64_t seed, std::vector<bodymodels::PoseSample>& poses) {
  std::vector<bodymodels::MotionClip> clips;
  for (const auto& id : options.clips) clips.push_back(bodymodels::LoadMocapClip(id, base.rig));
  // The perturbation limits from the frames in pose.frame_range only, so that a train range's
  // poses do not depend on a test range's frames.
  const bool whole_clips = options.frame_begin == 0.0 && options.frame_end == 1.0;
  std::vector<bodymodels::MotionClip> in_range;
  if (!whole_clips) {
    for (const auto& clip : clips) {
      bodymodels::MotionClip part;
      part.name = clip.name;
      for (size_t f = 0; f < clip.poses.size(); ++f) {
        if (bodymodels::InFrameRange(static_cast<int>(f), clip.poses.size(), options.frame_begin,
                                     options.frame_end))
          part.poses.push_back(clip.poses[f]);
      }
      in_range.push_back(std::move(part));
    }
  }
  std::vector<const bodymodels::MotionClip*> clip_pointers;
  for (const auto& clip : whole_clips ? clips : in_range) clip_pointers.push_back(&clip);
  const bodymodels::JointLimits limits = bodymodels::JointLimitsFromClips(clip_pointers);
  bodymodels::PoseSamplerOptions sampler;
  sampler.seed = seed;
  sampler.min_mean_joint_distance_m = options.min_mean_joint_distance_m;
  sampler.perturbation_deg = options.perturbation_deg;
  sampler.perturbations_per_pose = options.perturbations_per_pose;
  sampler.mirror = options.mirror;
  sampler.frame_begin = options.frame_begin;
  sampler.frame_end = options.frame_end;
  for (const auto& clip : clips) {
    auto samples = bodymodels::SamplePoses(base.rig, clip, limits, sampler);
    poses.insert(poses.end(), std::make_move_iterator(samples.begin()),
                 std::make_move_iterator(samples.end()));
  }
}

// pose.procedural_fraction's share of procedural poses, after the mocap ones.
void AddProceduralPoses(const HumanSceneOptions& options, const bodymodels::BodyModel& base,
                        uint64_t seed, std::vector<bodymodels::PoseSample>& poses) {
  const double f = options.procedural_fraction;
  if (f <= 0.0) return;
  bodymodels::ProceduralPoseOptions procedural;
  procedural.seed = seed;
  procedural.num_poses =
      f >= 1.0 ? options.procedural_poses
               : static_cast<int>(std::llround(f * static_cast<double>(poses.size()) / (1.0 - f)));
  procedural.leg_spheres = bodymodels::LegIntersectionSpheres(base.rest_mesh, base.rig);
  auto samples =
      bodymodels::SampleProceduralPoses(base.rig, bodymodels::AnatomicalJointLimits(), procedural);
  poses.insert(poses.end(), std::make_move_iterator(samples.begin()),
               std::make_move_iterator(samples.end()));
}

}  // namespace

void ReadPoseSourceKeys(GeneratorConfig& config, HumanSceneOptions* options) {
  ReadFrameRange(config, options);
  ReadProceduralKeys(config, options);
}

std::vector<bodymodels::PoseSample> BuildPoseLibrary(const HumanSceneOptions& options,
                                                     const bodymodels::BodyModel& base,
                                                     uint64_t seed) {
  std::vector<bodymodels::PoseSample> poses;
  if (options.procedural_fraction < 1.0) AddMocapPoses(options, base, seed, poses);
  AddProceduralPoses(options, base, seed, poses);
  if (poses.empty()) {
    throw core::Error::BadInput("pose.frame_range",
                                core::StrCat("[", options.frame_begin, ", ", options.frame_end,
                                             "] selects no frame of the clips"));
  }
  return poses;
}

}  // namespace posebench::scenes::internal
