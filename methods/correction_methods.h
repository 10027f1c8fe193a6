// The pose-correction methods of "Regularity Guaranteed Human Pose Correction" (§5.2) on the
// framework of pose_correction.h, each reading input `estimates` (an upstream estimator's joint
// predictions, of the training set when training and of the predicted set when predicting):
//   rfr_correction   the random forest regression of Shen et al. alone (E_m, lambda = 0);
//   vmf_correction   E_m + lambda E_r with the von Mises-Fisher prior (fitting/vmf_prior.h);
//   gdpm_correction  E_m + lambda E_r with the Gaussian pairwise prior (GDPM).
// Model file: the bias forest (forest/model_file.h) whose metadata holds
// {"format": "posebench.<method>", "version": 2, "params": ..., "prior": ... or null,
//  "scale_range_m": [min, max] of the training individuals' s(G) (CorrectionScale), "train_pairs"}.
#pragma once

#include <memory>

#include "methods/method.h"

namespace posebench::methods {

inline constexpr int kPoseCorrectionModelVersion = 2;

enum class CorrectionPriorKind { kNone, kVmf, kGaussian };

std::unique_ptr<Method> MakePoseCorrectionMethod(CorrectionPriorKind prior);

}  // namespace posebench::methods
