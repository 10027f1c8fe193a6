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

// The rotation R (about `pivot`) minimising Σ w_i ‖R (a_i - pivot) - (b_i - pivot)‖².
Eigen::Matrix3d PivotKabsch(const std::vector<Eigen::Vector3d>& a,
                            const std::vector<Eigen::Vector3d>& b, const std::vector<double>& w,
                            const Eigen::Vector3d& pivot) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) h += w[i] * (a[i] - pivot) * (b[i] - pivot).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixV() * d * svd.matrixU().transpose();
}

// The limb with the largest skinning weight of a vertex.
int DominantLimb(const bodymodels::VertexWeights& w) {
  int best = 0;
  for (int k = 1; k < bodymodels::kMaxInfluences; ++k)
    if (w.joints[static_cast<size_t>(k)] >= 0 &&
        w.weights[static_cast<size_t>(k)] > w.weights[static_cast<size_t>(best)])
      best = k;
  return w.joints[static_cast<size_t>(best)];
}

// Geman–McClure IRLS weights w η² / (e² + η²)² of the residuals of `rotation` about `pivot`.
void RobustWeights(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                   const std::vector<double>& w, const Eigen::Matrix3d& rotation,
                   const Eigen::Vector3d& pivot, double eta_sq, std::vector<double>& out) {
  out.resize(a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const double e_sq = (rotation * (a[i] - pivot) + pivot - b[i]).squaredNorm();
    out[i] = w[i] * eta_sq / ((e_sq + eta_sq) * (e_sq + eta_sq));
  }
}

// Beyond §4.4.1: with θ globally aligned, turns each limb in kinematic order (parents first)
// about its joint by the pivot Kabsch rotation of its own correspondences (robustly reweighted),
// so that the optimiser starts from bones that point the right way.
void AlignLimbs(const bodymodels::BodyModel& body, std::span<const Correspondence> correspondences,
                const InitialPoseOptions& options, bodymodels::PoseVector& theta) {
  std::vector<std::vector<size_t>> by_limb(bodymodels::kNumJoints);
  for (size_t i = 0; i < correspondences.size(); ++i) {
    const Correspondence& c = correspondences[i];
    if (!IsUsable(c)) continue;
    by_limb[static_cast<size_t>(DominantLimb(body.rig.weights[c.vertex]))].push_back(i);
  }
  const double eta_sq = options.robust_scale_m * options.robust_scale_m;
  const double scale = theta[bodymodels::kScaleParameter];
  std::vector<Eigen::Vector3d> model, observed;
  std::vector<double> weights, robust;
  for (int j = 1; j < bodymodels::kNumJoints; ++j) {
    const auto& members = by_limb[static_cast<size_t>(j)];
    if (members.size() < static_cast<size_t>(options.min_limb_correspondences)) continue;
    bodymodels::LimbTransforms<double> limbs;
    std::array<Eigen::Vector3d, bodymodels::kNumJoints> joints;
    bodymodels::ForwardKinematics<double>(body.rig.joints_m, theta.data(), &limbs, &joints);
    model.clear();
    observed.clear();
    weights.clear();
    for (size_t i : members) {
      const Correspondence& c = correspondences[i];
      model.push_back(bodymodels::SkinVertex(limbs, body.rest_mesh.positions[c.vertex],
                                             body.rig.weights[c.vertex]));
      observed.push_back(c.point_m);
      weights.push_back(c.weight);
    }
    const Eigen::Vector3d pivot = joints[static_cast<size_t>(j)];
    Eigen::Matrix3d turn = PivotKabsch(model, observed, weights, pivot);
    for (int round = 0; round < options.reweighting_rounds; ++round) {
      RobustWeights(model, observed, weights, turn, pivot, eta_sq, robust);
      turn = PivotKabsch(model, observed, robust, pivot);
    }
    // World rotations (without the scale) of the limb and of the frame its rotation is relative
    // to: the parent's, times the clavicle's for a shoulder.
    const int parent = bodymodels::JointParent(j);
    const Eigen::Matrix3d world = limbs.linear[static_cast<size_t>(j)] / scale;
    Eigen::Matrix3d base = limbs.linear[static_cast<size_t>(parent)] / scale;
    const int clavicle = bodymodels::ClavicleRotation(j);
    if (clavicle >= 0) base = base * bodymodels::JointRotation(theta, clavicle).toRotationMatrix();
    const Eigen::Matrix3d local = base.transpose() * turn * world;
    bodymodels::SetJointRotation(theta, j, Eigen::Quaterniond(local).normalized());
  }
}

}  // namespace

