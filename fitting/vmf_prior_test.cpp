#include "fitting/vmf_prior.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "fitting/internal/test_skeletons.h"

namespace posebench::fitting {
namespace {

using internal::BadInputMessage;
using ::testing::HasSubstr;

// Wood's algorithm ("Simulation of the von Mises Fisher distribution") on S², where the cosine to
// the mean has the closed-form inverse CDF w = 1 + log(u + (1 - u) e^-2κ) / κ.
Eigen::Vector3d SampleVmf(const Eigen::Vector3d& mean, double kappa, core::Rng& rng) {
  const double u = rng.Uniform();
  const double w = 1.0 + std::log(u + (1.0 - u) * std::exp(-2.0 * kappa)) / kappa;
  const Eigen::Vector3d e1 = mean.unitOrthogonal();
  const Eigen::Vector3d e2 = mean.cross(e1);
  const double phi = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  return w * mean +
         std::sqrt(std::max(0.0, 1.0 - w * w)) * (std::cos(phi) * e1 + std::sin(phi) * e2);
}

// Skeletons whose bone b has a direction drawn from vMF(means[b], kappas[b]), rest lengths.
std::vector<JointPositions> VmfSkeletons(int n, const BoneDirections& means,
                                         const BoneConcentrations& kappas, uint64_t seed) {
  const auto rest = internal::TestBoneOffsets(false);
  std::vector<JointPositions> skeletons;
  for (int i = 0; i < n; ++i) {
    core::Rng rng = core::Rng::ForItem(seed, core::RngStream::kTest, static_cast<uint64_t>(i));
    auto offsets = rest;
    for (int b = 0; b < kNumBones; ++b) {
      const auto j = static_cast<size_t>(BoneChild(b));
      offsets[j] = rest[j].norm() * SampleVmf(means.row(b).transpose(), kappas[b], rng);
    }
    skeletons.push_back(internal::SkeletonFromOffsets(offsets, Eigen::Vector3d(0, 0, 3)));
  }
  return skeletons;
}

// Half the skeletons with the arms down, half raised, interleaved; bones jittered by up to 0.3 rad.
std::vector<JointPositions> TwoPoseFamilies(int n, uint64_t seed) {
  return internal::RandomTestSkeletons(n, seed, 0.3, 2);
}

VmfPriorOptions Clusters(int k) {
  VmfPriorOptions options;
  options.clusters = k;
  return options;
}

TEST(VmfLogNormalizer, MatchesTheClosedFormAndIntegratesToOne) {
  for (const double kappa : {0.5, 1.0, 5.0, 20.0}) {
    EXPECT_NEAR(VmfLogNormalizer(kappa),
                std::log(kappa / (4.0 * std::numbers::pi * std::sinh(kappa))), 1e-12);
    // ∫_S² C_3 e^{κ <μ, x>} dx = 2π ∫_{-1}^{1} C_3 e^{κ w} dw, by the midpoint rule.
    const int steps = 20000;
    double integral = 0.0;
    for (int i = 0; i < steps; ++i) {
      const double w = -1.0 + (i + 0.5) * 2.0 / steps;
      integral += std::exp(VmfLogNormalizer(kappa) + kappa * w) * 2.0 / steps;
    }
    EXPECT_NEAR(2.0 * std::numbers::pi * integral, 1.0, 1e-6) << kappa;
  }
  EXPECT_NEAR(VmfLogNormalizer(0.0), -std::log(4.0 * std::numbers::pi), 1e-15);
  EXPECT_NEAR(VmfLogNormalizer(1e-12), -std::log(4.0 * std::numbers::pi), 1e-9);
  // Large κ: log κ - log 2π - κ, finite where sinh κ overflows.
  EXPECT_NEAR(VmfLogNormalizer(1e4), std::log(1e4) - std::log(2.0 * std::numbers::pi) - 1e4, 1e-9);
}

TEST(VmfPosePrior, RecoversMeanAndConcentrationOfVmfSamples) {
  BoneDirections means;
  BoneConcentrations kappas;
  core::Rng rng(21);
  for (int b = 0; b < kNumBones; ++b) {
    means.row(b) = Eigen::RowVector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    kappas[b] = b % 2 == 0 ? 20.0 : 200.0;
  }
  constexpr int kSkeletons = 16000;
  const std::vector<JointPositions> skeletons = VmfSkeletons(kSkeletons, means, kappas, 22);
  VmfPriorOptions options;
  options.clusters = 1;
  const VmfPosePrior prior = VmfPosePrior::Learn(skeletons, options);
  ASSERT_EQ(prior.clusters(), 1);
  const VmfPoseCluster& c = prior.cluster(0);
  EXPECT_EQ(c.size, kSkeletons);
  EXPECT_EQ(c.weight, 1.0);
  for (int b = 0; b < kNumBones; ++b) {
    // The sampling error of κ̂ is about 1.6% (κ / sqrt(N)); Eq. 11 itself overestimates κ = 20 by
    // about 2% (A_3(20) = 0.95) and κ = 200 by 0.25%.
    EXPECT_NEAR(c.concentrations[b] / kappas[b], 1.0, kappas[b] < 100.0 ? 0.07 : 0.05) << b;
    // The mean's angular error is about 1 / sqrt(N κ).
    EXPECT_LT(std::acos(std::min(1.0, c.mean_directions.row(b).dot(means.row(b)))),
              4.0 / std::sqrt(kSkeletons * kappas[b]))
        << b;
  }
}

TEST(VmfPosePrior, ClustersSeparateThePoseFamilies) {
  const std::vector<JointPositions> skeletons = TwoPoseFamilies(120, 23);
  VmfPriorOptions options;
  options.clusters = 2;
  const VmfPosePrior prior = VmfPosePrior::Learn(skeletons, options);
  ASSERT_EQ(prior.clusters(), 2);
  for (size_t i = 0; i < skeletons.size(); ++i)
    EXPECT_EQ(prior.training_labels()[i], static_cast<int>(i % 2)) << i;
  EXPECT_EQ(prior.cluster(0).size, 60);
  EXPECT_DOUBLE_EQ(prior.cluster(1).weight, 0.5);
}

TEST(VmfPosePrior, TrainingLikeSkeletonsHaveLowerEnergyThanOnesWithAFlippedBone) {
  const std::vector<JointPositions> skeletons = TwoPoseFamilies(200, 24);
  const VmfPosePrior prior = VmfPosePrior::Learn(skeletons, Clusters(4));
  core::Rng rng(25);
  for (int t = 0; t < 10; ++t) {
    const JointPositions s = internal::RandomTestSkeleton(t % 2 == 0, 0.3, 1.0, rng);
    // The left forearm flipped about the elbow: wrist and hand mirrored through it.
    JointPositions flipped = s;
    const int elbow = bodymodels::Index(bodymodels::Joint::kElbowLeft);
    for (const auto joint : {bodymodels::Joint::kWristLeft, bodymodels::Joint::kHandLeft}) {
      const int j = bodymodels::Index(joint);
      flipped.row(j) = 2.0 * s.row(elbow) - s.row(j);
    }
    EXPECT_LT(prior.Energy(s) + 10.0, prior.Energy(flipped)) << t;
  }
}

TEST(VmfPosePrior, EnergyAgreesWithItsParts) {
  const std::vector<JointPositions> skeletons = TwoPoseFamilies(100, 26);
  const VmfPosePrior prior = VmfPosePrior::Learn(skeletons, Clusters(3));
  core::Rng rng(27);
  const JointPositions s = internal::RandomTestSkeleton(true, 0.5, 1.0, rng);
  const BoneDirections h = SkeletonFeature(s);
  EXPECT_EQ(prior.Energy(s), prior.EnergyOfFeature(h));
  std::vector<double> terms(3);
  prior.ClusterLogTerms(h, terms);
  EXPECT_EQ(VmfPosePrior::EnergyOfClusterTerms(terms), prior.EnergyOfFeature(h));
  double mixture = 0.0;
  for (int k = 0; k < 3; ++k) {
    double term = std::log(prior.cluster(k).weight);
    for (int b = 0; b < kNumBones; ++b) term += prior.BoneLogDensity(k, b, h.row(b).transpose());
    EXPECT_NEAR(term, terms[static_cast<size_t>(k)], 1e-9 * std::abs(term));
    mixture += std::exp(term);
  }
  EXPECT_NEAR(prior.EnergyOfFeature(h), -std::log(mixture), 1e-9);
}

// EnergyOfClusterTerms leaves out exponentials too small to change the sum; the result must be
// the plain shifted sum's to the bit, whichever cluster is largest and however far apart the
// terms are (a few close to the largest, many hundreds below, some between).
TEST(VmfPosePrior, EnergyOfClusterTermsIsThePlainLogSumExpToTheBit) {
  core::Rng rng(31);
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<double> terms(1 + static_cast<size_t>(trial % 24));
    const double spread = std::pow(10.0, rng.Uniform(-1.0, 3.0));
    for (double& t : terms) t = 100.0 - spread * rng.Uniform();
    if (trial % 3 == 0)
      terms[rng.UniformInt(static_cast<uint32_t>(terms.size()))] = 100.0 - spread * 60.0;
    double terms_max = -std::numeric_limits<double>::infinity();
    for (const double t : terms) terms_max = std::max(terms_max, t);
    double sum = 0.0;
    for (const double t : terms) sum += std::exp(t - terms_max);
    const double plain = -(terms_max + std::log(sum));
    ASSERT_EQ(VmfPosePrior::EnergyOfClusterTerms(terms), plain) << "trial " << trial;
  }
}

TEST(VmfPosePrior, SingleSkeletonClustersGetTheConcentrationCap) {
  const std::vector<JointPositions> skeletons = TwoPoseFamilies(3, 28);
  VmfPriorOptions options;
  options.clusters = 3;
  options.max_concentration = 500.0;
  const VmfPosePrior prior = VmfPosePrior::Learn(skeletons, options);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(prior.cluster(k).size, 1);
    for (int b = 0; b < kNumBones; ++b) EXPECT_EQ(prior.cluster(k).concentrations[b], 500.0);
  }
  EXPECT_TRUE(std::isfinite(prior.Energy(skeletons[0])));
}

