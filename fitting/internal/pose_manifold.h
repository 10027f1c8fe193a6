// The manifold of θ for Ceres' GradientProblem (Ceres 2.1 takes a Manifold there): every
// quaternion of θ (global and the 22 pose rotations) moves on the unit sphere through
// ceres::QuaternionManifold, the translation and the scale are Euclidean (a multiplicative
// scale, s exp(δ), overflows on the long first step of a line search). One Manifold over the whole
// θ rather than a ceres::ProductManifold of 25 factors: the layout is lbs.h's, and the scale can be
// held fixed by leaving it out of the tangent space. Tangent order: [scale], global rotation (3),
// translation (3), pose rotations (3 each).
#pragma once

#include <ceres/manifold.h>

namespace posebench::fitting::internal {

class PoseManifold final : public ceres::Manifold {
 public:
  explicit PoseManifold(bool fit_scale) : fit_scale_(fit_scale) {}

  int AmbientSize() const override;
  int TangentSize() const override;
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  bool fit_scale_;
  ceres::QuaternionManifold quaternion_;
};

}  // namespace posebench::fitting::internal
