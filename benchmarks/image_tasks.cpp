#include "benchmarks/image_tasks.h"

#include <cmath>
#include <limits>
#include <utility>

#include "core/error.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "methods/canonical_body.h"
#include "metrics/classification_metrics.h"
#include "metrics/correspondence_metrics.h"
#include "metrics/image_predictions.h"
#include "scenes/human_dataset.h"

namespace posebench::benchmarks {
namespace {

constexpr int kNumParts = 31;
constexpr int kUnlabelled =
    kNumParts;  // Confusion-matrix class of foreground pixels left unlabelled.

// Frames listed in a prediction folder must exist in the dataset; returns how many do.
int64_t CheckFrames(const std::vector<int64_t>& listed, int64_t frames,
                    const std::filesystem::path& dir) {
  for (int64_t f : listed)
    if (f >= frames)
      throw core::Error::BadInput(
          dir.string(),
          core::StrCat("frame ", f, " is not in the dataset (frames 0..", frames - 1, ")"));
  return static_cast<int64_t>(listed.size());
}

}  // namespace

std::vector<double> CorrespondenceThresholds_m() {
  return metrics::Thresholds(0.0, 0.50, 0.01);
}

TaskEvaluation EvaluateHumanParts(const std::filesystem::path& dataset_dir,
                                  const std::filesystem::path& predictions,
                                  const EvalOptions& options) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  const std::vector<int64_t> listed = metrics::OpenPredictionFolder(
      predictions, metrics::kPartsFormat, metrics::kPartsFormatVersion);
  const int64_t predicted_frames = CheckFrames(listed, frames, predictions);
  std::vector<metrics::ConfusionMatrix> per_frame(static_cast<size_t>(frames),
                                                  metrics::ConfusionMatrix(kNumParts + 1));
  core::ParallelFor(0, frames, 4, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = false, .parts = true, .mask = false});
      const auto predicted =
          metrics::ReadPartsPrediction(predictions, f, data.width(), data.height());
      metrics::ConfusionMatrix& m = per_frame[static_cast<size_t>(f)];
      for (int y = 0; y < data.height(); ++y)
        for (int x = 0; x < data.width(); ++x) {
          const uint8_t truth = frame.parts(x, y);
          if (truth == scenes::kBackgroundPart) continue;
          const uint8_t p = predicted ? (*predicted)(x, y) : metrics::kNoPartPredicted;
          m.Add(truth, p == metrics::kNoPartPredicted ? kUnlabelled : p);
        }
    }
  });
  const metrics::LabelScores scores = metrics::ScoreLabels(per_frame, options.bootstrap);
  TaskEvaluation evaluation;
  evaluation.task = "human_parts";
  evaluation.frames = frames;
  evaluation.missing_frames = frames - predicted_frames;
  evaluation.metrics["part_acc"] = scores.accuracy;
  evaluation.metrics["part_mean_class_acc"] = scores.mean_class_accuracy;
  Curve per_class;
  per_class.x_label = "part";
  per_class.y_label = "per-pixel accuracy (recall) of the part";
  const std::vector<double> recall = scores.pooled.PerClassAccuracy();
  for (int c = 0; c < kNumParts; ++c) {
    per_class.x.push_back(c);
    per_class.y.push_back(recall[static_cast<size_t>(c)]);
    per_class.x_names.push_back(static_cast<size_t>(c) < data.part_names().size()
                                    ? data.part_names()[static_cast<size_t>(c)]
                                    : core::StrCat("part", c));
  }
  evaluation.curves["part_class_acc"] = std::move(per_class);
  core::Json names = core::Json::array();
  for (const std::string& n : evaluation.curves["part_class_acc"].x_names) names.push_back(n);
  names.push_back("unlabelled");
  core::Json rows = core::Json::array();
  for (int t = 0; t < kNumParts + 1; ++t) {
    core::Json row = core::Json::array();
    for (int p = 0; p < kNumParts + 1; ++p) row.push_back(scores.pooled.counts()(t, p));
    rows.push_back(std::move(row));
  }
  evaluation.details["confusion"] = {{"classes", names}, {"counts_truth_by_predicted", rows}};
  return evaluation;
}

