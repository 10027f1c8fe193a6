// Joint proposals from per-pixel body-part probabilities (Shotton et al. 2011, §4): for each joint
// the foreground pixels, back-projected to camera-frame 3D points, are weighted by the
// probability of the joint's parts times the squared depth, w = P(c | x) d(x)^2 (so that the
// weight does not depend on how far the body is), pixels below a probability threshold are
// dropped, weighted mean shift with a Gaussian kernel of bandwidth b finds the modes of the
// density, and each mode is pushed back by zeta along its viewing ray, because the parts lie on
// the surface while the joints lie inside the body.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace posebench::methods {

inline constexpr int kNumParts = 31;
inline constexpr int kNumJoints = 20;

// The parts whose probabilities a joint's proposals use, per canonical joint (docs/methods.md).
// Joints with a part of their own (head, neck, shoulders, elbows, wrists, hands, knees, ankles,
// feet) use it; HipCenter uses both lower-torso parts, Spine both upper-torso parts and HipLeft /
// HipRight the lower-torso part of their side.
const std::array<std::vector<int>, kNumJoints>& JointParts();

// One joint's proposal parameters (Shotton 2011 report roughly b = 0.065 m, lambda = 0.14,
// zeta = 0.039 m, tuned on held-out images).
struct ProposalParams {
  double probability_threshold =
      0.14;                    // lambda: pixels with P(parts of j | x) below it are dropped
  double bandwidth_m = 0.065;  // b: Gaussian kernel exp(-||(x - x_i) / b||^2)
  double push_back_m = 0.039;  // zeta: along the viewing ray, away from the camera
  bool operator==(const ProposalParams&) const = default;
};

struct MeanShiftOptions {
  int max_seeds = 24;     // Starting points, evenly strided over the weighted points.
  int max_points = 1500;  // Points kept per joint (evenly strided) to bound the cost.
  int max_iterations = 30;
  double tolerance = 1e-3;  // Stop when a step is shorter than tolerance * bandwidth.
  int max_modes = 3;        // Modes returned per joint, by decreasing confidence.
};

struct Mode {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double confidence = 0.0;  // Density at the mode: sum_i w_i exp(-||(m - x_i) / b||^2).
};

// Modes of f(x) = sum_i w_i exp(-||(x - x_i) / b||^2) (Shotton 2011 Eq. 4) found by mean shift
// from evenly strided seeds; converged points within b / 2 of a stronger mode merge into it.
// Sorted by decreasing confidence (ties: first found), at most options.max_modes.
std::vector<Mode> MeanShiftModes(std::span<const Eigen::Vector3d> points,
                                 std::span<const double> weights, double bandwidth_m,
                                 const MeanShiftOptions& options = {});

// p moved by push_back_m along the ray from the camera centre through p.
Eigen::Vector3d PushBack(const Eigen::Vector3d& p_camera_m, double push_back_m);

// Proposals of every joint for one frame. points: n camera-frame points (metres) of the
// foreground pixels; probabilities: n x kNumParts, row-major, P(c | x). params: one per joint.
// Result[j] holds joint j's pushed-back modes (empty when no pixel passes the threshold).
std::vector<std::vector<Mode>> ProposeJoints(std::span<const Eigen::Vector3d> points,
                                             std::span<const float> probabilities,
                                             std::span<const ProposalParams> params,
                                             const MeanShiftOptions& options = {});

}  // namespace posebench::methods
