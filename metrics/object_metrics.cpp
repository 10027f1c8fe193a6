#include "metrics/object_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <nanoflann.hpp>

#include "core/error.h"

namespace posebench::metrics {
namespace {

std::vector<Eigen::Vector3d> Transform(std::span<const Eigen::Vector3d> points,
                                       const RigidPose& pose) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(pose.R * p + pose.t_m);
  return out;
}

// nanoflann adaptor over a vector of Eigen points.
struct PointCloud {
  const std::vector<Eigen::Vector3d>* points;
  size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return (*points)[index][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                                   PointCloud, 3>;

}  // namespace

double ModelDiameter_m(std::span<const Eigen::Vector3d> points_m) {
  double best_sq = 0.0;
  for (size_t i = 0; i < points_m.size(); ++i) {
    for (size_t j = i + 1; j < points_m.size(); ++j)
      best_sq = std::max(best_sq, (points_m[i] - points_m[j]).squaredNorm());
  }
  return std::sqrt(best_sq);
}

double AddError_m(std::span<const Eigen::Vector3d> points_m, const RigidPose& estimate,
                  const RigidPose& truth) {
  if (points_m.empty()) throw core::Error::Internal("AddError_m: model has no points");
  double sum = 0.0;
  for (const auto& x : points_m)
    sum += ((estimate.R * x + estimate.t_m) - (truth.R * x + truth.t_m)).norm();
  return sum / static_cast<double>(points_m.size());
}

double AdiError_m(std::span<const Eigen::Vector3d> points_m, const RigidPose& estimate,
                  const RigidPose& truth) {
  if (points_m.empty()) throw core::Error::Internal("AdiError_m: model has no points");
  const std::vector<Eigen::Vector3d> estimated = Transform(points_m, estimate);
  const std::vector<Eigen::Vector3d> true_points = Transform(points_m, truth);
  PointCloud cloud{&estimated};
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  double sum = 0.0;
  for (const auto& p : true_points) {
    uint32_t index = 0;
    double distance_sq = 0.0;
    tree.knnSearch(p.data(), 1, &index, &distance_sq);
    sum += std::sqrt(distance_sq);
  }
  return sum / static_cast<double>(points_m.size());
}

double RotationError_deg(const Eigen::Matrix3d& R_estimate, const Eigen::Matrix3d& R_truth) {
  const double cosine =
      std::clamp(((R_estimate * R_truth.transpose()).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(cosine) * 180.0 / std::numbers::pi;
}

double TranslationError_m(const Eigen::Vector3d& t_estimate_m, const Eigen::Vector3d& t_truth_m) {
  return (t_estimate_m - t_truth_m).norm();
}

namespace {

// The error the criterion thresholds, and whether it passes.
std::pair<double, bool> Judge(const PoseCriterion& criterion, const ObjectModel& model,
                              const RigidPose& estimate, const RigidPose& truth) {
  if (criterion.kind == PoseCriterion::Kind::kAdd) {
    const double error_m = model.symmetric ? AdiError_m(model.points_m, estimate, truth)
                                           : AddError_m(model.points_m, estimate, truth);
    return {error_m, error_m < criterion.add_fraction_of_diameter * model.diameter_m};
  }
  const double translation_m = TranslationError_m(estimate.t_m, truth.t_m);
  const double rotation_deg = RotationError_deg(estimate.R, truth.R);
  return {translation_m,
          translation_m < criterion.max_translation_m && rotation_deg < criterion.max_rotation_deg};
}

}  // namespace

bool PoseCorrect(const PoseCriterion& criterion, const ObjectModel& model,
                 const RigidPose& estimate, const RigidPose& truth) {
  return Judge(criterion, model, estimate, truth).second;
}

DetectionScores ScoreDetections(std::span<const Detection> detections,
                                std::span<const GroundTruthInstance> truths,
                                const std::map<int, ObjectModel>& models,
                                const PoseCriterion& criterion) {
  DetectionScores scores;
  scores.detections = static_cast<int64_t>(detections.size());
  scores.instances = static_cast<int64_t>(truths.size());
  std::vector<size_t> order(detections.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (detections[a].image != detections[b].image)
      return detections[a].image < detections[b].image;
    return detections[a].score > detections[b].score;
  });
  std::vector<bool> matched(truths.size(), false);
  for (size_t i : order) {
    const Detection& detection = detections[i];
    const auto model = models.find(detection.object_id);
    if (model == models.end()) {
      throw core::Error::BadInput("predictions",
                                  core::StrCat("object id ", detection.object_id, " has no model"));
    }
    double best_error = std::numeric_limits<double>::infinity();
    size_t best = truths.size();
    for (size_t t = 0; t < truths.size(); ++t) {
      if (matched[t] || truths[t].image != detection.image ||
          truths[t].object_id != detection.object_id)
        continue;
      const auto [error, correct] = Judge(criterion, model->second, detection.pose, truths[t].pose);
      if (correct && error < best_error) {
        best_error = error;
        best = t;
      }
    }
    if (best < truths.size()) {
      matched[best] = true;
      ++scores.true_positives;
    }
  }
  const auto tp = static_cast<double>(scores.true_positives);
  scores.precision = scores.detections > 0 ? tp / static_cast<double>(scores.detections) : 0.0;
  scores.recall = scores.instances > 0 ? tp / static_cast<double>(scores.instances) : 0.0;
  const double sum = scores.precision + scores.recall;
  scores.f_measure = sum > 0 ? 2.0 * scores.precision * scores.recall / sum : 0.0;
  return scores;
}

}  // namespace posebench::metrics
