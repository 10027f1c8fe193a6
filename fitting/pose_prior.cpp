#include "fitting/pose_prior.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <ceres/jet.h>

#include "core/error.h"
#include "core/strings.h"
#include "fitting/internal/json_fields.h"

namespace posebench::fitting {
namespace {

constexpr std::string_view kFormat = "posebench.gaussian_pose_prior";
constexpr int kVersion = 1;
constexpr int kOlderLayoutParameters = 8 + 4 * bodymodels::kNumJoints;  // Without the clavicles.

void CheckQuaternions(const bodymodels::PoseVector& theta, std::string_view where) {
  for (int r = 0; r < bodymodels::kNumPoseRotations; ++r) {
    const auto q = theta.segment<4>(bodymodels::JointRotationParameter(r));
    if (!q.allFinite() || q.squaredNorm() == 0.0)
      throw core::Error::BadInput(where,
                                  core::StrCat("pose rotation ", bodymodels::PoseRotationName(r),
                                               " is not a rotation (zero or not finite)"));
  }
}

PriorMatrix Precision(const PriorMatrix& covariance, std::string_view where) {
  const Eigen::LLT<PriorMatrix> llt(covariance);
  if (llt.info() != Eigen::Success)
    throw core::Error::BadInput(where, "covariance is not symmetric positive definite");
  return llt.solve(PriorMatrix::Identity());
}

}  // namespace

GaussianPosePrior::GaussianPosePrior(const PriorVector& mean, const PriorMatrix& covariance)
    : mean_(mean),
      covariance_(covariance),
      precision_(Precision(covariance, "GaussianPosePrior")) {}

GaussianPosePrior GaussianPosePrior::Isotropic(double stddev_rad) {
  if (!(stddev_rad > 0.0 && std::isfinite(stddev_rad)))
    throw core::Error::BadInput("GaussianPosePrior::Isotropic: stddev_rad",
                                "must be positive and finite");
  return GaussianPosePrior(PriorVector::Zero(),
                           PriorMatrix::Identity() * (stddev_rad * stddev_rad));
}

GaussianPosePrior GaussianPosePrior::Learn(std::span<const bodymodels::PoseVector> poses,
                                           const PriorOptions& options) {
  if (poses.empty()) throw core::Error::BadInput("GaussianPosePrior::Learn", "no training poses");
  if (!(options.regularisation_rad2 >= 0.0 && std::isfinite(options.regularisation_rad2)))
    throw core::Error::BadInput("GaussianPosePrior::Learn: regularisation_rad2",
                                "must be non-negative and finite");
  std::vector<PriorVector> features(poses.size());
  PriorVector mean = PriorVector::Zero();
  for (size_t i = 0; i < poses.size(); ++i) {
    CheckQuaternions(poses[i], core::StrCat("GaussianPosePrior::Learn: poses[", i, "]"));
    for (int r = 0; r < bodymodels::kNumPoseRotations; ++r)
      QuaternionToRotationVector(poses[i].data() + bodymodels::JointRotationParameter(r),
                                 features[i].data() + 3 * r);
    mean += features[i];
  }
  const auto n = static_cast<double>(poses.size());
  mean /= n;
  PriorMatrix covariance = PriorMatrix::Zero();
  for (const PriorVector& f : features) covariance += (f - mean) * (f - mean).transpose();
  covariance /= n;
  covariance.diagonal().array() += options.regularisation_rad2;
  return GaussianPosePrior(mean, covariance);
}

GaussianPosePrior GaussianPosePrior::Learn(std::span<const std::vector<double>> thetas,
                                           const PriorOptions& options) {
  std::vector<bodymodels::PoseVector> poses(thetas.size(), bodymodels::RestPose());
  for (size_t i = 0; i < thetas.size(); ++i) {
    const std::vector<double>& t = thetas[i];
    if (t.size() != static_cast<size_t>(bodymodels::kNumPoseParameters) &&
        t.size() != static_cast<size_t>(kOlderLayoutParameters))
      throw core::Error::BadInput(
          core::StrCat("GaussianPosePrior::Learn: thetas[", i, "]"),
          core::StrCat("has ", t.size(), " values, expected ", bodymodels::kNumPoseParameters,
                       " (or ", kOlderLayoutParameters, ")"));
    for (size_t k = 0; k < t.size(); ++k) poses[i][static_cast<Eigen::Index>(k)] = t[k];
  }
  return Learn(std::span<const bodymodels::PoseVector>(poses), options);
}

double GaussianPosePrior::EnergyAndGradient(const double* theta, double scale,
                                            double* gradient) const {
  using Jet = ceres::Jet<double, 4>;
  // ∂a_r/∂q_r per rotation (3 x 4): each rotation vector depends on its own quaternion only.
  PriorVector residual;
  Eigen::Matrix<double, 3, 4> jacobian[bodymodels::kNumPoseRotations];
  for (int r = 0; r < bodymodels::kNumPoseRotations; ++r) {
    const int o = bodymodels::JointRotationParameter(r);
    Jet q[4], a[3];
    for (int k = 0; k < 4; ++k) q[k] = Jet(theta[o + k], k);
    QuaternionToRotationVector(q, a);
    for (int i = 0; i < 3; ++i) {
      residual[3 * r + i] = a[i].a - mean_[3 * r + i];
      jacobian[r].row(i) = a[i].v.transpose();
    }
  }
  const PriorVector weighted = precision_ * residual;
  const double energy = residual.dot(weighted);
  if (gradient != nullptr) {
    for (int r = 0; r < bodymodels::kNumPoseRotations; ++r) {
      const Eigen::Vector4d g =
          2.0 * scale * (jacobian[r].transpose() * weighted.segment<3>(3 * r));
      for (int k = 0; k < 4; ++k) gradient[bodymodels::JointRotationParameter(r) + k] += g[k];
    }
  }
  return energy;
}

bodymodels::PoseVector GaussianPosePrior::MeanPose() const {
  bodymodels::PoseVector theta = bodymodels::RestPose();
  for (int r = 0; r < bodymodels::kNumPoseRotations; ++r) {
    const Eigen::Vector3d v = mean_.segment<3>(3 * r);
    const double angle = v.norm();
    const Eigen::Quaterniond q = angle > 0.0
                                     ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle))
                                     : Eigen::Quaterniond::Identity();
    bodymodels::SetJointRotation(theta, r, q);
  }
  return theta;
}

