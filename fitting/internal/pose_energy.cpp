#include "fitting/internal/pose_energy.h"

#include <cmath>

#include <ceres/jet.h>

#include "core/error.h"
#include "fitting/internal/kinematics_adjoint.h"

namespace posebench::fitting::internal {
namespace {

using bodymodels::kNumJoints;
using bodymodels::kNumPoseParameters;
using Jet6 = ceres::Jet<double, 6>;
using Jet7 = ceres::Jet<double, 7>;

// Eq. 21's term of one sphere pair, measured in the rest body's units (distances divided by the
// global scale s) so that the radii K_st keep their meaning at any scale: σ_γ(K - d/s) / (d/s).
template <typename T>
T SpherePairEnergy(const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 1>& b, const T& scale,
                   double radii_sum, double gamma) {
  using std::exp;
  T d = (a - b).norm() / scale;
  if (d < T(1e-4)) d = T(1e-4);  // Coincident centres: a large finite penalty.
  return T(1.0) / (T(1.0) + exp(-T(gamma) * (T(radii_sum) - d))) / d;
}

}  // namespace

double DepthWeight(const Eigen::Vector3d& point_m, const FitOptions& options) {
  return options.depth_weighting ? point_m.z() * point_m.z() : 1.0;
}

Eigen::Vector3d ViewingRay(const Eigen::Vector3d& point_m) {
  return point_m.normalized();
}

Eigen::Vector3d BlendNormal(const bodymodels::LimbTransforms<double>& limbs,
                            const Eigen::Vector3f& rest_normal,
                            const bodymodels::VertexWeights& weights) {
  const Eigen::Vector3d n = rest_normal.cast<double>();
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int k = 0; k < bodymodels::kMaxInfluences; ++k) {
    const int l = weights.joints[static_cast<size_t>(k)];
    if (l >= 0)
      m += static_cast<double>(weights.weights[static_cast<size_t>(k)]) *
           (limbs.linear[static_cast<size_t>(l)] * n);
  }
  return m;
}

std::vector<DataPoint> MakeDataPoints(std::span<const Correspondence> correspondences,
                                      size_t num_vertices, const FitOptions& options,
                                      int* usable_count) {
  std::vector<size_t> usable;
  for (size_t i = 0; i < correspondences.size(); ++i) {
    const Correspondence& c = correspondences[i];
    if (c.vertex >= num_vertices)
      throw core::Error::BadInput(
          core::StrCat("FitPose: correspondences[", i, "].vertex"),
          core::StrCat(c.vertex, " is not a vertex of the body (", num_vertices, " vertices)"));
    if (IsUsable(c)) usable.push_back(i);
  }
  if (usable_count != nullptr) *usable_count = static_cast<int>(usable.size());
  size_t keep = usable.size();
  if (options.max_correspondences > 0)
    keep = std::min(keep, static_cast<size_t>(options.max_correspondences));
  const double factor =
      keep == 0 ? 1.0 : static_cast<double>(usable.size()) / static_cast<double>(keep);
  std::vector<DataPoint> points;
  points.reserve(keep);
  for (size_t k = 0; k < keep; ++k) {
    // Even stride: index floor(k n / keep), deterministic and spread over the whole image.
    const Correspondence& c = correspondences[usable[k * usable.size() / keep]];
    points.push_back({c.point_m, ViewingRay(c.point_m), c.vertex,
                      DepthWeight(c.point_m, options) * c.weight * factor});
  }
  return points;
}

PoseEnergy::PoseEnergy(const FitBody& body, const GaussianPosePrior& prior,
                       const FitOptions& options)
    : body_(&body), prior_(&prior), options_(options) {}

void PoseEnergy::SetDataPoints(std::vector<DataPoint> points, double constant_data) {
  points_ = std::move(points);
  constant_data_ = constant_data;
}