TaskEvaluation EvaluateHumanCorrespondences(const std::filesystem::path& dataset_dir,
                                            const std::filesystem::path& predictions,
                                            const EvalOptions& options) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const auto body = methods::CanonicalBody::ForDataset(dataset_dir);
  const int64_t frames = data.frames();
  const std::vector<int64_t> listed = metrics::OpenPredictionFolder(
      predictions, metrics::kCorrespondencesFormat, metrics::kCorrespondencesFormatVersion);
  const int64_t predicted_frames = CheckFrames(listed, frames, predictions);
  std::vector<std::vector<float>> errors(static_cast<size_t>(frames));
  core::ParallelFor(0, frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame =
          data.Read(f, {.depth = false, .parts = false, .mask = false, .correspondences = true});
      const auto predicted =
          metrics::ReadCorrespondencePrediction(predictions, f, data.width(), data.height());
      std::vector<uint32_t> truth_points, predicted_points;
      for (int y = 0; y < data.height(); ++y)
        for (int x = 0; x < data.width(); ++x) {
          const uint32_t truth = frame.region_index(x, y);
          if (truth == scenes::kNoCorrespondence) continue;
          truth_points.push_back(truth);
          uint32_t point = metrics::kNoCorrespondencePoint;
          if (predicted) {
            uint32_t vertex = metrics::kNoVertexPredicted;
            if (predicted->vertex_index.width() > 0) vertex = predicted->vertex_index(x, y);
            if (vertex != metrics::kNoVertexPredicted && vertex >= body->num_vertices())
              throw core::Error::BadInput(
                  predictions.string(),
                  core::StrCat("frame ", f, " pixel (", x, ", ", y, "): vertex_index ", vertex,
                               " outside 0..", body->num_vertices() - 1));
            if (vertex == metrics::kNoVertexPredicted) {
              const Eigen::Vector3f p(predicted->canonical_m(x, y, 0),
                                      predicted->canonical_m(x, y, 1),
                                      predicted->canonical_m(x, y, 2));
              if (p.allFinite()) vertex = body->NearestVertex(p);
            }
            if (vertex != metrics::kNoVertexPredicted) point = body->PointOfVertex(vertex);
          }
          predicted_points.push_back(point);
        }
      errors[static_cast<size_t>(f)] = metrics::CorrespondenceErrors(
          truth_points, predicted_points, body->table(), predictions.string());
    }
  });
  TaskEvaluation evaluation;
  evaluation.task = "human_correspondences";
  evaluation.frames = frames;
  evaluation.missing_frames = frames - predicted_frames;
  const metrics::BootstrapOptions& bootstrap = options.bootstrap;
  const std::vector<double> thresholds = CorrespondenceThresholds_m();
  for (const auto& [name, d] : {std::pair<const char*, double>{"corr_acc@0.05", 0.05},
                                {"corr_acc@0.10", 0.10},
                                {"corr_acc@0.15", 0.15}})
    evaluation.metrics[name] = metrics::CorrespondenceAccuracy(errors, d, bootstrap);
  evaluation.metrics["corr_acc_mean"] =
      metrics::CorrespondenceCurveMean(errors, thresholds, bootstrap);
  evaluation.metrics["corr_mean_error_m"] = metrics::MeanCorrespondenceError(errors, bootstrap);
  Curve curve;
  curve.x_label = "d (m)";
  curve.y_label = "fraction of foreground pixels with geodesic error <= d";
  curve.x = thresholds;
  curve.y = metrics::CorrespondenceCurve(errors, thresholds);
  evaluation.curves["correspondence"] = std::move(curve);
  evaluation.details["discretisation_points"] = body->table().num_points;
  evaluation.details["covering_radius_m"] = body->kernel().max_vertex_to_point_m;
  return evaluation;
}

void ExportHumanParts(const std::filesystem::path& dataset_dir, const std::filesystem::path& out) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  metrics::PredictionFolderWriter writer(out, metrics::kPartsFormat, metrics::kPartsFormatVersion);
  core::ParallelFor(0, data.frames(), 4, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = false, .parts = true, .mask = false});
      writer.WriteParts(f, frame.parts);  // 255 off the body in both formats.
    }
  });
  writer.Commit();
}

void ExportHumanCorrespondences(const std::filesystem::path& dataset_dir,
                                const std::filesystem::path& out) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  (void)methods::CanonicalBody::ForDataset(dataset_dir);  // Refuses datasets without them.
  metrics::PredictionFolderWriter writer(out, metrics::kCorrespondencesFormat,
                                         metrics::kCorrespondencesFormatVersion);
  core::ParallelFor(0, data.frames(), 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame =
          data.Read(f, {.depth = false, .parts = false, .mask = false, .correspondences = true});
      metrics::CorrespondenceImage image;
      image.canonical_m = core::Image<float>(data.width(), data.height(), 3,
                                             std::numeric_limits<float>::quiet_NaN());
      image.vertex_index =
          core::Image<uint32_t>(data.width(), data.height(), 1, metrics::kNoVertexPredicted);
      for (int y = 0; y < data.height(); ++y)
        for (int x = 0; x < data.width(); ++x) {
          if (frame.vertex_index(x, y) == scenes::kNoCorrespondence) continue;
          for (int c = 0; c < 3; ++c) image.canonical_m(x, y, c) = frame.correspondence(x, y, c);
          image.vertex_index(x, y) = frame.vertex_index(x, y);
        }
      writer.WriteCorrespondences(f, image);
    }
  });
  writer.Commit();
}

}  // namespace posebench::benchmarks
