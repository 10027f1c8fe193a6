#include "benchmarks/orientation_task.h"

#include <map>
#include <vector>

#include "benchmarks/internal/joint_ground_truth.h"
#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "methods/stereo_orientation.h"
#include "metrics/classification_metrics.h"
#include "scenes/human_dataset.h"

namespace posebench::benchmarks {
namespace {

using methods::kDirectionNames;
using methods::kNumDirections;

// Each dataset frame's prediction, in frame order, and the header's clusters: every frame
// present, none outside the dataset, clusters and probabilities consistent with the header's
// clusters (when it has them).
std::vector<methods::OrientationPrediction> ReadCompletePredictions(
    const std::filesystem::path& predictions, int64_t frames,
    methods::OrientationClusters* clusters) {
  std::map<int64_t, methods::OrientationPrediction> file =
      methods::ReadOrientationPredictions(predictions, clusters);
  const int num_clusters = clusters->num_clusters;
  for (const auto& [frame, p] : file) {
    const std::string where = internal::FrameWhere(predictions, frame);
    if (frame < 0 || frame >= frames)
      throw core::Error::BadInput(
          where,
          core::StrCat("frame ", frame, " is not in the dataset (frames 0..", frames - 1, ")"));
    if (num_clusters > 0 && p.cluster >= num_clusters)
      throw core::Error::BadInput(
          where, core::StrCat("frame ", frame, ": cluster ", p.cluster, " is not one of the ",
                              num_clusters, " clusters of the header (0..", num_clusters - 1, ")"));
    if (num_clusters > 0 && !p.cluster_probabilities.empty() &&
        p.cluster_probabilities.size() != static_cast<size_t>(num_clusters))
      throw core::Error::BadInput(
          where,
          core::StrCat("frame ", frame, ": ", p.cluster_probabilities.size(),
                       " cluster_probabilities for the header's ", num_clusters, " clusters"));
  }
  std::vector<methods::OrientationPrediction> out(static_cast<size_t>(frames));
  for (int64_t f = 0; f < frames; ++f) {
    const auto found = file.find(f);
    if (found == file.end())
      throw core::Error::BadInput(
          predictions.string(),
          core::StrCat("frame ", f, " has no prediction (", file.size(), " of ", frames,
                       " dataset frames present); human_orientation scores every frame"));
    out[static_cast<size_t>(f)] = std::move(found->second);
  }
  return out;
}

// Rows: the true direction, columns: the predicted one, names in kDirectionNames order.
core::Json ConfusionJson(const metrics::ConfusionMatrix& confusion) {
  core::Json names = core::Json::array();
  for (const std::string_view name : kDirectionNames) names.push_back(name);
  core::Json rows = core::Json::array();
  for (int t = 0; t < kNumDirections; ++t) {
    core::Json row = core::Json::array();
    for (int p = 0; p < kNumDirections; ++p) row.push_back(confusion.counts()(t, p));
    rows.push_back(std::move(row));
  }
  return {{"classes", names}, {"counts_truth_by_predicted", rows}};
}

}  // namespace

TaskEvaluation EvaluateHumanOrientation(const std::filesystem::path& dataset_dir,
                                        const std::filesystem::path& predictions,
                                        const EvalOptions& options) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  methods::OrientationClusters clusters;
  const std::vector<methods::OrientationPrediction> predicted =
      ReadCompletePredictions(predictions, frames, &clusters);
  const methods::PoseAngles angles = methods::ReadPoseAngles(data, frames);

  TaskEvaluation evaluation;
  evaluation.task = "human_orientation";
  evaluation.frames = frames;
  const metrics::BootstrapOptions& b = options.bootstrap;

  // §4.2's 8 directions: the torso yaw's sector against the predicted name.
  std::vector<int> true_direction(static_cast<size_t>(frames));
  std::vector<int> predicted_direction(static_cast<size_t>(frames));
  metrics::ConfusionMatrix confusion(kNumDirections);
  for (size_t f = 0; f < predicted.size(); ++f) {
    true_direction[f] = methods::DirectionFromYaw(angles.yaw_deg[f]);
    predicted_direction[f] = predicted[f].direction;
    confusion.Add(true_direction[f], predicted_direction[f]);
  }
  evaluation.metrics["direction8_acc"] =
      metrics::OrientationAccuracy(true_direction, predicted_direction, b);

  // §4.2's cluster accuracy: the true cluster exists only under the file's own clusters.
  if (clusters.num_clusters > 0) {
    const std::vector<int> true_cluster = methods::DatasetClusters(clusters, data);
    std::vector<int> predicted_cluster(static_cast<size_t>(frames));
    for (size_t f = 0; f < predicted.size(); ++f) predicted_cluster[f] = predicted[f].cluster;
    evaluation.metrics["orientation_acc"] =
        metrics::OrientationAccuracy(true_cluster, predicted_cluster, b);
  } else {
    const std::string why = core::StrCat(
        predictions.string(),
        ": the header carries no clusters, so no frame's true cluster is known; orientation_acc "
        "not computed, direction8_acc only");
    core::LogWarning("human_orientation: ", why);
    evaluation.details["orientation_acc"] = why;
  }

  Curve per_direction;
  per_direction.x_label = "true direction";
  per_direction.y_label = "fraction of frames with the right direction";
  for (int d = 0; d < kNumDirections; ++d) {
    per_direction.x.push_back(d);
    per_direction.x_names.emplace_back(kDirectionNames[static_cast<size_t>(d)]);
  }
  per_direction.y = confusion.PerClassAccuracy();
  evaluation.curves["direction8_acc"] = std::move(per_direction);
  evaluation.details["direction8_confusion"] = ConfusionJson(confusion);
  evaluation.details["num_clusters"] = clusters.num_clusters;
  return evaluation;
}

void ExportOrientationGroundTruth(const std::filesystem::path& dataset_dir) {
  throw core::Error::BadInput(
      "--task",
      core::StrCat("human_orientation has no ground-truth file for ", dataset_dir.string(),
                   ": a frame's true cluster exists only under a method's clusters (the header "
                   "of its prediction file)"));
}

}  // namespace posebench::benchmarks
