// The pose priors E_r of the correction methods behind methods::CorrectionPrior: the von
// Mises-Fisher mixture of "Regularity Guaranteed Human Pose Correction" (Eq. 12-13) with an
// incremental evaluator over the bones touching the moving joint, and the Gaussian pairwise prior
// of its GDPM baseline at the ES's scale.
#pragma once

#include <memory>

#include "fitting/gaussian_pairwise_prior.h"
#include "fitting/vmf_prior.h"
#include "methods/pose_correction.h"

namespace posebench::methods::internal {

class VmfCorrectionPrior final : public CorrectionPrior {
 public:
  explicit VmfCorrectionPrior(fitting::VmfPosePrior prior) : prior_(std::move(prior)) {}
  const fitting::VmfPosePrior& prior() const { return prior_; }
  double Energy(const CorrectionSkeleton& corrected,
                const CorrectionSkeleton& estimate) const override;
  std::unique_ptr<Evaluator> MakeEvaluator(const CorrectionSkeleton& estimate) const override;

 private:
  fitting::VmfPosePrior prior_;
};

// The Gaussian offsets are divided by s(E), the ES's scale, rather than by the corrected
// skeleton's: the individual's scale is what the bias normalisation uses too, and E_r then does
// not change with the scale of C.
class GaussianCorrectionPrior final : public CorrectionPrior {
 public:
  explicit GaussianCorrectionPrior(fitting::GaussianPairwisePrior prior)
      : prior_(std::move(prior)) {}
  const fitting::GaussianPairwisePrior& prior() const { return prior_; }
  double Energy(const CorrectionSkeleton& corrected,
                const CorrectionSkeleton& estimate) const override;
  std::unique_ptr<Evaluator> MakeEvaluator(const CorrectionSkeleton& estimate) const override;

 private:
  fitting::GaussianPairwisePrior prior_;
};

}  // namespace posebench::methods::internal
