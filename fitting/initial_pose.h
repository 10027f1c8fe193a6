// The starting pose of the MSIG paper's §4.4.1: the prior's mean pose, scaled to the size of the
// observed points and rigidly aligned to them by the Kabsch algorithm over the correspondences.
#pragma once

#include <span>

#include "bodymodels/body_model.h"
#include "bodymodels/lbs.h"
#include "fitting/correspondence.h"
#include "fitting/pose_prior.h"

namespace posebench::fitting {

struct InitialPoseOptions {
  // Kabsch is repeated this many times with Geman–McClure weights of the previous alignment's
  // residuals (scale robust_scale_m), so that wrong correspondences pull less.
  int reweighting_rounds = 4;
  double robust_scale_m = 0.2;
  bool fit_scale = true;  // false: scale 1.
  // Beyond the paper: then turn each limb (parents first) about its joint by the Kabsch rotation
  // of the correspondences on it (vertices whose largest skinning weight is that limb), when it
  // has at least min_limb_correspondences. Far fewer L-BFGS iterations and far fewer local
  // minima when the pose is far from the prior's mean.
  bool align_limbs = true;
  int min_limb_correspondences = 8;
  // Scale, global alignment and limb alignment are repeated this many times, each from the
  // previous pass's limbs (1: once, from the mean pose).
  int limb_passes = 3;
};

// θ = prior.MeanPose() with scale s = median |y_i - med(y)| / median |x_i - med(x)| (x the mean
// pose's corresponded vertices, y the points, med the coordinate-wise median: robust to wrong
// correspondences) clamped to [0.5, 2], then the rotation and translation that best map s x_i
// onto y_i (weighted Kabsch), then the limbs (align_limbs). Correspondences with weight <= 0 or a
// non-finite point are ignored; fewer than 3 usable ones give the mean pose. Throws a bad-input
// Error for a vertex index outside the body.
bodymodels::PoseVector InitialPose(const bodymodels::BodyModel& body,
                                   std::span<const Correspondence> correspondences,
                                   const GaussianPosePrior& prior,
                                   const InitialPoseOptions& options = {});

}  // namespace posebench::fitting
