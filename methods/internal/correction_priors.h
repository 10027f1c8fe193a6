// The pose priors E_r of the correction methods behind methods::CorrectionPrior: the von
// Mises-Fisher mixture of "Regularity Guaranteed Human Pose Correction" (Eq. 12-13) with an
// incremental evaluator over the bones touching the moving joint, and the Gaussian pairwise prior
// of its GDPM baseline at the ES's scale.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "fitting/gaussian_pairwise_prior.h"
#include "fitting/vmf_prior.h"
#include "methods/pose_correction.h"

namespace posebench::methods::internal {

class VmfCorrectionPrior final : public CorrectionPrior {
 public:
  explicit VmfCorrectionPrior(fitting::VmfPosePrior prior);
  const fitting::VmfPosePrior& prior() const { return prior_; }
  // fitting::VmfPosePrior::BoneLogDensity split into a direction-free part, summed per cluster
  // over all bones with log pi_k (ClusterConstant: log pi_k + sum_j log C_3(kappa_j^k)), and the
  // part that moves with the bone, <kappa_j^k mu_j^k, d> (BoneDot), so that the evaluator's inner
  // loop is one 3-D dot product per cluster and moving bone.
  double BoneDot(int cluster, int bone, const Eigen::Vector3d& direction) const {
    return scaled_means_[static_cast<size_t>(cluster) * fitting::kNumBones +
                         static_cast<size_t>(bone)]
        .dot(direction);
  }
  double ClusterConstant(int cluster) const {
    return cluster_constants_[static_cast<size_t>(cluster)];
  }
  double Energy(const CorrectionSkeleton& corrected, double scale_m) const override;
  std::unique_ptr<Evaluator> MakeEvaluator(double scale_m) const override;

 private:
  fitting::VmfPosePrior prior_;
  std::vector<Eigen::Vector3d> scaled_means_;  // kappa mu, cluster-major.
  std::vector<double> cluster_constants_;
};

// The Gaussian offsets are divided by s(E), the ES's scale (CorrectionScale::Of), rather than by
// the corrected skeleton's: the individual's scale is what the bias normalisation uses too, and
// with it fixed for the frame E_r is a sum over bones, so a moving joint changes only its own
// bones' terms.
class GaussianCorrectionPrior final : public CorrectionPrior {
 public:
  explicit GaussianCorrectionPrior(fitting::GaussianPairwisePrior prior);
  const fitting::GaussianPairwisePrior& prior() const { return prior_; }
  // The bone Gaussians' precisions and sum of 1/2 log det(2 pi Sigma_b), for the evaluator.
  const Eigen::Matrix3d& precision(int bone) const {
    return precisions_[static_cast<size_t>(bone)];
  }
  double log_normalizer() const { return log_normalizer_; }
  double Energy(const CorrectionSkeleton& corrected, double scale_m) const override;
  std::unique_ptr<Evaluator> MakeEvaluator(double scale_m) const override;

 private:
  fitting::GaussianPairwisePrior prior_;
  std::array<Eigen::Matrix3d, fitting::kNumBones> precisions_;
  double log_normalizer_ = 0.0;
};

}  // namespace posebench::methods::internal
