#include "fitting/gaussian_pairwise_prior.h"

#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>

#include "core/error.h"
#include "core/strings.h"
#include "fitting/internal/json_fields.h"

namespace posebench::fitting {
namespace {

constexpr std::string_view kFormat = "posebench.gaussian_pairwise_prior";
constexpr int kVersion = 1;

Eigen::Vector3d BoneOffset(const JointPositions& s, int bone) {
  const int j = BoneChild(bone);
  return (s.row(j) - s.row(bodymodels::JointParent(j))).transpose();
}

}  // namespace

GaussianPairwisePrior::GaussianPairwisePrior(std::vector<Eigen::Vector3d> means,
                                             std::vector<Eigen::Matrix3d> covariances)
    : means_(std::move(means)), covariances_(std::move(covariances)) {
  for (const Eigen::Matrix3d& covariance : covariances_) {
    const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
    POSEBENCH_CHECK(llt.info() == Eigen::Success);
    precisions_.push_back(llt.solve(Eigen::Matrix3d::Identity()));
    // ½ log det(2π Σ) = 3/2 log 2π + Σ_i log L_ii.
    log_normalizer_ +=
        1.5 * std::log(2.0 * std::numbers::pi) + llt.matrixLLT().diagonal().array().log().sum();
  }
}

GaussianPairwisePrior GaussianPairwisePrior::Learn(std::span<const JointPositions> ground_truth,
                                                   const GaussianPairwisePriorOptions& options) {
  constexpr std::string_view where = "GaussianPairwisePrior::Learn";
  if (ground_truth.empty()) throw core::Error::BadInput(where, "no ground-truth skeletons");
  if (!(options.ridge > 0.0 && std::isfinite(options.ridge)))
    throw core::Error::BadInput(core::StrCat(where, ": ridge"), "must be positive and finite");
  // Normalised offsets o_ib = (x_j - x_parent(j)) / SkeletonScale(S_i), bone-major.
  std::vector<std::vector<Eigen::Vector3d>> offsets(kNumBones);
  for (size_t i = 0; i < ground_truth.size(); ++i) {
    const JointPositions& s = ground_truth[i];
    const std::string s_where = core::StrCat(where, ": ground_truth[", i, "]");
    if (!s.allFinite())
      throw core::Error::BadInput(s_where, "has a joint position that is not finite");
    const double scale = SkeletonScale(s);
    if (!(scale > 0.0))
      throw core::Error::BadInput(s_where, "has zero scale (all joints coincide)");
    for (int b = 0; b < kNumBones; ++b)
      offsets[static_cast<size_t>(b)].push_back(BoneOffset(s, b) / scale);
  }
  const auto n = static_cast<double>(ground_truth.size());
  std::vector<Eigen::Vector3d> means;
  std::vector<Eigen::Matrix3d> covariances;
  for (const std::vector<Eigen::Vector3d>& bone : offsets) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& o : bone) mean += o;
    mean /= n;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& o : bone) covariance += (o - mean) * (o - mean).transpose();
    covariance /= n;
    covariance.diagonal().array() += options.ridge;
    means.push_back(mean);
    covariances.push_back(covariance);
  }
  return GaussianPairwisePrior(std::move(means), std::move(covariances));
}

double GaussianPairwisePrior::Energy(const JointPositions& c) const {
  return Energy(c, SkeletonScale(c));
}

double GaussianPairwisePrior::Energy(const JointPositions& c, double scale_m) const {
  if (!(scale_m > 0.0))
    throw core::Error::BadInput("GaussianPairwisePrior::Energy: scale_m", "must be positive");
  double energy = log_normalizer_;
  for (int b = 0; b < kNumBones; ++b) {
    const auto k = static_cast<size_t>(b);
    const Eigen::Vector3d r = BoneOffset(c, b) / scale_m - means_[k];
    energy += 0.5 * r.dot(precisions_[k] * r);
  }
  return energy;
}

core::Json GaussianPairwisePrior::ToJson() const {
  core::Json means = core::Json::array();
  core::Json covariances = core::Json::array();
  for (int b = 0; b < kNumBones; ++b) {
    const auto k = static_cast<size_t>(b);
    means.push_back(internal::Vector3Json(means_[k]));
    core::Json rows = core::Json::array();
    for (int i = 0; i < 3; ++i) rows.push_back(internal::Vector3Json(covariances_[k].row(i)));
    covariances.push_back(std::move(rows));
  }
  return core::Json{{"format", kFormat},
                    {"version", kVersion},
                    {"bones", internal::BoneNamesJson()},
                    {"means", std::move(means)},
                    {"covariances", std::move(covariances)}};
}

GaussianPairwisePrior GaussianPairwisePrior::FromJson(const core::Json& json,
                                                      std::string_view where) {
  internal::CheckFormat(json, where, kFormat, kVersion);
  internal::CheckBoneNames(json, where);
  const core::Json& means_json = internal::Member(json, where, "means");
  const core::Json& covariances_json = internal::Member(json, where, "covariances");
  const std::string means_where = core::StrCat(where, ": means");
  const std::string covariances_where = core::StrCat(where, ": covariances");
  internal::CheckArray(means_json, means_where, kNumBones);
  internal::CheckArray(covariances_json, covariances_where, kNumBones);
  std::vector<Eigen::Vector3d> means;
  std::vector<Eigen::Matrix3d> covariances;
  for (size_t b = 0; b < static_cast<size_t>(kNumBones); ++b) {
    means.push_back(internal::Vector3(means_json[b], core::StrCat(means_where, "[", b, "]")));
    const std::string c_where = core::StrCat(covariances_where, "[", b, "]");
    internal::CheckArray(covariances_json[b], c_where, 3);
    Eigen::Matrix3d covariance;
    for (size_t i = 0; i < 3; ++i)
      covariance.row(static_cast<Eigen::Index>(i)) =
          internal::Vector3(covariances_json[b][i], core::StrCat(c_where, "[", i, "]")).transpose();
    if (covariance != covariance.transpose())
      throw core::Error::BadInput(c_where, "is not symmetric");
    if (Eigen::LLT<Eigen::Matrix3d>(covariance).info() != Eigen::Success)
      throw core::Error::BadInput(c_where, "is not positive definite");
    covariances.push_back(covariance);
  }
  return GaussianPairwisePrior(std::move(means), std::move(covariances));
}

}  // namespace posebench::fitting
