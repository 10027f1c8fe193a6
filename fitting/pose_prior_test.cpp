#include "fitting/pose_prior.h"

#include <Eigen/Geometry>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "core/temp_dir.h"

namespace posebench::fitting {
namespace {

using bodymodels::PoseVector;

// Poses with every pose rotation a random rotation of up to `angle` rad about a random axis,
// around a fixed bend of the left elbow.
std::vector<PoseVector> RandomPoses(int n, double angle, uint64_t seed) {
  std::vector<PoseVector> poses;
  for (int i = 0; i < n; ++i) {
    core::Rng rng = core::Rng::ForItem(seed, core::RngStream::kTest, static_cast<uint64_t>(i));
    PoseVector theta = bodymodels::RestPose();
    for (int r = 0; r < bodymodels::kNumPoseRotations; ++r) {
      const Eigen::Vector3d axis =
          Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
      Eigen::Quaterniond q(Eigen::AngleAxisd(rng.Uniform(0.0, angle), axis));
      if (r == bodymodels::Index(bodymodels::Joint::kElbowLeft))
        q = q * Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
      bodymodels::SetJointRotation(theta, r, q);
    }
    poses.push_back(theta);
  }
  return poses;
}

TEST(GaussianPosePrior, RotationVectorsIgnoreTheQuaternionsSignAndScale) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 3).normalized()));
  const double a[4] = {q.w(), q.x(), q.y(), q.z()};
  const double b[4] = {-2 * q.w(), -2 * q.x(), -2 * q.y(), -2 * q.z()};
  double va[3], vb[3];
  QuaternionToRotationVector(a, va);
  QuaternionToRotationVector(b, vb);
  const Eigen::Vector3d expected = 0.8 * Eigen::Vector3d(1, 2, 3).normalized();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(va[i], expected[i], 1e-12);
    EXPECT_NEAR(vb[i], expected[i], 1e-12);
  }
}

TEST(GaussianPosePrior, TheMeanPoseHasZeroEnergyAndTheMeanAsFeatures) {
  const GaussianPosePrior prior = GaussianPosePrior::Learn(RandomPoses(200, 0.4, 1));
  const PoseVector mean_pose = prior.MeanPose();
  PriorVector features;
  prior.PoseFeatures(mean_pose.data(), features.data());
  EXPECT_LT((features - prior.mean()).norm(), 1e-9);
  EXPECT_LT(prior.Energy(mean_pose.data()), 1e-12);
  // The elbow's mean bend is learned (about 1 rad about x).
  EXPECT_NEAR(prior.mean()[3 * bodymodels::Index(bodymodels::Joint::kElbowLeft)], 1.0, 0.1);
  EXPECT_GT(prior.Energy(RandomPoses(1, 0.4, 2)[0].data()), 1.0);
  // The global similarity is not part of the prior.
  PoseVector moved = mean_pose;
  moved[bodymodels::kScaleParameter] = 1.4;
  moved.segment<3>(bodymodels::kTranslationParameter) = Eigen::Vector3d(1, 2, 3);
  EXPECT_LT(prior.Energy(moved.data()), 1e-12);
}

