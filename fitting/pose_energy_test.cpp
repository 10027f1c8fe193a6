#include "fitting/internal/pose_energy.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/rng.h"
#include "fitting/internal/pose_manifold.h"
#include "fitting/internal/synthetic_frame.h"

namespace posebench::fitting::internal {
namespace {

using bodymodels::kNumPoseParameters;
using bodymodels::PoseVector;

const FitBody& Body() {
  return internal::TestCapsuleBody();
}

// A pose near θ (every parameter moved by up to ±amplitude) with the legs crossed, so that the
// intersection term is active.
PoseVector PerturbedPose(const PoseVector& theta, double amplitude, uint64_t item) {
  core::Rng rng = core::Rng::ForItem(3, core::RngStream::kTest, item);
  PoseVector out = theta;
  for (int i = 0; i < kNumPoseParameters; ++i) out[i] += rng.Uniform(-amplitude, amplitude);
  const Eigen::Quaterniond inward(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()));
  bodymodels::SetJointRotation(out, bodymodels::Index(bodymodels::Joint::kHipLeft), inward);
  bodymodels::SetJointRotation(out, bodymodels::Index(bodymodels::Joint::kHipRight),
                               inward.inverse());
  return out;
}

TEST(PoseEnergy, GradientMatchesCentralDifferencesForEveryTerm) {
  const FitBody& body = Body();
  const SyntheticFrame frame = MakeSyntheticFrame(body, 1000, 300, 0.3, 1);
  const GaussianPosePrior prior = ProceduralPosePrior(body, 100);
  FitOptions options;
  options.max_correspondences = 0;
  PoseEnergy energy(body, prior, options);
  energy.SetDataPoints(MakeDataPoints(frame.correspondences, body.num_vertices(), options));
  const PoseVector theta = PerturbedPose(frame.theta, 0.05, 0);
  FitEnergy terms;
  PoseVector gradient;
  const double value = energy.Evaluate(theta.data(), gradient.data(), &terms);
  EXPECT_GT(terms.data, 0.0);
  EXPECT_GT(terms.prior, 0.0);
  EXPECT_GT(terms.intersection, 1e-3) << "the crossed legs should touch";
  EXPECT_NEAR(value, terms.total(), 1e-12 * value);
  EXPECT_NEAR(energy.Evaluate(theta.data(), nullptr), value, 1e-9 * value);
  const double h = 1e-6;
  for (int i = 0; i < kNumPoseParameters; ++i) {
    PoseVector plus = theta, minus = theta;
    plus[i] += h;
    minus[i] -= h;
    const double fd =
        (energy.Evaluate(plus.data(), nullptr) - energy.Evaluate(minus.data(), nullptr)) / (2 * h);
    EXPECT_NEAR(gradient[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "θ[" << i << "]";
  }
}

TEST(PoseEnergy, ExactCorrespondencesAtTheTruePoseHaveNoDistanceCost) {
  const FitBody& body = Body();
  const SyntheticFrame frame = MakeSyntheticFrame(body, 1001, 500, 0.0, 1);
  FitOptions options;
  options.backfacing_cost = 0.0;  // Only ρ remains, and it is 0 at the true pose.
  options.prior_weight = 0.0;
  options.intersection_weight = 0.0;
  PoseEnergy energy(body, GaussianPosePrior::Isotropic(1.0), options);
  energy.SetDataPoints(MakeDataPoints(frame.correspondences, body.num_vertices(), options));
  EXPECT_LT(energy.Evaluate(frame.theta.data(), nullptr), 1e-9);
  PoseVector moved = frame.theta;
  moved[bodymodels::kTranslationParameter] += 0.02;
  EXPECT_GT(energy.Evaluate(moved.data(), nullptr), 1.0);
}

TEST(PoseEnergy, SubsamplingKeepsTheDataTermsSize) {
  const FitBody& body = Body();
  const SyntheticFrame frame = MakeSyntheticFrame(body, 1002, 2000, 0.0, 1);
  FitOptions all, some;
  all.max_correspondences = 0;
  some.max_correspondences = 500;
  double total_all = 0.0, total_some = 0.0;
  for (const auto& p : MakeDataPoints(frame.correspondences, body.num_vertices(), all))
    total_all += p.weight;
  const auto subsampled = MakeDataPoints(frame.correspondences, body.num_vertices(), some);
  EXPECT_EQ(subsampled.size(), 500u);
  for (const auto& p : subsampled) total_some += p.weight;
  EXPECT_NEAR(total_some, total_all, 0.02 * total_all);
}

TEST(PoseManifold, PlusMinusAndJacobiansAgree) {
  for (bool fit_scale : {true, false}) {
    const PoseManifold manifold(fit_scale);
    const int n = manifold.TangentSize();
    EXPECT_EQ(n, fit_scale ? 73 : 72);
    const PoseVector x = PerturbedPose(bodymodels::RestPose(), 0.2, 1);
    PoseVector xn = x;  // Unit quaternions, as the solver keeps them.
    for (int q = 0; q < 23; ++q) {
      const int o = q == 0 ? 1 : bodymodels::JointRotationParameter(q - 1);
      xn.segment<4>(o).normalize();
    }
    core::Rng rng = core::Rng::ForItem(4, core::RngStream::kTest, 0);
    Eigen::VectorXd delta(n);
    for (int i = 0; i < n; ++i) delta[i] = rng.Uniform(-0.1, 0.1);
    PoseVector y;
    ASSERT_TRUE(manifold.Plus(xn.data(), delta.data(), y.data()));
    Eigen::VectorXd back(n);
    ASSERT_TRUE(manifold.Minus(y.data(), xn.data(), back.data()));
    EXPECT_LT((back - delta).norm(), 1e-9);
    for (int q = 0; q < 23; ++q) {
      const int o = q == 0 ? 1 : bodymodels::JointRotationParameter(q - 1);
      EXPECT_NEAR(y.segment<4>(o).norm(), 1.0, 1e-12);
    }
    Eigen::Matrix<double, kNumPoseParameters, Eigen::Dynamic, Eigen::RowMajor> jacobian(
        kNumPoseParameters, n);
    ASSERT_TRUE(manifold.PlusJacobian(xn.data(), jacobian.data()));
    const double h = 1e-7;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
      d[i] = h;
      PoseVector plus, minus;
      manifold.Plus(xn.data(), d.data(), plus.data());
      d[i] = -h;
      manifold.Plus(xn.data(), d.data(), minus.data());
      EXPECT_LT(((plus - minus) / (2 * h) - jacobian.col(i)).norm(), 1e-6) << i;
    }
  }
}

}  // namespace
}  // namespace posebench::fitting::internal
