// Pose from correspondences (MSIG paper §4, §5.1.2): a correspondence forest (`vitruvian_parts` or
// `msig_corr`, methods/correspondence_forest.h) predicts each foreground pixel's body vertex with a
// confidence, and the body model is fitted to them (fitting/fit_pose.h: Eq. 22 by L-BFGS, then
// articulated ICP, `icp_iterations` 0 being the correspondences-only fit after Taylor et al.
// 2012). Methods `vitruvian_parts_fit` and `msig_corr_fit`, task human_joints (the fitted body's
// 20 joints). Training grows the forest as its correspondence method does, learns the Gaussian
// pose prior (Eq. 20) from the training frames' poses and the mean skeleton a frame falls back to
// when it cannot be fitted (too few correspondences): the training set's mean joint offsets
// placed at the foreground centroid, as shotton_parts fills joints it does not find.
//
// Model file: the forest model file of the correspondence method, its metadata
// {"format": "posebench.<method>", "version": 1, "forest": <the correspondence method's metadata>,
//  "prior": <fitting::GaussianPosePrior JSON>, "fallback_offsets_m": 20 x [x, y, z],
//  "fit": {icp_iterations, fit_max_iterations, prior_weight, max_correspondences,
//  min_correspondences}}.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/body_model.h"
#include "fitting/fit_pose.h"
#include "methods/correspondence_forest.h"
#include "methods/method.h"

namespace posebench::methods {

inline constexpr int kCorrespondenceFitModelVersion = 1;

// The fit parameters of the methods (flat keys beside the forest's).
struct CorrespondenceFitOptions {
  int icp_iterations = 10;        // Articulated ICP alternations; 0: none.
  int fit_max_iterations = 300;   // L-BFGS iterations (MSIG §4.4).
  double prior_weight = 0.1;      // λ_prior of Eq. 22.
  int max_correspondences = 500;  // Per frame, subsampled evenly beyond (fitting::FitOptions).
  // Fewer in a frame: not fitted, the fallback skeleton instead (at least the pose's 73 degrees
  // of freedom).
  int min_correspondences = 73;
};

// "vitruvian_parts_fit" or "msig_corr_fit".
std::unique_ptr<Method> MakeCorrespondenceFitMethod(CorrespondenceObjective objective);

// A loaded model of one of the methods, fitting frames one at a time (what Predict does per
// frame; also for pictures and tools). Copies share the loaded state; Fit is thread-safe.
class CorrespondenceFitter {
 public:
  // A bad-input Error naming the file for another method's model or a damaged one.
  static CorrespondenceFitter Load(const std::filesystem::path& path,
                                   CorrespondenceObjective objective);

  struct FrameFit {
    std::vector<PixelCorrespondence> correspondences;  // The forest's, per foreground pixel.
    fitting::FitResult fit;                            // fit.theta: the fitted pose.
    bool fitted = false;                       // The fit converged or ran out of iterations.
    bool has_joints = false;                   // false: no foreground (nothing predicted).
    std::array<Eigen::Vector3d, 20> joints_m;  // The fitted joints, or the fallback skeleton.
  };
  // Fits one frame read with at least depth and mask.
  FrameFit Fit(const scenes::HumanFrame& frame) const;
  // The body fitted (its rest mesh and rig; the vertices the forest predicts index it).
  const bodymodels::BodyModel& body() const;

 private:
  struct State;
  explicit CorrespondenceFitter(std::shared_ptr<const State> state);
  std::shared_ptr<const State> state_;
};

}  // namespace posebench::methods