TEST(GaussianPosePrior, FastGradientMatchesJetsAndCentralDifferences) {
  const GaussianPosePrior prior = GaussianPosePrior::Learn(RandomPoses(50, 0.5, 3));
  const PoseVector theta = RandomPoses(1, 0.5, 4)[0];
  PoseVector gradient = PoseVector::Zero();
  const double energy = prior.EnergyAndGradient(theta.data(), 1.0, gradient.data());
  using Jet = ceres::Jet<double, bodymodels::kNumPoseParameters>;
  std::array<Jet, bodymodels::kNumPoseParameters> x;
  for (int i = 0; i < bodymodels::kNumPoseParameters; ++i)
    x[static_cast<size_t>(i)] = Jet(theta[i], i);
  const Jet jet = prior.Energy(x.data());
  EXPECT_NEAR(jet.a, energy, 1e-9 * energy);
  const double h = 1e-6;
  for (int i = 0; i < bodymodels::kNumPoseParameters; ++i) {
    EXPECT_NEAR(gradient[i], jet.v[i], 1e-8 * std::max(1.0, std::abs(jet.v[i]))) << i;
    PoseVector plus = theta, minus = theta;
    plus[i] += h;
    minus[i] -= h;
    const double fd = (prior.Energy(plus.data()) - prior.Energy(minus.data())) / (2 * h);
    EXPECT_NEAR(gradient[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << i;
  }
}

TEST(GaussianPosePrior, JsonRoundTripIsExact) {
  const GaussianPosePrior prior = GaussianPosePrior::Learn(RandomPoses(30, 0.3, 5));
  const core::ScopedTempDir dir("fitting-prior");
  prior.Save(dir / "prior.json");
  const GaussianPosePrior loaded = GaussianPosePrior::Load(dir / "prior.json");
  EXPECT_EQ(loaded.mean(), prior.mean());
  EXPECT_EQ(loaded.covariance(), prior.covariance());
  EXPECT_EQ(loaded.precision(), prior.precision());
  EXPECT_EQ(loaded.ToJson().dump(), prior.ToJson().dump());
}

// The message of the bad-input Error that FromJson throws for `json`, or "" when none.
std::string FromJsonError(const core::Json& json) {
  try {
    GaussianPosePrior::FromJson(json, "prior.json");
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    return e.what();
  }
  return "";
}

TEST(GaussianPosePrior, BadJsonIsABadInputErrorNamingTheKey) {
  const core::Json good = GaussianPosePrior::Isotropic(0.5).ToJson();
  EXPECT_EQ(FromJsonError(good), "");
  EXPECT_NE(FromJsonError(core::Json::array()).find("prior.json"), std::string::npos);
  core::Json j = good;
  j["format"] = "something else";
  EXPECT_NE(FromJsonError(j).find("prior.json: format"), std::string::npos);
  j = good;
  j["version"] = 2;
  EXPECT_NE(FromJsonError(j).find("prior.json: version"), std::string::npos);
  j = good;
  j.erase("mean");
  EXPECT_NE(FromJsonError(j).find("prior.json: mean: missing"), std::string::npos);
  j = good;
  j["mean"].erase(0);
  EXPECT_NE(FromJsonError(j).find("prior.json: mean"), std::string::npos);
  j = good;
  j["mean"][7] = "x";
  EXPECT_NE(FromJsonError(j).find("prior.json: mean[7]"), std::string::npos);
  j = good;
  j["rotations"][3] = "Elbow";
  EXPECT_NE(FromJsonError(j).find("prior.json: rotations[3]"), std::string::npos);
  j = good;
  j["covariance"][2][5] = 0.1;
  EXPECT_NE(FromJsonError(j).find("prior.json: covariance[5][2]"), std::string::npos);
  j = good;
  j["covariance"][4][4] = -1.0;
  EXPECT_NE(FromJsonError(j).find("prior.json: covariance: is not positive definite"),
            std::string::npos);
  j = good;
  j["covariance"][4] = core::Json::array();
  EXPECT_NE(FromJsonError(j).find("prior.json: covariance[4]"), std::string::npos);
}

TEST(GaussianPosePrior, LearnRejectsBadPoses) {
  EXPECT_THROW(GaussianPosePrior::Learn(std::span<const PoseVector>()), core::Error);
  std::vector<std::vector<double>> thetas(2, std::vector<double>(96, 0.0));
  for (auto& t : thetas) {
    const PoseVector rest = bodymodels::RestPose();
    t.assign(rest.data(), rest.data() + rest.size());
  }
  thetas[1].resize(50);
  try {
    GaussianPosePrior::Learn(thetas);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("thetas[1]"), std::string::npos);
  }
  thetas[1].assign(88, 0.0);  // The older layout, but every quaternion zero.
  EXPECT_THROW(GaussianPosePrior::Learn(thetas), core::Error);
  thetas[1].assign(thetas[0].begin(), thetas[0].begin() + 88);
  EXPECT_NO_THROW(GaussianPosePrior::Learn(thetas));
}

}  // namespace
}  // namespace posebench::fitting
