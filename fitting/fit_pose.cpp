#include "fitting/fit_pose.h"

#include <cmath>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include "core/error.h"
#include "core/timing.h"
#include "fitting/initial_pose.h"
#include "fitting/internal/closest_points.h"
#include "fitting/internal/pose_energy.h"
#include "fitting/internal/pose_manifold.h"

namespace posebench::fitting {
namespace {

using internal::PoseEnergy;

class EnergyFunction final : public ceres::FirstOrderFunction {
 public:
  // `scale` divides the energy: the solver sees E / E(θ_start), whose first steepest-descent
  // step (Ceres tries a unit step) is of a sensible size; the minimiser is the same.
  EnergyFunction(const PoseEnergy& energy, double scale) : energy_(&energy), scale_(scale) {}
  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    *cost = energy_->Evaluate(parameters, gradient) / scale_;
    if (gradient != nullptr)
      for (int i = 0; i < bodymodels::kNumPoseParameters; ++i) gradient[i] /= scale_;
    return std::isfinite(*cost);
  }
  int NumParameters() const override { return bodymodels::kNumPoseParameters; }

 private:
  const PoseEnergy* energy_;
  double scale_;
};

struct Minimisation {
  FitStatus status = FitStatus::kFailed;
  std::string message;
  int iterations = 0;
};

// L-BFGS on the pose manifold from θ (updated in place when the solver did not fail).
Minimisation Minimise(const PoseEnergy& energy, const FitOptions& options,
                      bodymodels::PoseVector& theta) {
  const double start = energy.Evaluate(theta.data(), nullptr);
  const double scale = std::isfinite(start) && start > 0.0 ? start : 1.0;
  ceres::GradientProblem problem(new EnergyFunction(energy, scale),
                                 new internal::PoseManifold(options.fit_scale));
  ceres::GradientProblemSolver::Options solver;
  solver.line_search_direction_type = ceres::LBFGS;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.max_lbfgs_rank = options.lbfgs_rank;
  solver.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  bodymodels::PoseVector x = theta;
  ceres::Solve(solver, problem, x.data(), &summary);
  Minimisation out;
  out.iterations = summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
  out.message = summary.message;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      out.status = FitStatus::kConverged;
      break;
    case ceres::NO_CONVERGENCE:
      out.status = FitStatus::kMaxIterations;
      break;
    default:
      out.status = FitStatus::kFailed;
      break;
  }
  if (out.status != FitStatus::kFailed && x.allFinite()) {
    theta = x;
  } else {
    out.status = FitStatus::kFailed;
  }
  return out;
}

void CheckOptions(const FitOptions& o) {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  auto fail = [](std::string_view key, std::string_view what) {
    throw core::Error::BadInput(core::StrCat("FitOptions: ", key), what);
  };
  if (o.max_iterations < 1) fail("max_iterations", "must be at least 1");
  if (!positive(o.geman_mcclure_scale_m)) fail("geman_mcclure_scale_m", "must be positive");
  if (!non_negative(o.visibility_sharpness)) fail("visibility_sharpness", "must be >= 0");
  if (!non_negative(o.backfacing_cost)) fail("backfacing_cost", "must be >= 0");
  if (!non_negative(o.intersection_sharpness_per_m))
    fail("intersection_sharpness_per_m", "must be >= 0");
  if (!non_negative(o.data_weight)) fail("data_weight", "must be >= 0");
  if (!non_negative(o.prior_weight)) fail("prior_weight", "must be >= 0");
  if (!non_negative(o.intersection_weight)) fail("intersection_weight", "must be >= 0");
  if (o.max_correspondences < 0) fail("max_correspondences", "must be >= 0");
  if (o.icp_iterations < 0) fail("icp_iterations", "must be >= 0");
  if (!positive(o.icp_max_distance_m)) fail("icp_max_distance_m", "must be positive");
  if (o.initial_theta && !o.initial_theta->allFinite()) fail("initial_theta", "must be finite");
}

}  // namespace