TEST(VmfPosePrior, JsonRoundTripGivesIdenticalEnergies) {
  const std::vector<JointPositions> skeletons = TwoPoseFamilies(80, 29);
  const VmfPosePrior prior = VmfPosePrior::Learn(skeletons, Clusters(5));
  const core::Json json = prior.ToJson();
  const VmfPosePrior loaded = VmfPosePrior::FromJson(core::Json::parse(json.dump()), "prior.json");
  EXPECT_EQ(loaded.ToJson(), json);
  EXPECT_EQ(loaded.training_labels(), prior.training_labels());
  core::Rng rng(30);
  for (int t = 0; t < 5; ++t) {
    const JointPositions s = internal::RandomTestSkeleton(t % 2 == 0, 1.0, 1.0, rng);
    EXPECT_EQ(loaded.Energy(s), prior.Energy(s));
  }
}

TEST(VmfPosePrior, FromJsonRejectsMalformedModels) {
  const VmfPosePrior prior = VmfPosePrior::Learn(TwoPoseFamilies(20, 31), Clusters(2));
  const core::Json good = prior.ToJson();
  const auto message = [](const core::Json& json) {
    return BadInputMessage([&] { VmfPosePrior::FromJson(json, "model.json"); });
  };
  core::Json j = good;
  j["format"] = "other";
  EXPECT_THAT(message(j), HasSubstr("model.json: format"));
  j = good;
  j.erase("clusters");
  EXPECT_THAT(message(j), HasSubstr("model.json: clusters: missing"));
  j = good;
  j["clusters"][1]["mean_directions"][3] = {1.0, 1.0, 0.0};
  EXPECT_THAT(message(j), HasSubstr("model.json: clusters[1]: mean_directions[3]"));
  j = good;
  j["clusters"][0]["concentrations"][2] = -1.0;
  EXPECT_THAT(message(j), HasSubstr("concentrations[2]: must be non-negative"));
  j = good;
  j["training_labels"][0] = 1 - j["training_labels"][0].get<int>();
  EXPECT_THAT(message(j), HasSubstr("training labels name it"));
  j = good;
  j["bones"][0] = "Hip";
  EXPECT_THAT(message(j), HasSubstr("model.json: bones[0]"));
  EXPECT_THAT(message(core::Json::array()), HasSubstr("model.json: must be a JSON object"));
}

TEST(VmfPosePrior, LearnRejectsBadInput) {
  std::vector<JointPositions> skeletons = TwoPoseFamilies(4, 32);
  EXPECT_THAT(BadInputMessage([&] { VmfPosePrior::Learn({}, {}); }), HasSubstr("no ground-truth"));
  EXPECT_THAT(BadInputMessage([&] { VmfPosePrior::Learn(skeletons, Clusters(5)); }),
              HasSubstr("clusters"));
  VmfPriorOptions options;
  options.clusters = 2;
  options.affinity_bandwidth = -1.0;
  EXPECT_THAT(BadInputMessage([&] { VmfPosePrior::Learn(skeletons, options); }),
              HasSubstr("affinity_bandwidth"));
  skeletons[2](5, 1) = std::nan("");
  EXPECT_THAT(BadInputMessage([&] { VmfPosePrior::Learn(skeletons, Clusters(2)); }),
              HasSubstr("ground_truth[2]"));
}

}  // namespace
}  // namespace posebench::fitting