double PoseEnergy::Evaluate(const double* theta, double* gradient, FitEnergy* terms) const {
  const bodymodels::Rig& rig = body_->body().rig;
  const std::vector<Eigen::Vector3f>& rest = body_->body().rest_mesh.positions;
  const std::vector<Eigen::Vector3f>& normals = body_->rest_normals();
  bodymodels::LimbTransforms<double> limbs;
  std::array<Eigen::Vector3d, kNumJoints> joints;
  bodymodels::ForwardKinematics<double>(rig.joints_m, theta, &limbs, &joints);
  // dE/d(limb transform), carried back to θ by the reverse pass of the forward kinematics.
  LimbLinearAdjoints adjoint_linear;
  LimbOffsetAdjoints adjoint_offset;
  adjoint_linear.fill(Eigen::Matrix3d::Zero());
  adjoint_offset.fill(Eigen::Vector3d::Zero());
  Eigen::Map<Eigen::Matrix<double, kNumPoseParameters, 1>> grad(gradient, kNumPoseParameters);
  if (gradient != nullptr) grad.setZero();

  // Eq. 19, the data term with soft visibility.
  const double eta_sq = options_.geman_mcclure_scale_m * options_.geman_mcclure_scale_m;
  const double beta = options_.visibility_sharpness, tau = options_.backfacing_cost;
  double data = 0.0;
  for (const DataPoint& p : points_) {
    const bodymodels::VertexWeights& vw = rig.weights[p.vertex];
    const Eigen::Vector3d rest_p = rest[p.vertex].cast<double>();
    const Eigen::Vector3d rest_n = normals[p.vertex].cast<double>();
    // Eq. 16 for the position; the same blend of the limbs' linear parts turns the rest normal
    // (exact where one limb moves the vertex, a blend near joints; normalised in PointEnergy).
    Eigen::Vector3d x = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
    for (int k = 0; k < bodymodels::kMaxInfluences; ++k) {
      const int l = vw.joints[static_cast<size_t>(k)];
      if (l < 0) continue;
      const auto sl = static_cast<size_t>(l);
      const double alpha = vw.weights[static_cast<size_t>(k)];
      x += alpha * (limbs.linear[sl] * rest_p + limbs.offset[sl]);
      m += alpha * (limbs.linear[sl] * rest_n);
    }
    if (gradient == nullptr) {
      data += p.weight * PointEnergy<double>(x, m, p, eta_sq, beta, tau);
      continue;
    }
    Eigen::Matrix<Jet6, 3, 1> xj, mj;
    for (int i = 0; i < 3; ++i) {
      xj[i] = Jet6(x[i], i);
      mj[i] = Jet6(m[i], 3 + i);
    }
    const Jet6 e = PointEnergy<Jet6>(xj, mj, p, eta_sq, beta, tau);
    data += p.weight * e.a;
    const double scale = options_.data_weight * p.weight;
    const Eigen::Vector3d gx = scale * e.v.head<3>(), gm = scale * e.v.tail<3>();
    for (int k = 0; k < bodymodels::kMaxInfluences; ++k) {
      const int l = vw.joints[static_cast<size_t>(k)];
      if (l < 0) continue;
      const auto sl = static_cast<size_t>(l);
      const double alpha = vw.weights[static_cast<size_t>(k)];
      adjoint_linear[sl] += alpha * (gx * rest_p.transpose() + gm * rest_n.transpose());
      adjoint_offset[sl] += alpha * gx;
    }
  }
  data = options_.data_weight * (data + constant_data_);

  // Eq. 21 over every pair of one left-leg and one right-leg sphere.
  double intersection = 0.0;
  const auto& spheres = body_->spheres();
  if (options_.intersection_weight != 0.0 && !spheres.empty()) {
    std::vector<Eigen::Vector3d> centres(spheres.size());
    for (size_t s = 0; s < spheres.size(); ++s) {
      const auto l = static_cast<size_t>(spheres[s].limb);
      centres[s] = limbs.linear[l] * spheres[s].center_m.cast<double>() + limbs.offset[l];
    }
    std::vector<Eigen::Vector3d> centre_adjoint(spheres.size(), Eigen::Vector3d::Zero());
    const double gamma = options_.intersection_sharpness_per_m;
    for (size_t s = 0; s < spheres.size(); ++s) {
      if (spheres[s].leg != 0) continue;
      for (size_t t = 0; t < spheres.size(); ++t) {
        if (spheres[t].leg != 1) continue;
        const double radii = spheres[s].radius_m + spheres[t].radius_m;
        if (gradient == nullptr) {
          intersection += SpherePairEnergy<double>(centres[s], centres[t], theta[0], radii, gamma);
          continue;
        }
        Eigen::Matrix<Jet7, 3, 1> a, b;
        for (int i = 0; i < 3; ++i) {
          a[i] = Jet7(centres[s][i], i);
          b[i] = Jet7(centres[t][i], 3 + i);
        }
        const Jet7 e = SpherePairEnergy<Jet7>(a, b, Jet7(theta[0], 6), radii, gamma);
        intersection += e.a;
        centre_adjoint[s] += options_.intersection_weight * e.v.head<3>();
        centre_adjoint[t] += options_.intersection_weight * e.v.segment<3>(3);
        grad[bodymodels::kScaleParameter] += options_.intersection_weight * e.v[6];
      }
    }
    if (gradient != nullptr) {
      for (size_t s = 0; s < spheres.size(); ++s) {
        const auto l = static_cast<size_t>(spheres[s].limb);
        adjoint_linear[l] += centre_adjoint[s] * spheres[s].center_m.cast<double>().transpose();
        adjoint_offset[l] += centre_adjoint[s];
      }
    }
    intersection *= options_.intersection_weight;
  }

  if (gradient != nullptr)
    AddForwardKinematicsGradient(rig.joints_m, theta, limbs, joints, adjoint_linear, adjoint_offset,
                                 gradient);

  // Eq. 20.
  double prior = 0.0;
  if (options_.prior_weight != 0.0)
    prior =
        options_.prior_weight * prior_->EnergyAndGradient(theta, options_.prior_weight, gradient);

  if (terms != nullptr) *terms = {data, prior, intersection};
  return data + prior + intersection;
}

}  // namespace posebench::fitting::internal
