#include "methods/internal/correction_priors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/LU>

namespace posebench::methods::internal {
namespace {

constexpr int kJoints = bodymodels::kNumJoints;

// The bones whose direction moves with `joint`: its own (bone joint - 1) and its children's, in
// bone order, and whether each bone is one of them (the evaluators' inner loops read these).
struct BonesOfJoint {
  std::vector<int> bones;
  std::array<bool, fitting::kNumBones> touches{};
};

std::vector<BonesOfJoint> BonesOfJoints() {
  std::vector<BonesOfJoint> bones(kJoints);
  for (int b = 0; b < fitting::kNumBones; ++b) {
    const int child = fitting::BoneChild(b);
    for (const int j : {child, bodymodels::JointParent(child)}) {
      bones[static_cast<size_t>(j)].bones.push_back(b);
      bones[static_cast<size_t>(j)].touches[static_cast<size_t>(b)] = true;
    }
  }
  return bones;
}

const std::vector<BonesOfJoint>& JointBones() {
  static const std::vector<BonesOfJoint> bones = BonesOfJoints();
  return bones;
}

// Eq. 12-13 with the per-cluster, per-bone log densities kept for the current skeleton: moving
// joint j re-evaluates only the (at most four) bones touching j in each cluster.
class VmfEvaluator final : public CorrectionPrior::Evaluator {
 public:
  explicit VmfEvaluator(const VmfCorrectionPrior& prior)
      : prior_(prior),
        clusters_(prior.prior().clusters()),
        log_density_(static_cast<size_t>(clusters_) * fitting::kNumBones),
        base_(static_cast<size_t>(clusters_)),
        terms_(static_cast<size_t>(clusters_)) {}

  void Reset(const CorrectionSkeleton& corrected) override {
    // Only the bones touching a joint that moved since the last Reset change their densities.
    std::array<bool, fitting::kNumBones> stale{};
    for (int j = 0; j < kJoints; ++j)
      if (!initialised_ || c_.row(j) != corrected.row(j))
        for (const int b : JointBones()[static_cast<size_t>(j)].bones)
          stale[static_cast<size_t>(b)] = true;
    initialised_ = true;
    c_ = corrected;
    for (int b = 0; b < fitting::kNumBones; ++b) {
      if (!stale[static_cast<size_t>(b)]) continue;
      const Eigen::Vector3d d = Direction(c_, b);
      for (int k = 0; k < clusters_; ++k) Density(k, b) = prior_.BoneDot(k, b, d);
    }
    base_joint_ = -1;
  }

  double EnergyWithJoint(int joint, const Eigen::Vector3d& position) override {
    const BonesOfJoint& of_joint = JointBones()[static_cast<size_t>(joint)];
    const std::vector<int>& bones = of_joint.bones;
    // Per cluster its constant + the direction terms of the bones that do not touch `joint`,
    // kept until the skeleton changes: the three searches on one joint share it.
    if (base_joint_ != joint) {
      base_joint_ = joint;
      for (int k = 0; k < clusters_; ++k) {
        double term = prior_.ClusterConstant(k);
        for (int b = 0; b < fitting::kNumBones; ++b)
          if (!of_joint.touches[static_cast<size_t>(b)]) term += Density(k, b);
        base_[static_cast<size_t>(k)] = term;
      }
    }
    const Eigen::Vector3d saved = c_.row(joint).transpose();
    c_.row(joint) = position.transpose();
    std::array<Eigen::Vector3d, 4> directions;
    for (size_t n = 0; n < bones.size(); ++n) directions[n] = Direction(c_, bones[n]);
    c_.row(joint) = saved.transpose();
    for (int k = 0; k < clusters_; ++k) {
      double term = base_[static_cast<size_t>(k)];
      for (size_t n = 0; n < bones.size(); ++n) term += prior_.BoneDot(k, bones[n], directions[n]);
      terms_[static_cast<size_t>(k)] = term;
    }
    return fitting::VmfPosePrior::EnergyOfClusterTerms(terms_);
  }

 private:
  static Eigen::Vector3d Direction(const CorrectionSkeleton& s, int bone) {
    const int child = fitting::BoneChild(bone);
    return fitting::BoneDirection(s.row(bodymodels::JointParent(child)).transpose(),
                                  s.row(child).transpose());
  }
  double& Density(int k, int b) {
    return log_density_[static_cast<size_t>(k) * fitting::kNumBones + static_cast<size_t>(b)];
  }

