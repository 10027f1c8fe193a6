#include "fitting/initial_pose.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/SVD>

#include "core/error.h"

namespace posebench::fitting {
namespace {

double Median(std::vector<double> values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

Eigen::Vector3d CoordinateMedian(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d out;
  std::vector<double> values(points.size());
  for (int d = 0; d < 3; ++d) {
    for (size_t i = 0; i < points.size(); ++i) values[i] = points[i][d];
    out[d] = Median(values);
  }
  return out;
}

double MedianDistance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre) {
  std::vector<double> distances(points.size());
  for (size_t i = 0; i < points.size(); ++i) distances[i] = (points[i] - centre).norm();
  return Median(std::move(distances));
}

// Weighted Kabsch: the rotation R and translation t minimising Σ w_i ‖R a_i + t - b_i‖².
void Kabsch(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
            const std::vector<double>& w, Eigen::Matrix3d* rotation, Eigen::Vector3d* translation) {
  double total = 0.0;
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) {
    total += w[i];
    ca += w[i] * a[i];
    cb += w[i] * b[i];
  }
  ca /= total;
  cb /= total;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) h += w[i] * (a[i] - ca) * (b[i] - cb).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  *rotation = svd.matrixV() * d * svd.matrixU().transpose();
  *translation = cb - *rotation * ca;
}

}  // namespace

bodymodels::PoseVector InitialPose(const bodymodels::BodyModel& body,
                                   std::span<const Correspondence> correspondences,
                                   const GaussianPosePrior& prior,
                                   const InitialPoseOptions& options) {
  bodymodels::PoseVector theta = prior.MeanPose();
  bodymodels::LimbTransforms<double> limbs;
  bodymodels::ForwardKinematics<double>(body.rig.joints_m, theta.data(), &limbs, nullptr);
  std::vector<Eigen::Vector3d> model, observed;
  std::vector<double> weights;
  for (size_t i = 0; i < correspondences.size(); ++i) {
    const Correspondence& c = correspondences[i];
    if (c.vertex >= body.rest_mesh.num_vertices())
      throw core::Error::BadInput(core::StrCat("InitialPose: correspondences[", i, "].vertex"),
                                  core::StrCat(c.vertex, " is not a vertex of the body"));
    if (!c.point_m.allFinite() || !(c.weight > 0.0) || !std::isfinite(c.weight)) continue;
    model.push_back(bodymodels::SkinVertex(limbs, body.rest_mesh.positions[c.vertex],
                                           body.rig.weights[c.vertex]));
    observed.push_back(c.point_m);
    weights.push_back(c.weight);
  }
  if (model.size() < 3) return theta;

  double scale = 1.0;
  if (options.fit_scale) {
    const double model_size = MedianDistance(model, CoordinateMedian(model));
    const double observed_size = MedianDistance(observed, CoordinateMedian(observed));
    if (model_size > 0.0) scale = std::clamp(observed_size / model_size, 0.5, 2.0);
  }
  for (auto& x : model) x *= scale;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  Kabsch(model, observed, weights, &rotation, &translation);
  // Iteratively reweighted: Geman–McClure weights w η² / (e² + η²)² of the current residuals.
  const double eta_sq = options.robust_scale_m * options.robust_scale_m;
  std::vector<double> robust(weights.size());
  for (int round = 0; round < options.reweighting_rounds; ++round) {
    for (size_t i = 0; i < model.size(); ++i) {
      const double e_sq = (rotation * model[i] + translation - observed[i]).squaredNorm();
      robust[i] = weights[i] * eta_sq / ((e_sq + eta_sq) * (e_sq + eta_sq));
    }
    Kabsch(model, observed, robust, &rotation, &translation);
  }
  theta[bodymodels::kScaleParameter] = scale;
  bodymodels::SetGlobalRotation(theta, Eigen::Quaterniond(rotation).normalized());
  theta.segment<3>(bodymodels::kTranslationParameter) = translation;
  return theta;
}

}  // namespace posebench::fitting
