// The pose library's keys: pose.frame_range (disjoint train and test frames of one clip) and the
// procedural pose source mixed in by pose.procedural_fraction.
#include <set>
#include <string>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config.h"
#include "core/error.h"
#include "core/strings.h"
#include "scenes/generator_config.h"
#include "scenes/human_scene.h"

namespace posebench::scenes {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The capsule body, one clip, no correspondences (no geodesic kernel to build).
constexpr std::string_view kBase = R"(body: {model: capsule, kernel_points: 64, shapes: [3]}
camera: {width: 32, height: 24}
output: {correspondences: false}
)";

std::string Config(std::string_view pose) {
  return core::StrCat(kBase, "pose: {clips: [bvh_01_01], perturbations_per_pose: 1, ", pose, "}\n");
}

struct Read {
  HumanSceneOptions options;
  std::string resolved_yaml;
};

Read ReadOptions(const std::string& yaml) {
  GeneratorConfig config(core::ParseYamlConfig(yaml, "pose.yaml"));
  Read r;
  r.options = ReadHumanSceneOptions(config);
  config.RejectUnknownKeys();
  r.resolved_yaml = config.ResolvedYaml();
  return r;
}

std::string BadInputMessage(const std::string& yaml) {
  try {
    ReadOptions(yaml);
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return "";
}

std::set<std::pair<std::string, int>> MocapFrames(const HumanScene& scene) {
  std::set<std::pair<std::string, int>> frames;
  for (size_t i = 0; i < scene.num_poses(); ++i) {
    const auto& p = scene.pose(i);
    if (p.clip != "procedural") frames.insert({p.clip, p.frame});
  }
  return frames;
}

TEST(HumanScenePose, FrameRangesOfOneClipShareNoFrame) {
  const HumanScene all(ReadOptions(Config("min_mean_joint_distance_m: 0.1")).options, 5);
  const HumanScene train(
      ReadOptions(Config("min_mean_joint_distance_m: 0.1, frame_range: [0, 0.8]")).options, 5);
  const HumanScene test(
      ReadOptions(Config("min_mean_joint_distance_m: 0.1, frame_range: [0.8, 1]")).options, 5);
  const auto train_frames = MocapFrames(train);
  const auto test_frames = MocapFrames(test);
  ASSERT_FALSE(train_frames.empty());
  ASSERT_FALSE(test_frames.empty());
  const size_t clip_frames = bodymodels::LoadMocapClip("bvh_01_01", all.base().rig).poses.size();
  for (const auto& [clip, f] : train_frames) {
    EXPECT_FALSE(test_frames.contains({clip, f})) << f;
    EXPECT_LT(static_cast<double>(f) / static_cast<double>(clip_frames), 0.8) << f;
  }
  for (const auto& [clip, f] : test_frames)
    EXPECT_GE(static_cast<double>(f) / static_cast<double>(clip_frames), 0.8) << f;
  // Every sample (perturbed and mirrored copies too) comes from an in-range frame.
  for (size_t i = 0; i < test.num_poses(); ++i)
    EXPECT_TRUE(test_frames.contains({test.pose(i).clip, test.pose(i).frame}));
}

TEST(HumanScenePose, DefaultFrameRangeIsNotRecordedAndChangesNothing) {
  const Read absent = ReadOptions(Config("min_mean_joint_distance_m: 0.3"));
  const Read explicit_default =
      ReadOptions(Config("min_mean_joint_distance_m: 0.3, frame_range: [0, 1]"));
  EXPECT_THAT(absent.resolved_yaml, Not(HasSubstr("frame_range")));
  EXPECT_EQ(absent.resolved_yaml, explicit_default.resolved_yaml);
  const HumanScene a(absent.options, 3);
  const HumanScene b(explicit_default.options, 3);
  ASSERT_EQ(a.num_poses(), b.num_poses());
  for (size_t i = 0; i < a.num_poses(); ++i) EXPECT_EQ(a.pose(i).theta, b.pose(i).theta) << i;
  EXPECT_FALSE(a.DatasetJson("human_depth").contains("pose_frame_range"));

  const Read part = ReadOptions(Config("min_mean_joint_distance_m: 0.3, frame_range: [0.25, 0.5]"));
  EXPECT_THAT(part.resolved_yaml, HasSubstr("frame_range: [0.25,0.5]"));
  const HumanScene c(part.options, 3);
  EXPECT_EQ(c.DatasetJson("human_depth")["pose_frame_range"], core::Json({0.25, 0.5}));
}

TEST(HumanScenePose, BadFrameRangesAreRefused) {
  for (const char* range : {"[0.5, 0.5]", "[0.6, 0.4]", "[-0.1, 0.5]", "[0, 1.5]", "[0.5]"})
    EXPECT_THAT(BadInputMessage(Config(core::StrCat("frame_range: ", range))),
                HasSubstr("pose.frame_range"))
        << range;
}

size_t CountProcedural(const HumanScene& scene) {
  size_t n = 0;
  for (size_t i = 0; i < scene.num_poses(); ++i) n += scene.pose(i).clip == "procedural";
  return n;
}

TEST(HumanScenePose, ProceduralFractionOfThePoseLibraryIsRespected) {
  const Read mocap = ReadOptions(Config("min_mean_joint_distance_m: 0.2"));
  const HumanScene only_mocap(mocap.options, 9);
  EXPECT_EQ(CountProcedural(only_mocap), 0u);
  EXPECT_THAT(mocap.resolved_yaml, Not(HasSubstr("procedural")));
  EXPECT_FALSE(only_mocap.DatasetJson("human_depth").contains("procedural_poses"));
  const size_t m = only_mocap.num_poses();
  for (const double f : {0.25, 0.5, 0.8}) {
    const Read mixed = ReadOptions(
        Config(core::StrCat("min_mean_joint_distance_m: 0.2, procedural_fraction: ", f)));
    EXPECT_THAT(mixed.resolved_yaml, HasSubstr(core::StrCat("procedural_fraction: ", f)));
    const HumanScene scene(mixed.options, 9);
    const size_t p = CountProcedural(scene);
    ASSERT_EQ(scene.num_poses(), m + p) << f;
    // The mocap part is unchanged, the procedural share exact up to rounding one pose.
    for (size_t i = 0; i < m; ++i) EXPECT_EQ(scene.pose(i).theta, only_mocap.pose(i).theta);
    EXPECT_NEAR(static_cast<double>(p), f * static_cast<double>(m) / (1.0 - f), 0.5) << f;
    EXPECT_EQ(scene.DatasetJson("human_depth")["procedural_poses"], p);
  }
  const Read all = ReadOptions(Config("procedural_fraction: 1, procedural_poses: 40"));
  EXPECT_THAT(all.resolved_yaml, HasSubstr("procedural_poses: 40"));
  const HumanScene procedural(all.options, 9);
  EXPECT_EQ(procedural.num_poses(), 40u);
  EXPECT_EQ(CountProcedural(procedural), 40u);
  // Frames draw from it as from mocap poses.
  const HumanFrameDraw draw = procedural.Draw(3);
  EXPECT_EQ(procedural.pose(draw.pose_index).clip, "procedural");
}

TEST(HumanScenePose, BadProceduralKeysAreRefused) {
  EXPECT_THAT(BadInputMessage(Config("procedural_fraction: 1.5")),
              HasSubstr("pose.procedural_fraction"));
  EXPECT_THAT(BadInputMessage(Config("procedural_fraction: 0.5, procedural_poses: 10")),
              HasSubstr("pose.procedural_poses"));
  EXPECT_THAT(BadInputMessage(Config("procedural_fraction: 1, procedural_poses: 0")),
              HasSubstr("pose.procedural_poses"));
}

}  // namespace
}  // namespace posebench::scenes