  const VmfCorrectionPrior& prior_;
  int clusters_;
  CorrectionSkeleton c_;
  std::vector<double> log_density_;  // <kappa mu, d> per cluster and bone.
  std::vector<double> base_;
  int base_joint_ = -1;
  bool initialised_ = false;
  std::vector<double> terms_;
};

// The Gaussian prior is a sum over bones (one Gaussian per bone offset), so moving joint j changes
// only the terms of the bones touching j: the others' sum is kept until the skeleton changes.
class GaussianEvaluator final : public CorrectionPrior::Evaluator {
 public:
  GaussianEvaluator(const GaussianCorrectionPrior& prior, double scale_m)
      : prior_(prior), inv_scale_(1.0 / scale_m) {}
  void Reset(const CorrectionSkeleton& corrected) override {
    std::array<bool, fitting::kNumBones> stale{};
    for (int j = 0; j < kJoints; ++j)
      if (!initialised_ || c_.row(j) != corrected.row(j))
        for (const int b : JointBones()[static_cast<size_t>(j)].bones)
          stale[static_cast<size_t>(b)] = true;
    initialised_ = true;
    c_ = corrected;
    for (int b = 0; b < fitting::kNumBones; ++b)
      if (stale[static_cast<size_t>(b)]) terms_[static_cast<size_t>(b)] = Term(b);
    base_joint_ = -1;
  }
  double EnergyWithJoint(int joint, const Eigen::Vector3d& position) override {
    const BonesOfJoint& of_joint = JointBones()[static_cast<size_t>(joint)];
    const std::vector<int>& bones = of_joint.bones;
    if (base_joint_ != joint) {
      base_joint_ = joint;
      base_ = prior_.log_normalizer();
      for (int b = 0; b < fitting::kNumBones; ++b)
        if (!of_joint.touches[static_cast<size_t>(b)]) base_ += terms_[static_cast<size_t>(b)];
    }
    const Eigen::Vector3d saved = c_.row(joint).transpose();
    c_.row(joint) = position.transpose();
    double energy = base_;
    for (const int b : bones) energy += Term(b);
    c_.row(joint) = saved.transpose();
    return energy;
  }

 private:
  // 1/2 (o_b - m_b)^T P_b (o_b - m_b), o_b the bone's offset divided by the ES's scale.
  double Term(int bone) const {
    const int child = fitting::BoneChild(bone);
    const Eigen::Vector3d d =
        (c_.row(child) - c_.row(bodymodels::JointParent(child))).transpose() * inv_scale_ -
        prior_.prior().mean(bone);
    return 0.5 * d.dot(prior_.precision(bone) * d);
  }

  const GaussianCorrectionPrior& prior_;
  double inv_scale_;
  CorrectionSkeleton c_;
  std::array<double, fitting::kNumBones> terms_{};
  double base_ = 0.0;
  int base_joint_ = -1;
  bool initialised_ = false;
};

}  // namespace

VmfCorrectionPrior::VmfCorrectionPrior(fitting::VmfPosePrior prior) : prior_(std::move(prior)) {
  for (int k = 0; k < prior_.clusters(); ++k) {
    const fitting::VmfPoseCluster& cluster = prior_.cluster(k);
    double constant = std::log(cluster.weight);
    for (int b = 0; b < fitting::kNumBones; ++b) {
      const double kappa = cluster.concentrations[b];
      constant += fitting::VmfLogNormalizer(kappa);
      scaled_means_.push_back(kappa * cluster.mean_directions.row(b).transpose());
    }
    cluster_constants_.push_back(constant);
  }
}

double VmfCorrectionPrior::Energy(const CorrectionSkeleton& corrected, double /*scale_m*/) const {
  return prior_.Energy(corrected);
}

std::unique_ptr<CorrectionPrior::Evaluator> VmfCorrectionPrior::MakeEvaluator(
    double /*scale_m*/) const {
  return std::make_unique<VmfEvaluator>(*this);
}

GaussianCorrectionPrior::GaussianCorrectionPrior(fitting::GaussianPairwisePrior prior)
    : prior_(std::move(prior)) {
  for (int b = 0; b < fitting::kNumBones; ++b) {
    precisions_[static_cast<size_t>(b)] = prior_.covariance(b).inverse();
    log_normalizer_ +=
        0.5 * std::log((2.0 * std::numbers::pi * prior_.covariance(b)).determinant());
  }
}

double GaussianCorrectionPrior::Energy(const CorrectionSkeleton& corrected, double scale_m) const {
  return prior_.Energy(corrected, scale_m);
}

std::unique_ptr<CorrectionPrior::Evaluator> GaussianCorrectionPrior::MakeEvaluator(
    double scale_m) const {
  return std::make_unique<GaussianEvaluator>(*this, scale_m);
}

}  // namespace posebench::methods::internal
