#include "benchmarks/internal/joint_ground_truth.h"

#include <array>
#include <fstream>
#include <functional>

#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "scenes/dataset.h"
#include "scenes/human_dataset.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::benchmarks::internal {
namespace {

constexpr int kJoints = bodymodels::kNumJoints;

// Fills `frames` skeletons in parallel; read(f, joints, visible) writes frame f's 20 joints and
// visibility flags.
JointGroundTruth ReadFrames(int64_t frames,
                            const std::function<void(int64_t, std::array<Eigen::Vector3d, kJoints>&,
                                                     std::array<bool, kJoints>&)>& read) {
  JointGroundTruth gt;
  gt.joints.resize(static_cast<size_t>(frames));
  gt.visible.resize(frames, kJoints);
  core::ParallelFor(0, frames, 8, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      std::array<Eigen::Vector3d, kJoints> joints;
      std::array<bool, kJoints> visible{};
      read(f, joints, visible);
      metrics::JointSet& set = gt.joints[static_cast<size_t>(f)];
      set.resize(kJoints, 3);
      for (int j = 0; j < kJoints; ++j) {
        set.row(j) = joints[static_cast<size_t>(j)].transpose();
        gt.visible(f, j) = visible[static_cast<size_t>(j)];
      }
    }
  });
  return gt;
}

JointGroundTruth ReadHumanGroundTruth(const std::filesystem::path& dataset_dir) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  return ReadFrames(data.frames(), [&](int64_t f, auto& joints, auto& visible) {
    const scenes::HumanFrame frame = data.Read(f, {.depth = false, .parts = false, .mask = false});
    if (frame.joints_camera_m.size() != static_cast<size_t>(kJoints))
      throw core::Error::BadInput(dataset_dir.string(),
                                  core::StrCat("frame ", f, " has ", frame.joints_camera_m.size(),
                                               " joints, expected ", kJoints));
    const bool flags = frame.joint_visible.size() == static_cast<size_t>(kJoints);
    for (size_t j = 0; j < static_cast<size_t>(kJoints); ++j) {
      joints[j] = frame.joints_camera_m[j];
      visible[j] = flags ? frame.joint_visible[j] != 0 : true;
    }
  });
}

// The GS in the camera frame: the ES (estimate_camera_m) and every joint prediction file are in
// camera-frame metres, so a method's output is compared in the frame it was given its input in.
JointGroundTruth ReadSkeletonPairsGroundTruth(const std::filesystem::path& dataset_dir) {
  const scenes::SkeletonPairsDataset data = scenes::SkeletonPairsDataset::Open(dataset_dir);
  return ReadFrames(data.frames(), [&](int64_t f, auto& joints, auto& visible) {
    const scenes::SkeletonPair pair = data.Read(f);
    joints = pair.gt_camera_m;
    for (size_t j = 0; j < static_cast<size_t>(kJoints); ++j) visible[j] = !pair.occluded[j];
  });
}

}  // namespace

JointGroundTruth ReadJointGroundTruth(const std::filesystem::path& dataset_dir) {
  const std::string kind = scenes::Dataset::Open(dataset_dir).kind();
  if (kind == "skeleton_pairs") return ReadSkeletonPairsGroundTruth(dataset_dir);
  if (kind == "human_depth" || kind == "human_stereo") return ReadHumanGroundTruth(dataset_dir);
  throw core::Error::BadInput(dataset_dir.string(),
                              core::StrCat("kind '", kind,
                                           "' has no ground-truth skeletons (human_depth, "
                                           "human_stereo or skeleton_pairs)"));
}

int64_t LineOfFrame(const std::filesystem::path& path, int64_t frame) {
  std::ifstream in(path);
  int64_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const core::Json json = core::Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (json.is_object() && json.contains("frame") && json["frame"].is_number_integer() &&
        json["frame"].get<int64_t>() == frame)
      return line_number;
  }
  return 0;
}

std::string FrameWhere(const std::filesystem::path& path, int64_t frame) {
  const int64_t line = LineOfFrame(path, frame);
  return line > 0 ? core::StrCat(path.string(), ":", line) : path.string();
}

Curve PerJointCurve(std::string y_label, std::vector<double> values) {
  Curve curve;
  curve.x_label = "joint";
  curve.y_label = std::move(y_label);
  for (int j = 0; j < static_cast<int>(values.size()); ++j) curve.x.push_back(j);
  curve.y = std::move(values);
  for (int j = 0; j < kJoints; ++j) curve.x_names.emplace_back(bodymodels::JointName(j));
  return curve;
}

}  // namespace posebench::benchmarks::internal