bodymodels::PoseVector InitialPose(const bodymodels::BodyModel& body,
                                   std::span<const Correspondence> correspondences,
                                   const GaussianPosePrior& prior,
                                   const InitialPoseOptions& options) {
  std::vector<const Correspondence*> usable, torso;
  for (size_t i = 0; i < correspondences.size(); ++i) {
    const Correspondence& c = correspondences[i];
    if (c.vertex >= body.rest_mesh.num_vertices())
      throw core::Error::BadInput(core::StrCat("InitialPose: correspondences[", i, "].vertex"),
                                  core::StrCat(c.vertex, " is not a vertex of the body"));
    if (!IsUsable(c)) continue;
    usable.push_back(&c);
    const int limb = DominantLimb(body.rig.weights[c.vertex]);
    if (limb == bodymodels::Index(bodymodels::Joint::kHipCenter) ||
        limb == bodymodels::Index(bodymodels::Joint::kSpine) ||
        limb == bodymodels::Index(bodymodels::Joint::kShoulderCenter))
      torso.push_back(&c);
  }
  bodymodels::PoseVector theta = prior.MeanPose();
  if (usable.size() < 3) return theta;
  const double eta_sq = options.robust_scale_m * options.robust_scale_m;
  std::vector<Eigen::Vector3d> model, observed;
  std::vector<double> weights, robust;
  // With the limbs aligned, the spread of the posed model matches the points' far better than
  // the mean pose's does (a crouch is smaller than the A-pose), so scale and global alignment
  // are estimated again after each limb alignment.
  const int passes = options.align_limbs ? options.limb_passes : 1;
  for (int pass = 0; pass < passes; ++pass) {
    // The corresponded vertices in θ's joint rotations, without the global similarity.
    bodymodels::PoseVector local = theta;
    local[bodymodels::kScaleParameter] = 1.0;
    bodymodels::SetGlobalRotation(local, Eigen::Quaterniond::Identity());
    local.segment<3>(bodymodels::kTranslationParameter).setZero();
    bodymodels::LimbTransforms<double> limbs;
    bodymodels::ForwardKinematics<double>(body.rig.joints_m, local.data(), &limbs, nullptr);
    // The first pass, from the mean pose, aligns the torso alone (its shape hardly depends on
    // the pose); later passes, with the limbs aligned, use every correspondence.
    const bool torso_only =
        options.align_limbs && pass == 0 &&
        torso.size() >= static_cast<size_t>(std::max(3, options.min_limb_correspondences));
    model.clear();
    observed.clear();
    weights.clear();
    for (const Correspondence* c : torso_only ? torso : usable) {
      model.push_back(bodymodels::SkinVertex(limbs, body.rest_mesh.positions[c->vertex],
                                             body.rig.weights[c->vertex]));
      observed.push_back(c->point_m);
      weights.push_back(c->weight);
    }
    robust.resize(weights.size());
    double scale = 1.0;
    if (options.fit_scale) {
      const double observed_size = MedianDistance(observed, CoordinateMedian(observed));
      const double model_size = MedianDistance(model, CoordinateMedian(model));
      if (model_size > 0.0) scale = std::clamp(observed_size / model_size, 0.5, 2.0);
    }
    for (auto& x : model) x *= scale;
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    Kabsch(model, observed, weights, &rotation, &translation);
    // Iteratively reweighted: Geman–McClure weights w η² / (e² + η²)² of the current residuals.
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
    if (options.align_limbs) AlignLimbs(body, correspondences, options, theta);
  }
  return theta;
}

}  // namespace posebench::fitting