std::string_view FitStatusName(FitStatus status) {
  switch (status) {
    case FitStatus::kConverged:
      return "converged";
    case FitStatus::kMaxIterations:
      return "max_iterations";
    case FitStatus::kTooFewCorrespondences:
      return "too_few_correspondences";
    case FitStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

FitResult FitPose(const FitBody& body, std::span<const Correspondence> correspondences,
                  const GaussianPosePrior& prior, const FitOptions& options,
                  std::span<const Eigen::Vector3d> depth_points_m) {
  const auto start = core::SteadyClock::now();
  CheckOptions(options);
  FitResult result;
  FitSummary& summary = result.summary;
  summary.correspondences_given = static_cast<int>(correspondences.size());
  int usable = 0;  // Before subsampling: what the threshold is about.
  std::vector<internal::DataPoint> points =
      internal::MakeDataPoints(correspondences, body.num_vertices(), options, &usable);
  const bodymodels::Rig& rig = body.body().rig;
  if (usable < std::max(options.min_correspondences, 1)) {
    result.theta = prior.MeanPose();
    result.joints_m = bodymodels::PoseJoints(rig, result.theta);
    summary.status = FitStatus::kTooFewCorrespondences;
    summary.message = core::StrCat(usable, " usable correspondences, at least ",
                                   std::max(options.min_correspondences, 1), " needed");
    summary.elapsed_s = core::SecondsSince(start);
    return result;
  }
  summary.correspondences_used = static_cast<int>(points.size());

  PoseEnergy energy(body, prior, options);
  energy.SetDataPoints(std::move(points));
  bodymodels::PoseVector theta;
  if (options.initial_theta) {
    theta = *options.initial_theta;
    summary.initial_energy = energy.Evaluate(theta.data(), nullptr);
  } else {
    // The limb-aligned start, unless the paper's global alignment alone has the lower energy
    // (a limb turned by wrong correspondences).
    InitialPoseOptions init{.fit_scale = options.fit_scale};
    theta = InitialPose(body.body(), correspondences, prior, init);
    summary.initial_energy = energy.Evaluate(theta.data(), nullptr);
    init.align_limbs = false;
    const bodymodels::PoseVector global = InitialPose(body.body(), correspondences, prior, init);
    const double global_energy = energy.Evaluate(global.data(), nullptr);
    if (global_energy < summary.initial_energy) {
      theta = global;
      summary.initial_energy = global_energy;
    }
  }
  const Minimisation fit = Minimise(energy, options, theta);
  summary.status = fit.status;
  summary.message = fit.message;
  summary.iterations = fit.iterations;
  summary.final_energy = energy.Evaluate(theta.data(), nullptr, &summary.final_terms);

  // Articulated ICP (§4.4.2): C(θ) = closest visible vertices, then θ = argmin E(θ, C) from the
  // current θ; a round whose E(θ', C(θ')) exceeds E(θ, C(θ)) is not taken and ends ICP.
  if (options.icp_iterations > 0 && !depth_points_m.empty() && fit.status != FitStatus::kFailed) {
    internal::ClosestPoints closest =
        internal::ClosestVisibleVertices(body, theta, depth_points_m, options);
    PoseEnergy icp(body, prior, options);
    icp.SetDataPoints(std::move(closest.points), closest.dropped_energy);
    FitEnergy icp_terms;
    double current = icp.Evaluate(theta.data(), nullptr, &icp_terms);
    summary.icp_initial_energy = current;
    for (int round = 0; round < options.icp_iterations; ++round) {
      IcpRound r;
      r.correspondences = static_cast<int>(icp.data_points().size());
      if (r.correspondences == 0) break;
      bodymodels::PoseVector candidate = theta;
      const Minimisation step = Minimise(icp, options, candidate);
      r.iterations = step.iterations;
      internal::ClosestPoints next =
          internal::ClosestVisibleVertices(body, candidate, depth_points_m, options);
      PoseEnergy next_energy(body, prior, options);
      next_energy.SetDataPoints(std::move(next.points), next.dropped_energy);
      FitEnergy next_terms;
      r.energy = next_energy.Evaluate(candidate.data(), nullptr, &next_terms);
      r.accepted = step.status != FitStatus::kFailed && r.energy <= current;
      summary.icp_rounds.push_back(r);
      if (!r.accepted) break;
      theta = candidate;
      current = r.energy;
      icp_terms = next_terms;
      icp.SetDataPoints(next_energy.data_points(), next.dropped_energy);
    }
    if (!summary.icp_rounds.empty() && summary.icp_rounds.front().accepted) {
      summary.final_energy = current;
      summary.final_terms = icp_terms;
    }
  }
  result.theta = theta;
  result.joints_m = bodymodels::PoseJoints(rig, theta);
  summary.elapsed_s = core::SecondsSince(start);
  return result;
}

FitResult FitPose(const bodymodels::BodyModel& body,
                  std::span<const Correspondence> correspondences, const GaussianPosePrior& prior,
                  const FitOptions& options, std::span<const Eigen::Vector3d> depth_points_m) {
  const FitBody prepared(body);
  return FitPose(prepared, correspondences, prior, options, depth_points_m);
}

}  // namespace posebench::fitting
