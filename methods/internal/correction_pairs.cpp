#include "methods/internal/correction_pairs.h"

#include "core/error.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "metrics/prediction_files.h"
#include "scenes/dataset.h"
#include "scenes/human_dataset.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::methods::internal {
namespace {

constexpr int kJoints = 20;

bool IsHumanKind(const std::string& kind) {
  return kind == "human_depth" || kind == "human_stereo";
}

std::string KindOf(const std::filesystem::path& dataset_dir) {
  const std::string kind = scenes::Dataset::Open(dataset_dir).kind();
  if (!IsHumanKind(kind) && kind != "skeleton_pairs")
    throw core::Error::BadInput(
        dataset_dir.string(),
        core::StrCat("pose correction reads human_depth, human_stereo or skeleton_pairs "
                     "datasets, not ",
                     kind));
  return kind;
}

}  // namespace

int64_t CorrectionDatasetFrames(const std::filesystem::path& dataset_dir) {
  KindOf(dataset_dir);
  return scenes::Dataset::Open(dataset_dir).frames();
}

std::vector<CorrectionSkeleton> ReadGroundTruthSkeletons(const std::filesystem::path& dataset_dir) {
  std::vector<CorrectionSkeleton> gs;
  if (IsHumanKind(KindOf(dataset_dir))) {
    const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
    gs.resize(static_cast<size_t>(data.frames()));
    core::ParallelFor(0, data.frames(), 16, [&](int64_t b, int64_t e) {
      for (int64_t f = b; f < e; ++f) {
        const scenes::HumanFrame frame =
            data.Read(f, {.depth = false, .parts = false, .mask = false});
        if (frame.joints_camera_m.size() != kJoints)
          throw core::Error::BadInput(dataset_dir.string(),
                                      core::StrCat("frame ", f, " does not have 20 joints"));
        for (int j = 0; j < kJoints; ++j)
          gs[static_cast<size_t>(f)].row(j) =
              frame.joints_camera_m[static_cast<size_t>(j)].transpose();
      }
    });
    return gs;
  }
  const scenes::SkeletonPairsDataset pairs = scenes::SkeletonPairsDataset::Open(dataset_dir);
  gs.resize(static_cast<size_t>(pairs.frames()));
  core::ParallelFor(0, pairs.frames(), 16, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::SkeletonPair pair = pairs.Read(f);
      for (int j = 0; j < kJoints; ++j)
        gs[static_cast<size_t>(f)].row(j) = pair.gt_camera_m[static_cast<size_t>(j)].transpose();
    }
  });
  return gs;
}

std::map<int64_t, CorrectionSkeleton> ReadEstimateSkeletons(
    const std::filesystem::path& path, int64_t frames, const std::filesystem::path& dataset_dir) {
  const std::map<int64_t, metrics::JointPredictionFrame> file =
      metrics::ReadJointPredictions(path, kJoints);
  if (!file.empty() && (file.rbegin()->first >= frames || file.begin()->first < 0))
    throw core::Error::BadInput(
        path.string(), core::StrCat("frame ", file.rbegin()->first, " is beyond the dataset ",
                                    dataset_dir.string(), " (", frames,
                                    " frames); estimates of another dataset?"));
  std::map<int64_t, CorrectionSkeleton> estimates;
  for (const auto& [f, frame] : file) estimates.emplace(f, frame.joints);
  return estimates;
}

CorrectionTrainingPairs ReadCorrectionTrainingPairs(const std::filesystem::path& dataset_dir,
                                                    const std::filesystem::path& estimates_path) {
  CorrectionTrainingPairs pairs;
  const std::vector<CorrectionSkeleton> gs = ReadGroundTruthSkeletons(dataset_dir);
  pairs.dataset_frames = static_cast<int64_t>(gs.size());
  const std::map<int64_t, CorrectionSkeleton> es =
      ReadEstimateSkeletons(estimates_path, pairs.dataset_frames, dataset_dir);
  for (int64_t f = 0; f < pairs.dataset_frames; ++f) {
    const auto it = es.find(f);
    if (it == es.end()) {
      ++pairs.skipped_missing;
    } else if (!it->second.allFinite() || !gs[static_cast<size_t>(f)].allFinite()) {
      ++pairs.skipped_nonfinite;
    } else {
      pairs.estimates.push_back(it->second);
      pairs.ground_truth.push_back(gs[static_cast<size_t>(f)]);
    }
  }
  return pairs;
}

}  // namespace posebench::methods::internal