core::Json GaussianPosePrior::ToJson() const {
  core::Json rotations = core::Json::array();
  for (int r = 0; r < bodymodels::kNumPoseRotations; ++r)
    rotations.push_back(std::string(bodymodels::PoseRotationName(r)));
  core::Json mean = core::Json::array();
  for (int i = 0; i < kPriorDimension; ++i) mean.push_back(mean_[i]);
  core::Json covariance = core::Json::array();
  for (int i = 0; i < kPriorDimension; ++i) {
    core::Json row = core::Json::array();
    for (int j = 0; j < kPriorDimension; ++j) row.push_back(covariance_(i, j));
    covariance.push_back(std::move(row));
  }
  return core::Json{{"format", kFormat},
                    {"version", kVersion},
                    {"parameterisation", "rotation_vectors"},
                    {"rotations", std::move(rotations)},
                    {"mean", std::move(mean)},
                    {"covariance", std::move(covariance)}};
}

using internal::CheckArray;
using internal::Member;
using internal::Number;

GaussianPosePrior GaussianPosePrior::FromJson(const core::Json& json,
                                              std::string_view source_name) {
  if (!json.is_object()) throw core::Error::BadInput(source_name, "must be a JSON object");
  const core::Json& format = Member(json, source_name, "format");
  if (!format.is_string() || format.get<std::string>() != kFormat)
    throw core::Error::BadInput(core::StrCat(source_name, ": format"),
                                core::StrCat("must be \"", kFormat, "\""));
  const core::Json& version = Member(json, source_name, "version");
  if (!version.is_number_integer() || version.get<int64_t>() != kVersion)
    throw core::Error::BadInput(core::StrCat(source_name, ": version"),
                                core::StrCat("must be ", kVersion));
  const core::Json& parameterisation = Member(json, source_name, "parameterisation");
  if (!parameterisation.is_string() || parameterisation.get<std::string>() != "rotation_vectors")
    throw core::Error::BadInput(core::StrCat(source_name, ": parameterisation"),
                                "must be \"rotation_vectors\"");
  const core::Json& rotations = Member(json, source_name, "rotations");
  const std::string rotations_where = core::StrCat(source_name, ": rotations");
  CheckArray(rotations, rotations_where, bodymodels::kNumPoseRotations);
  for (int r = 0; r < bodymodels::kNumPoseRotations; ++r) {
    const core::Json& name = rotations[static_cast<size_t>(r)];
    if (!name.is_string() || name.get<std::string>() != bodymodels::PoseRotationName(r))
      throw core::Error::BadInput(
          core::StrCat(rotations_where, "[", r, "]"),
          core::StrCat("must be \"", bodymodels::PoseRotationName(r), "\""));
  }
  PriorVector mean;
  const std::string mean_where = core::StrCat(source_name, ": mean");
  const core::Json& mean_json = Member(json, source_name, "mean");
  CheckArray(mean_json, mean_where, kPriorDimension);
  for (int i = 0; i < kPriorDimension; ++i)
    mean[i] = Number(mean_json[static_cast<size_t>(i)], core::StrCat(mean_where, "[", i, "]"));
  PriorMatrix covariance;
  const std::string cov_where = core::StrCat(source_name, ": covariance");
  const core::Json& cov_json = Member(json, source_name, "covariance");
  CheckArray(cov_json, cov_where, kPriorDimension);
  for (int i = 0; i < kPriorDimension; ++i) {
    const core::Json& row = cov_json[static_cast<size_t>(i)];
    const std::string row_where = core::StrCat(cov_where, "[", i, "]");
    CheckArray(row, row_where, kPriorDimension);
    for (int j = 0; j < kPriorDimension; ++j)
      covariance(i, j) = Number(row[static_cast<size_t>(j)], core::StrCat(row_where, "[", j, "]"));
  }
  for (int i = 0; i < kPriorDimension; ++i)
    for (int j = 0; j < i; ++j)
      if (covariance(i, j) != covariance(j, i))
        throw core::Error::BadInput(core::StrCat(cov_where, "[", i, "][", j, "]"),
                                    "covariance is not symmetric");
  const Eigen::LLT<PriorMatrix> llt(covariance);
  if (llt.info() != Eigen::Success)
    throw core::Error::BadInput(cov_where, "is not positive definite");
  return GaussianPosePrior(mean, covariance);
}

void GaussianPosePrior::Save(const std::filesystem::path& path) const {
  core::WriteJsonFile(path, ToJson());
}

GaussianPosePrior GaussianPosePrior::Load(const std::filesystem::path& path) {
  return FromJson(core::ReadJsonFile(path), path.string());
}

}  // namespace posebench::fitting
