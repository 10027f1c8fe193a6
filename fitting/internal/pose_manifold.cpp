#include "fitting/internal/pose_manifold.h"

#include <algorithm>
#include <cmath>

#include "bodymodels/lbs.h"

namespace posebench::fitting::internal {
namespace {

using bodymodels::kGlobalRotationParameter;
using bodymodels::kNumPoseParameters;
using bodymodels::kNumPoseRotations;
using bodymodels::kScaleParameter;
using bodymodels::kTranslationParameter;

// Ambient offsets of the quaternions, in tangent order.
int QuaternionOffset(int q) {
  return q == 0 ? kGlobalRotationParameter : bodymodels::JointRotationParameter(q - 1);
}
constexpr int kNumQuaternions = 1 + kNumPoseRotations;

// Tangent offsets: s = scale (when fitted), then the global rotation, the translation and the
// pose rotations.
struct TangentLayout {
  int scale, global, translation, first_pose;
  explicit TangentLayout(bool fit_scale)
      : scale(fit_scale ? 0 : -1),
        global(fit_scale ? 1 : 0),
        translation(global + 3),
        first_pose(translation + 3) {}
  int Quaternion(int q) const { return q == 0 ? global : first_pose + 3 * (q - 1); }
};

}  // namespace

int PoseManifold::AmbientSize() const {
  return kNumPoseParameters;
}

int PoseManifold::TangentSize() const {
  return (fit_scale_ ? 1 : 0) + 6 + 3 * kNumPoseRotations;
}

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const TangentLayout t(fit_scale_);
  x_plus_delta[kScaleParameter] =
      fit_scale_ ? x[kScaleParameter] + delta[t.scale] : x[kScaleParameter];
  for (int i = 0; i < 3; ++i)
    x_plus_delta[kTranslationParameter + i] =
        x[kTranslationParameter + i] + delta[t.translation + i];
  for (int q = 0; q < kNumQuaternions; ++q) {
    const int o = QuaternionOffset(q);
    if (!quaternion_.Plus(x + o, delta + t.Quaternion(q), x_plus_delta + o)) return false;
  }
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  const TangentLayout t(fit_scale_);
  const int cols = TangentSize();
  std::fill(jacobian, jacobian + kNumPoseParameters * cols, 0.0);
  auto at = [&](int row, int col) -> double& { return jacobian[row * cols + col]; };
  if (fit_scale_) at(kScaleParameter, t.scale) = 1.0;
  for (int i = 0; i < 3; ++i) at(kTranslationParameter + i, t.translation + i) = 1.0;
  double block[12];
  for (int q = 0; q < kNumQuaternions; ++q) {
    const int o = QuaternionOffset(q);
    if (!quaternion_.PlusJacobian(x + o, block)) return false;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 3; ++c) at(o + r, t.Quaternion(q) + c) = block[3 * r + c];
  }
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const TangentLayout t(fit_scale_);
  if (fit_scale_) y_minus_x[t.scale] = y[kScaleParameter] - x[kScaleParameter];
  for (int i = 0; i < 3; ++i)
    y_minus_x[t.translation + i] = y[kTranslationParameter + i] - x[kTranslationParameter + i];
  for (int q = 0; q < kNumQuaternions; ++q) {
    const int o = QuaternionOffset(q);
    if (!quaternion_.Minus(y + o, x + o, y_minus_x + t.Quaternion(q))) return false;
  }
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  const TangentLayout t(fit_scale_);
  const int rows = TangentSize();
  std::fill(jacobian, jacobian + rows * kNumPoseParameters, 0.0);
  auto at = [&](int row, int col) -> double& { return jacobian[row * kNumPoseParameters + col]; };
  if (fit_scale_) at(t.scale, kScaleParameter) = 1.0;
  for (int i = 0; i < 3; ++i) at(t.translation + i, kTranslationParameter + i) = 1.0;
  double block[12];
  for (int q = 0; q < kNumQuaternions; ++q) {
    const int o = QuaternionOffset(q);
    if (!quaternion_.MinusJacobian(x + o, block)) return false;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) at(t.Quaternion(q) + r, o + c) = block[4 * r + c];
  }
  return true;
}

}  // namespace posebench::fitting::internal
