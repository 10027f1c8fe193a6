#include "methods/internal/correction_priors.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace posebench::methods::internal {
namespace {

constexpr int kJoints = bodymodels::kNumJoints;

// The bones whose direction moves with `joint`: its own (bone joint - 1) and its children's.
std::vector<std::vector<int>> BonesOfJoints() {
  std::vector<std::vector<int>> bones(kJoints);
  for (int b = 0; b < fitting::kNumBones; ++b) {
    const int child = fitting::BoneChild(b);
    bones[static_cast<size_t>(child)].push_back(b);
    bones[static_cast<size_t>(bodymodels::JointParent(child))].push_back(b);
  }
  return bones;
}

const std::vector<std::vector<int>>& JointBones() {
  static const std::vector<std::vector<int>> bones = BonesOfJoints();
  return bones;
}

// Eq. 12-13 with the per-cluster, per-bone log densities kept for the current skeleton: moving
// joint j re-evaluates only the (at most four) bones touching j in each cluster.
class VmfEvaluator final : public CorrectionPrior::Evaluator {
 public:
  explicit VmfEvaluator(const fitting::VmfPosePrior& prior)
      : prior_(prior),
        clusters_(prior.clusters()),
        log_density_(static_cast<size_t>(clusters_) * fitting::kNumBones),
        log_weight_(static_cast<size_t>(clusters_)),
        terms_(static_cast<size_t>(clusters_)) {
    for (int k = 0; k < clusters_; ++k)
      log_weight_[static_cast<size_t>(k)] = std::log(prior.cluster(k).weight);
  }

  void Reset(const CorrectionSkeleton& corrected) override {
    c_ = corrected;
    for (int k = 0; k < clusters_; ++k)
      for (int b = 0; b < fitting::kNumBones; ++b)
        Density(k, b) = prior_.BoneLogDensity(k, b, Direction(c_, b));
  }

  double EnergyWithJoint(int joint, const Eigen::Vector3d& position) override {
    const std::vector<int>& bones = JointBones()[static_cast<size_t>(joint)];
    CorrectionSkeleton& moved = c_;
    const Eigen::Vector3d saved = moved.row(joint).transpose();
    moved.row(joint) = position.transpose();
    std::array<Eigen::Vector3d, 4> directions;
    for (size_t n = 0; n < bones.size(); ++n) directions[n] = Direction(moved, bones[n]);
    moved.row(joint) = saved.transpose();
    for (int k = 0; k < clusters_; ++k) {
      double term = log_weight_[static_cast<size_t>(k)];
      for (int b = 0; b < fitting::kNumBones; ++b) {
        const auto it = std::find(bones.begin(), bones.end(), b);
        term += it == bones.end() ? Density(k, b)
                                  : prior_.BoneLogDensity(
                                        k, b, directions[static_cast<size_t>(it - bones.begin())]);
      }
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

  const fitting::VmfPosePrior& prior_;
  int clusters_;
  CorrectionSkeleton c_;
  std::vector<double> log_density_;
  std::vector<double> log_weight_;
  std::vector<double> terms_;
};

class GaussianEvaluator final : public CorrectionPrior::Evaluator {
 public:
  GaussianEvaluator(const fitting::GaussianPairwisePrior& prior, double scale_m)
      : prior_(prior), scale_m_(scale_m) {}
  void Reset(const CorrectionSkeleton& corrected) override { c_ = corrected; }
  double EnergyWithJoint(int joint, const Eigen::Vector3d& position) override {
    const Eigen::Vector3d saved = c_.row(joint).transpose();
    c_.row(joint) = position.transpose();
    const double energy = prior_.Energy(c_, scale_m_);
    c_.row(joint) = saved.transpose();
    return energy;
  }

 private:
  const fitting::GaussianPairwisePrior& prior_;
  double scale_m_;
  CorrectionSkeleton c_;
};

double EstimateScale(const CorrectionSkeleton& estimate) {
  return std::max(fitting::SkeletonScale(estimate), 1e-9);
}

}  // namespace

double VmfCorrectionPrior::Energy(const CorrectionSkeleton& corrected,
                                  const CorrectionSkeleton& /*estimate*/) const {
  return prior_.Energy(corrected);
}

std::unique_ptr<CorrectionPrior::Evaluator> VmfCorrectionPrior::MakeEvaluator(
    const CorrectionSkeleton& /*estimate*/) const {
  return std::make_unique<VmfEvaluator>(prior_);
}

double GaussianCorrectionPrior::Energy(const CorrectionSkeleton& corrected,
                                       const CorrectionSkeleton& estimate) const {
  return prior_.Energy(corrected, EstimateScale(estimate));
}

std::unique_ptr<CorrectionPrior::Evaluator> GaussianCorrectionPrior::MakeEvaluator(
    const CorrectionSkeleton& estimate) const {
  return std::make_unique<GaussianEvaluator>(prior_, EstimateScale(estimate));
}

}  // namespace posebench::methods::internal
