// The Gaussian pose prior used as the GDPM baseline of "Regularity Guaranteed Human Pose
// Correction" (§5.2), after Dantone et al., "Human pose estimation using body parts dependent
// joint regressors": a pictorial-structure pairwise term, one 3-D Gaussian per bone on the offset
// from the parent joint to the child, divided by the individual's scale (SkeletonScale).
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/json.h"
#include "fitting/skeleton_feature.h"

namespace posebench::fitting {

struct GaussianPairwisePriorOptions {
  // Added to each covariance's diagonal, in scale-normalised units² (an offset divided by the
  // total bone length): keeps the covariance invertible for bones that never move in the training
  // set. 1e-6 is a standard deviation of 0.1% of the total bone length (a few millimetres).
  double ridge = 1e-6;
};

class GaussianPairwisePrior {
 public:
  // Per bone the sample mean and covariance (1/N) of (x_j - x_parent(j)) / SkeletonScale(S), plus
  // the ridge. Bad-input Error when there are no skeletons, a joint is not finite, a skeleton has
  // zero scale or the ridge is not positive and finite.
  static GaussianPairwisePrior Learn(std::span<const JointPositions> ground_truth,
                                     const GaussianPairwisePriorOptions& options = {});

  // -log of the product of the bone Gaussians at c's normalised offsets:
  // Σ_b ½ (o_b - m_b)ᵀ Σ_b⁻¹ (o_b - m_b) + ½ log det(2π Σ_b), with o_b the offset of bone b divided
  // by `scale_m`; the one-argument form divides by SkeletonScale(c). scale_m must be positive.
  double Energy(const JointPositions& c) const;
  double Energy(const JointPositions& c, double scale_m) const;

  const Eigen::Vector3d& mean(int bone) const { return means_.at(static_cast<size_t>(bone)); }
  const Eigen::Matrix3d& covariance(int bone) const {
    return covariances_.at(static_cast<size_t>(bone));
  }

  // {"format": "posebench.gaussian_pairwise_prior", "version": 1, "bones": [19 child joint names],
  // "means": [19 x [x, y, z]], "covariances": [19 x 3 x [3]]} (covariances include the ridge).
  // FromJson checks every field and that each covariance is symmetric positive definite; errors
  // are bad-input Errors "<where>: <key>: <what>".
  core::Json ToJson() const;
  static GaussianPairwisePrior FromJson(const core::Json& json, std::string_view where);

 private:
  GaussianPairwisePrior(std::vector<Eigen::Vector3d> means,
                        std::vector<Eigen::Matrix3d> covariances);

  std::vector<Eigen::Vector3d> means_;
  std::vector<Eigen::Matrix3d> covariances_;
  std::vector<Eigen::Matrix3d> precisions_;
  double log_normalizer_ = 0.0;  // Σ_b ½ log det(2π Σ_b).
};

}  // namespace posebench::fitting
