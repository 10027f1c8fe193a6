// Fitting the body model's pose θ to dense correspondences (MSIG paper §4): the energy of Eq. 22
// (robust data term with soft visibility, Eq. 17–19; Gaussian pose prior, Eq. 20; leg
// intersection penalty, Eq. 21), minimised with L-BFGS from the initialisation of §4.4.1, then
// optionally refined by articulated ICP against the frame's depth points (§4.4.2). Single
// threaded and deterministic: the same inputs give the same θ bit for bit.
//
//   const bodymodels::BodyModel model = bodymodels::LoadMakeHumanBody();
//   const fitting::FitBody body(model);  // once per body
//   const fitting::FitResult fit = fitting::FitPose(body, correspondences, prior, {}, points);
//   if (fit.summary.status == fitting::FitStatus::kTooFewCorrespondences) ...
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/body_model.h"
#include "bodymodels/lbs.h"
#include "fitting/correspondence.h"
#include "fitting/fit_body.h"
#include "fitting/pose_prior.h"

namespace posebench::fitting {

// Degrees of freedom of θ: scale, global rotation and translation, 3 per pose rotation (73).
inline constexpr int kPoseDegreesOfFreedom = 1 + 3 + 3 + 3 * bodymodels::kNumPoseRotations;

struct FitOptions {
  // L-BFGS (MSIG §4.4: at most 300 iterations). Tolerances as Ceres' GradientProblemSolver.
  int max_iterations = 300;
  double function_tolerance = 1e-5;  // Stop when |ΔE| / E falls below this.
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  int lbfgs_rank = 40;    // Gradient pairs L-BFGS remembers.
  bool fit_scale = true;  // false: θ's scale stays at its initial value.

  // Data term, Eq. 17: ρ(e) = e² / (e² + η²), Geman–McClure with scale η.
  double geman_mcclure_scale_m = 0.1;
  bool depth_weighting = true;  // w_i = z_i² (Eq. 17); false: w_i = 1. Times the weight.
  // Soft visibility, Eq. 19: V_i = σ_β(-n̂_iᵀ A_i) with A_i the viewing ray of the point; a
  // back-facing vertex pays τ instead of ρ.
  double visibility_sharpness = 20.0;  // β
  double backfacing_cost = 0.5;        // τ, in units of ρ (which lies in [0, 1)).
  // Intersection term, Eq. 21: σ_γ(K_st - d_st) / d_st over all left-right leg sphere pairs.
  double intersection_sharpness_per_m = 100.0;  // γ
  // λ of Eq. 22.
  double data_weight = 1.0;          // λ_vis
  double prior_weight = 0.1;         // λ_prior
  double intersection_weight = 1.0;  // λ_int

  // Fewer usable correspondences than this (finite point in front of the camera, weight > 0)
  // returns kTooFewCorrespondences.
  int min_correspondences = kPoseDegreesOfFreedom;
  // More than this (0: no limit) are subsampled by an even stride, their weights scaled by
  // used / given so that the data term keeps its size relative to the prior.
  int max_correspondences = 500;

  // Articulated ICP (§4.4.2): alternations of closest-visible-vertex correspondences for the
  // depth points and a restarted L-BFGS; 0 or no depth points: none. Depth points are
  // subsampled as correspondences (max_correspondences).
  int icp_iterations = 10;
  double icp_max_distance_m = 0.1;  // Farther pairs are dropped; each pays w ρ(this) instead.

  // Start here instead of InitialPose (e.g. the previous frame's θ).
  std::optional<bodymodels::PoseVector> initial_theta;
};

enum class FitStatus {
  kConverged,              // A tolerance was met.
  kMaxIterations,          // max_iterations reached first (θ is still the best found).
  kTooFewCorrespondences,  // Not fitted: θ is the prior's mean pose (no global alignment).
  kFailed,                 // The solver failed (message says why); θ is the initial pose.
};
std::string_view FitStatusName(FitStatus status);

// The terms of Eq. 22 at one θ, each already multiplied by its λ.
struct FitEnergy {
  double data = 0.0;  // λ_vis E'_vis (Eq. 19)
  double prior = 0.0;
  double intersection = 0.0;
  double total() const { return data + prior + intersection; }
};

struct IcpRound {
  int correspondences = 0;  // Depth points paired with a visible vertex within the distance.
  int iterations = 0;       // L-BFGS iterations of the restart.
  double energy = 0.0;      // E(θ, C(θ)) after the round, C(θ) the closest visible vertices.
  bool accepted = false;    // false: it raised the energy; θ kept from before and ICP stopped.
};

struct FitSummary {
  FitStatus status = FitStatus::kFailed;
  std::string message;
  int correspondences_given = 0;
  int correspondences_used = 0;  // After dropping unusable ones and subsampling.
  double initial_energy = 0.0;   // Eq. 22 at the initial θ, with the given correspondences.
  double final_energy = 0.0;     // Eq. 22 at the returned θ, with the last correspondences used
                                 // (ICP's E(θ, C(θ)) when an ICP round was taken).
  FitEnergy final_terms;
  int iterations = 0;               // L-BFGS iterations of the correspondence fit.
  double icp_initial_energy = 0.0;  // E(θ, C(θ)) of the correspondence fit's θ, before ICP.
  std::vector<IcpRound> icp_rounds;
  double elapsed_s = 0.0;
};

struct FitResult {
  bodymodels::PoseVector theta = bodymodels::RestPose();
  std::array<Eigen::Vector3d, bodymodels::kNumJoints> joints_m;  // Posed, camera frame.
  FitSummary summary;
};

// Fits θ to the correspondences (camera frame); depth_points_m are the frame's foreground points
// (camera frame) for ICP. Throws a bad-input Error for a vertex index outside the body or bad
// options; too few correspondences is a status, not an error.
FitResult FitPose(const FitBody& body, std::span<const Correspondence> correspondences,
                  const GaussianPosePrior& prior, const FitOptions& options,
                  std::span<const Eigen::Vector3d> depth_points_m = {});
// The same, preparing the body on every call (FitBody: normals and spheres, O(vertices)).
FitResult FitPose(const bodymodels::BodyModel& body,
                  std::span<const Correspondence> correspondences, const GaussianPosePrior& prior,
                  const FitOptions& options, std::span<const Eigen::Vector3d> depth_points_m = {});

}  // namespace posebench::fitting
