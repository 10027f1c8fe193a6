#include "methods/joint_proposals.h"

#include <algorithm>
#include <cmath>

#include "bodymodels/parts.h"
#include "bodymodels/skeleton.h"
#include "core/error.h"

namespace posebench::methods {
namespace {

using bodymodels::BodyPart;
using bodymodels::Joint;

constexpr int P(BodyPart part) {
  return static_cast<int>(part);
}

// Density and mean-shift target at x: sum_i w_i k_i and sum_i w_i k_i x_i.
double Density(std::span<const Eigen::Vector3d> points, std::span<const double> weights,
               const Eigen::Vector3d& x, double inv_b2, Eigen::Vector3d* weighted_mean) {
  double total = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    const double k = weights[i] * std::exp(-(x - points[i]).squaredNorm() * inv_b2);
    total += k;
    sum += k * points[i];
  }
  if (weighted_mean != nullptr) *weighted_mean = total > 0.0 ? Eigen::Vector3d(sum / total) : x;
  return total;
}

}  // namespace

const std::array<std::vector<int>, kNumJoints>& JointParts() {
  static const std::array<std::vector<int>, kNumJoints> parts = [] {
    std::array<std::vector<int>, kNumJoints> p;
    const auto set = [&](Joint joint, std::vector<int> list) {
      p[static_cast<size_t>(bodymodels::Index(joint))] = std::move(list);
    };
    set(Joint::kHipCenter, {P(BodyPart::kLeftLowerTorso), P(BodyPart::kRightLowerTorso)});
    set(Joint::kSpine, {P(BodyPart::kLeftUpperTorso), P(BodyPart::kRightUpperTorso)});
    set(Joint::kShoulderCenter, {P(BodyPart::kNeck)});
    set(Joint::kHead, {P(BodyPart::kLeftUpperHead), P(BodyPart::kRightUpperHead),
                       P(BodyPart::kLeftLowerHead), P(BodyPart::kRightLowerHead)});
    set(Joint::kShoulderLeft, {P(BodyPart::kLeftShoulder)});
    set(Joint::kElbowLeft, {P(BodyPart::kLeftElbow)});
    set(Joint::kWristLeft, {P(BodyPart::kLeftWrist)});
    set(Joint::kHandLeft, {P(BodyPart::kLeftHand)});
    set(Joint::kShoulderRight, {P(BodyPart::kRightShoulder)});
    set(Joint::kElbowRight, {P(BodyPart::kRightElbow)});
    set(Joint::kWristRight, {P(BodyPart::kRightWrist)});
    set(Joint::kHandRight, {P(BodyPart::kRightHand)});
    set(Joint::kHipLeft, {P(BodyPart::kLeftLowerTorso)});
    set(Joint::kKneeLeft, {P(BodyPart::kLeftKnee)});
    set(Joint::kAnkleLeft, {P(BodyPart::kLeftAnkle)});
    set(Joint::kFootLeft, {P(BodyPart::kLeftFoot)});
    set(Joint::kHipRight, {P(BodyPart::kRightLowerTorso)});
    set(Joint::kKneeRight, {P(BodyPart::kRightKnee)});
    set(Joint::kAnkleRight, {P(BodyPart::kRightAnkle)});
    set(Joint::kFootRight, {P(BodyPart::kRightFoot)});
    return p;
  }();
  return parts;
}

std::vector<Mode> MeanShiftModes(std::span<const Eigen::Vector3d> points,
                                 std::span<const double> weights, double bandwidth_m,
                                 const MeanShiftOptions& options) {
  POSEBENCH_CHECK(points.size() == weights.size());
  POSEBENCH_CHECK(bandwidth_m > 0.0);
  std::vector<Mode> modes;
  if (points.empty()) return modes;
  const double inv_b2 = 1.0 / (bandwidth_m * bandwidth_m);
  const size_t n = points.size();
  const size_t seeds = std::min<size_t>(n, static_cast<size_t>(std::max(1, options.max_seeds)));
  for (size_t s = 0; s < seeds; ++s) {
    // Evenly strided seeds: seed s is point floor(s * n / seeds).
    Eigen::Vector3d x = points[s * n / seeds];
    for (int it = 0; it < options.max_iterations; ++it) {
      Eigen::Vector3d next;
      Density(points, weights, x, inv_b2, &next);
      const double step = (next - x).norm();
      x = next;
      if (step < options.tolerance * bandwidth_m) break;
    }
    const double confidence = Density(points, weights, x, inv_b2, nullptr);
    bool merged = false;
    for (Mode& mode : modes) {
      if ((mode.position_m - x).norm() < 0.5 * bandwidth_m) {
        if (confidence > mode.confidence) mode = {x, confidence};
        merged = true;
        break;
      }
    }
    if (!merged) modes.push_back({x, confidence});
  }
  std::stable_sort(modes.begin(), modes.end(),
                   [](const Mode& a, const Mode& b) { return a.confidence > b.confidence; });
  if (modes.size() > static_cast<size_t>(options.max_modes))
    modes.resize(static_cast<size_t>(options.max_modes));
  return modes;
}

Eigen::Vector3d PushBack(const Eigen::Vector3d& p_camera_m, double push_back_m) {
  const double norm = p_camera_m.norm();
  if (norm <= 0.0) return p_camera_m;
  return p_camera_m * ((norm + push_back_m) / norm);
}

std::vector<std::vector<Mode>> ProposeJoints(std::span<const Eigen::Vector3d> points,
                                             std::span<const float> probabilities,
                                             std::span<const ProposalParams> params,
                                             const MeanShiftOptions& options) {
  POSEBENCH_CHECK(probabilities.size() == points.size() * kNumParts);
  POSEBENCH_CHECK(params.size() == static_cast<size_t>(kNumJoints));
  std::vector<std::vector<Mode>> result(kNumJoints);
  std::vector<Eigen::Vector3d> selected;
  std::vector<double> weights;
  for (int j = 0; j < kNumJoints; ++j) {
    const ProposalParams& q = params[static_cast<size_t>(j)];
    const std::vector<int>& parts = JointParts()[static_cast<size_t>(j)];
    selected.clear();
    weights.clear();
    for (size_t i = 0; i < points.size(); ++i) {
      double p = 0.0;
      for (int c : parts) p += probabilities[i * kNumParts + static_cast<size_t>(c)];
      if (p < q.probability_threshold || p <= 0.0) continue;
      const double z = points[i].z();
      selected.push_back(points[i]);
      weights.push_back(p * z * z);  // Shotton 2011 Eq. 4: w_ic = P(c | I, x_i) d_I(x_i)^2.
    }
    if (selected.size() > static_cast<size_t>(options.max_points)) {
      const size_t n = selected.size(), m = static_cast<size_t>(options.max_points);
      for (size_t k = 0; k < m; ++k) {
        selected[k] = selected[k * n / m];
        weights[k] = weights[k * n / m];
      }
      selected.resize(m);
      weights.resize(m);
    }
    std::vector<Mode> modes = MeanShiftModes(selected, weights, q.bandwidth_m, options);
    for (Mode& mode : modes) mode.position_m = PushBack(mode.position_m, q.push_back_m);
    result[static_cast<size_t>(j)] = std::move(modes);
  }
  return result;
}

}  // namespace posebench::methods
