// The Gaussian pose prior of the MSIG paper's Eq. 20, E_prior = (a - μ)ᵀ Λ (a - μ), learned from
// training poses. a(θ) are the 22 pose rotations of θ (lbs.h: 20 joints, 2 clavicles) as rotation
// vectors (axis × angle, 66 values): unlike quaternion components they have no sign ambiguity and
// no unit-norm constraint, so a Gaussian over them is well defined. The global similarity (scale,
// rotation, translation) is not part of the prior.
#pragma once

#include <cmath>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/lbs.h"
#include "core/json.h"

namespace posebench::fitting {

inline constexpr int kPriorDimension = 3 * bodymodels::kNumPoseRotations;  // 66

using PriorVector = Eigen::Matrix<double, kPriorDimension, 1>;
using PriorMatrix = Eigen::Matrix<double, kPriorDimension, kPriorDimension>;

// Rotation vector (axis × angle, angle in [0, π]) of the quaternion (w, x, y, z) at q, which need
// not be normalised. q and -q give the same vector. Smooth at the identity, so jets pass through.
template <typename T>
void QuaternionToRotationVector(const T* q, T* rotation_vector) {
  using std::atan2;
  using std::sqrt;
  const T sin_sq = q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (sin_sq > T(0.0)) {
    const T sin_half = sqrt(sin_sq);
    const T angle = T(2.0) * (q[0] < T(0.0) ? atan2(-sin_half, -q[0]) : atan2(sin_half, q[0]));
    const T k = angle / sin_half;
    for (int i = 0; i < 3; ++i) rotation_vector[i] = k * q[i + 1];
  } else {
    // First order at the identity: 2 (x, y, z) / w.
    const T k = T(2.0) / q[0];
    for (int i = 0; i < 3; ++i) rotation_vector[i] = k * q[i + 1];
  }
}

struct PriorOptions {
  // Added to the covariance's diagonal (rad²): keeps Λ finite for rotations that never move in
  // the training poses (or when there are fewer poses than 66) and bounds how hard the prior pulls.
  double regularisation_rad2 = 1e-3;
};

class GaussianPosePrior {
 public:
  // Mean zero (every pose rotation at the rest pose), covariance stddev_rad² I.
  static GaussianPosePrior Isotropic(double stddev_rad);
  // Sample mean and covariance (1/N) of a(θ) over the poses, plus the regularisation. θ of the
  // 96-value layout of lbs.h; a std::vector θ may also have the older 88 values (both clavicles
  // at the rest pose). Bad-input Error naming the pose when there are none, a θ has another
  // length or a quaternion is zero or not finite.
  static GaussianPosePrior Learn(std::span<const bodymodels::PoseVector> poses,
                                 const PriorOptions& options = {});
  static GaussianPosePrior Learn(std::span<const std::vector<double>> thetas,
                                 const PriorOptions& options = {});

  // The JSON form: {"format": "posebench.gaussian_pose_prior", "version": 1, "parameterisation":
  // "rotation_vectors", "rotations": [names], "mean": [66], "covariance": [66 rows of 66]} (the
  // covariance already regularised). FromJson checks every field and that the covariance is
  // symmetric positive definite; errors are bad-input Errors "<source_name>: <key>: <what>".
  core::Json ToJson() const;
  static GaussianPosePrior FromJson(const core::Json& json, std::string_view source_name);
  void Save(const std::filesystem::path& path) const;
  static GaussianPosePrior Load(const std::filesystem::path& path);

  const PriorVector& mean() const { return mean_; }
  const PriorMatrix& covariance() const { return covariance_; }
  const PriorMatrix& precision() const { return precision_; }  // Λ = covariance⁻¹

  // a(θ): the 66 rotation-vector components of θ's pose rotations.
  template <typename T>
  void PoseFeatures(const T* theta, T* features) const {
    for (int r = 0; r < bodymodels::kNumPoseRotations; ++r)
      QuaternionToRotationVector(theta + bodymodels::JointRotationParameter(r), features + 3 * r);
  }
  // MSIG paper Eq. 20: (a(θ) - μ)ᵀ Λ (a(θ) - μ), for any scalar type (Ceres jets included).
  template <typename T>
  T Energy(const T* theta) const {
    T features[kPriorDimension];
    PoseFeatures(theta, features);
    T residual[kPriorDimension];
    for (int i = 0; i < kPriorDimension; ++i) residual[i] = features[i] - T(mean_[i]);
    T energy(0.0);
    for (int i = 0; i < kPriorDimension; ++i) {
      T row(0.0);
      for (int j = 0; j < kPriorDimension; ++j) row += T(precision_(i, j)) * residual[j];
      energy += residual[i] * row;
    }
    return energy;
  }
  // Energy(θ), and its gradient with respect to all 96 values of θ added to `gradient` (scaled by
  // `scale`); the fast path of the fitter (per-rotation jets instead of 96-wide ones).
  double EnergyAndGradient(const double* theta, double scale, double* gradient) const;

  // θ of the mean: unit scale, identity global rotation, zero translation, each pose rotation the
  // exponential of its mean rotation vector (MSIG §4.4.1's starting pose).
  bodymodels::PoseVector MeanPose() const;

 private:
  GaussianPosePrior(const PriorVector& mean, const PriorMatrix& covariance);

  PriorVector mean_;
  PriorMatrix covariance_;
  PriorMatrix precision_;
};

}  // namespace posebench::fitting
