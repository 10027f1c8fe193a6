#include "fitting/vmf_prior.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "core/strings.h"
#include "fitting/internal/json_fields.h"

namespace posebench::fitting {
namespace {

constexpr std::string_view kFormat = "posebench.vmf_pose_prior";
constexpr int kVersion = 1;
constexpr double kMaxMeanResultant = 1.0 - 1e-9;

// Eq. 7 similarities mapped to the Normalized Cut affinity exp(-(1 - s) / σ), σ = `bandwidth`, or
// when that is 0 the mean of 1 - s over all pairs of distinct skeletons (1 when they are all
// identical). The similarity matrix is F Fᵀ / (n - 1) for F the N x 57 stacked features; its upper
// triangle is mirrored so that the affinity is exactly symmetric. The diagonal is 0: a self-loop
// would count towards a skeleton's degree but never towards a cut, so an outlier with weak links
// to every other skeleton would look like a cluster of its own (Ncut near 0) instead of costing
// Ncut near 1 to split off.
Eigen::MatrixXd SkeletonAffinity(const std::vector<BoneDirections>& features, double bandwidth) {
  const auto n = static_cast<Eigen::Index>(features.size());
  Eigen::MatrixXd stacked(n, 3 * kNumBones);
  for (Eigen::Index i = 0; i < n; ++i)
    stacked.row(i) = Eigen::Map<const Eigen::RowVectorXd>(features[static_cast<size_t>(i)].data(),
                                                          3 * kNumBones);
  Eigen::MatrixXd affinity = stacked * stacked.transpose();
  double distance_sum = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i) {
      const double distance = 1.0 - affinity(i, j) / kNumBones;
      affinity(i, j) = distance;
      distance_sum += distance;
    }
  }
  double sigma = bandwidth;
  if (sigma == 0.0) {
    const double mean = distance_sum / (0.5 * static_cast<double>(n) * static_cast<double>(n - 1));
    sigma = mean > 0.0 ? mean : 1.0;
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i) {
      affinity(i, j) = std::exp(-affinity(i, j) / sigma);
      affinity(j, i) = affinity(i, j);
    }
    affinity(j, j) = 0.0;
  }
  return affinity;
}

// Eq. 9–11 for one cluster and bone: μ = Σ h / |Σ h|, R̄ = |Σ h| / N_k, κ = R̄ (3 - R̄²) / (1 - R̄²)
// with R̄ clamped below 1 and κ capped. A zero resultant (directions cancelling exactly) gives
// the uniform density, κ = 0, with μ = +y.
void EstimateBone(const Eigen::Vector3d& resultant, int size, double max_concentration,
                  Eigen::Vector3d& mean, double& concentration) {
  const double length = resultant.norm();
  mean = length > 0.0 ? Eigen::Vector3d(resultant / length) : Eigen::Vector3d::UnitY();
  const double r = std::min(length / size, kMaxMeanResultant);
  concentration = std::min(r * (3.0 - r * r) / (1.0 - r * r), max_concentration);
}

void CheckOptions(const VmfPriorOptions& options, size_t skeletons) {
  constexpr std::string_view where = "VmfPosePrior::Learn";
  if (skeletons == 0) throw core::Error::BadInput(where, "no ground-truth skeletons");
  if (options.clusters < 1 || static_cast<size_t>(options.clusters) > skeletons)
    throw core::Error::BadInput(
        core::StrCat(where, ": clusters"),
        core::StrCat("must lie in [1, ", skeletons, "] (the number of skeletons), got ",
                     options.clusters));
  if (!(options.affinity_bandwidth >= 0.0 && std::isfinite(options.affinity_bandwidth)))
    throw core::Error::BadInput(core::StrCat(where, ": affinity_bandwidth"),
                                "must be non-negative and finite (0: the mean 1 - s)");
  if (!(options.max_concentration > 0.0 && std::isfinite(options.max_concentration)))
    throw core::Error::BadInput(core::StrCat(where, ": max_concentration"),
                                "must be positive and finite");
}

}  // namespace

double VmfLogNormalizer(double kappa) {
  // log κ - log 4π - log sinh κ with sinh κ = e^κ (1 - e^-2κ) / 2, and 1 - e^-2κ = -expm1(-2κ).
  if (kappa <= 0.0) return -std::log(4.0 * std::numbers::pi);
  return std::log(kappa) - std::log(2.0 * std::numbers::pi) - kappa -
         std::log(-std::expm1(-2.0 * kappa));
}

VmfPosePrior::VmfPosePrior(std::vector<VmfPoseCluster> clusters, std::vector<int> training_labels)
    : clusters_(std::move(clusters)), training_labels_(std::move(training_labels)) {
  for (const VmfPoseCluster& c : clusters_) {
    BoneDirections scaled = c.mean_directions;
    double constant = std::log(c.weight);
    for (int b = 0; b < kNumBones; ++b) {
      scaled.row(b) *= c.concentrations[b];
      constant += VmfLogNormalizer(c.concentrations[b]);
    }
    scaled_means_.push_back(scaled);
    log_constants_.push_back(constant);
  }
}

VmfPosePrior VmfPosePrior::Learn(std::span<const JointPositions> ground_truth,
                                 const VmfPriorOptions& options) {
  CheckOptions(options, ground_truth.size());
  std::vector<BoneDirections> features;
  features.reserve(ground_truth.size());
  for (size_t i = 0; i < ground_truth.size(); ++i) {
    if (!ground_truth[i].allFinite())
      throw core::Error::BadInput(core::StrCat("VmfPosePrior::Learn: ground_truth[", i, "]"),
                                  "has a joint position that is not finite");
    features.push_back(SkeletonFeature(ground_truth[i]));
  }

  // One cluster needs no partition (nor the N x N affinity).
  NormalizedCutSummary cut;
  if (options.clusters == 1) {
    cut.clusters = 1;
    cut.labels.assign(features.size(), 0);
    cut.cluster_sizes.push_back(static_cast<int>(features.size()));
  } else {
    NormalizedCutOptions cut_options = options.cut;
    cut_options.clusters = options.clusters;
    cut = NormalizedCut(SkeletonAffinity(features, options.affinity_bandwidth), cut_options);
  }

  std::vector<BoneDirections> resultants(static_cast<size_t>(cut.clusters), BoneDirections::Zero());
  for (size_t i = 0; i < features.size(); ++i)
    resultants[static_cast<size_t>(cut.labels[i])] += features[i];
  std::vector<VmfPoseCluster> clusters(static_cast<size_t>(cut.clusters));
  for (size_t k = 0; k < clusters.size(); ++k) {
    VmfPoseCluster& c = clusters[k];
    c.size = cut.cluster_sizes[k];
    c.weight = static_cast<double>(c.size) / static_cast<double>(features.size());
    for (int b = 0; b < kNumBones; ++b) {
      Eigen::Vector3d mean;
      EstimateBone(resultants[k].row(b).transpose(), c.size, options.max_concentration, mean,
                   c.concentrations[b]);
      c.mean_directions.row(b) = mean.transpose();
    }
  }
  return VmfPosePrior(std::move(clusters), cut.labels);
}

double VmfPosePrior::Energy(const JointPositions& c) const {
  return EnergyOfFeature(SkeletonFeature(c));
}

double VmfPosePrior::EnergyOfFeature(const BoneDirections& h) const {
  // The terms on the stack for any K the paper sweeps (up to 100); the heap beyond.
  constexpr size_t kStackClusters = 128;
  double stack_terms[kStackClusters];
  std::vector<double> heap_terms;
  std::span<double> terms(stack_terms, std::min(clusters_.size(), kStackClusters));
  if (clusters_.size() > kStackClusters) {
    heap_terms.resize(clusters_.size());
    terms = heap_terms;
  }
  ClusterLogTerms(h, terms);
  return EnergyOfClusterTerms(terms);
}

void VmfPosePrior::ClusterLogTerms(const BoneDirections& h, std::span<double> terms) const {
  // Eq. 12 in log form: t_k = log π_k + Σ_j log C_3(κ_j^k) + Σ_j κ_j^k <μ_j^k, h_j>.
  POSEBENCH_CHECK(terms.size() == clusters_.size());
  for (size_t k = 0; k < clusters_.size(); ++k)
    terms[k] = log_constants_[k] + scaled_means_[k].cwiseProduct(h).sum();
}

double VmfPosePrior::BoneLogDensity(int cluster, int bone, const Eigen::Vector3d& direction) const {
  const VmfPoseCluster& c = clusters_.at(static_cast<size_t>(cluster));
  POSEBENCH_CHECK(bone >= 0 && bone < kNumBones);
  const double kappa = c.concentrations[bone];
  return VmfLogNormalizer(kappa) + kappa * c.mean_directions.row(bone).dot(direction.transpose());
}

double VmfPosePrior::EnergyOfClusterTerms(std::span<const double> terms) {
  // Eq. 13, -log Σ_k exp(t_k), shifted by the largest term so that no exp underflows to 0.
  double terms_max = -std::numeric_limits<double>::infinity();
  size_t first_max = 0;
  for (size_t k = 0; k < terms.size(); ++k)
    if (terms_max < terms[k]) {
      terms_max = terms[k];
      first_max = k;
    }
  if (!(terms_max > -std::numeric_limits<double>::infinity()))
    return std::numeric_limits<double>::infinity();
  // The sum in the order of the terms, without the exponentials that cannot change it (with
  // K = 16 and κ in the hundreds most clusters are hundreds below the largest, and exp of those
  // is the slow underflow path). After the largest term the sum is >= 1, and one term below
  // exp(kNegligible) is under half its unit in the last place, so adding it rounds back. Before
  // it, terms that are all negligible add up to under 2^-53 and vanish when the 1 of the largest
  // is added; one that is not makes every term before the largest count, as in the plain sum.
  constexpr double kNegligible = -50.0;
  constexpr size_t kMaxNegligibleRun = size_t{1} << 16;  // 2^16 exp(-50) < 2^-53.
  bool leading_negligible = first_max < kMaxNegligibleRun;
  for (size_t k = 0; k < first_max && leading_negligible; ++k)
    leading_negligible = terms[k] - terms_max < kNegligible;
  double sum = 0.0;
  if (!leading_negligible)
    for (size_t k = 0; k < first_max; ++k) sum += std::exp(terms[k] - terms_max);
  for (size_t k = first_max; k < terms.size(); ++k)
    if (!(terms[k] - terms_max < kNegligible)) sum += std::exp(terms[k] - terms_max);
  return -(terms_max + std::log(sum));
}

core::Json VmfPosePrior::ToJson() const {
  core::Json clusters = core::Json::array();
  for (const VmfPoseCluster& c : clusters_) {
    core::Json means = core::Json::array();
    core::Json kappas = core::Json::array();
    for (int b = 0; b < kNumBones; ++b) {
      means.push_back(internal::Vector3Json(c.mean_directions.row(b).transpose()));
      kappas.push_back(c.concentrations[b]);
    }
    clusters.push_back(core::Json{{"size", c.size},
                                  {"mean_directions", std::move(means)},
                                  {"concentrations", std::move(kappas)}});
  }
  return core::Json{{"format", kFormat},
                    {"version", kVersion},
                    {"bones", internal::BoneNamesJson()},
                    {"clusters", std::move(clusters)},
                    {"training_labels", training_labels_}};
}

VmfPosePrior VmfPosePrior::FromJson(const core::Json& json, std::string_view where) {
  internal::CheckFormat(json, where, kFormat, kVersion);
  internal::CheckBoneNames(json, where);
  const core::Json& clusters_json = internal::Member(json, where, "clusters");
  const std::string clusters_where = core::StrCat(where, ": clusters");
  if (!clusters_json.is_array() || clusters_json.empty())
    throw core::Error::BadInput(clusters_where, "must be a non-empty array");
  std::vector<VmfPoseCluster> clusters(clusters_json.size());
  int total = 0;
  for (size_t k = 0; k < clusters.size(); ++k) {
    const core::Json& c = clusters_json[k];
    const std::string c_where = core::StrCat(clusters_where, "[", k, "]");
    if (!c.is_object()) throw core::Error::BadInput(c_where, "must be a JSON object");
    VmfPoseCluster& cluster = clusters[k];
    cluster.size = internal::Count(internal::Member(c, c_where, "size"), c_where + ": size");
    if (cluster.size < 1 || cluster.size > std::numeric_limits<int>::max() - total)
      throw core::Error::BadInput(c_where + ": size", "must be a positive count");
    total += cluster.size;
    const core::Json& means = internal::Member(c, c_where, "mean_directions");
    const core::Json& kappas = internal::Member(c, c_where, "concentrations");
    internal::CheckArray(means, c_where + ": mean_directions", kNumBones);
    internal::CheckArray(kappas, c_where + ": concentrations", kNumBones);
    for (int b = 0; b < kNumBones; ++b) {
      const std::string m_where = core::StrCat(c_where, ": mean_directions[", b, "]");
      const Eigen::Vector3d mean = internal::Vector3(means[static_cast<size_t>(b)], m_where);
      if (std::abs(mean.norm() - 1.0) > 1e-6)
        throw core::Error::BadInput(m_where, "must be a unit vector");
      cluster.mean_directions.row(b) = mean.transpose();
      const std::string k_where = core::StrCat(c_where, ": concentrations[", b, "]");
      cluster.concentrations[b] = internal::Number(kappas[static_cast<size_t>(b)], k_where);
      if (cluster.concentrations[b] < 0.0)
        throw core::Error::BadInput(k_where, "must be non-negative");
    }
  }
  const core::Json& labels_json = internal::Member(json, where, "training_labels");
  const std::string labels_where = core::StrCat(where, ": training_labels");
  internal::CheckArray(labels_json, labels_where, static_cast<size_t>(total));
  std::vector<int> labels(static_cast<size_t>(total));
  std::vector<int> counts(clusters.size(), 0);
  for (size_t i = 0; i < labels.size(); ++i) {
    const std::string l_where = core::StrCat(labels_where, "[", i, "]");
    labels[i] = internal::Count(labels_json[i], l_where);
    if (static_cast<size_t>(labels[i]) >= clusters.size())
      throw core::Error::BadInput(l_where, core::StrCat("must be below ", clusters.size()));
    ++counts[static_cast<size_t>(labels[i])];
  }
  for (size_t k = 0; k < clusters.size(); ++k) {
    if (counts[k] != clusters[k].size)
      throw core::Error::BadInput(
          core::StrCat(clusters_where, "[", k, "]: size"),
          core::StrCat("is ", clusters[k].size, " but ", counts[k], " training labels name it"));
    clusters[k].weight = static_cast<double>(clusters[k].size) / static_cast<double>(total);
  }
  return VmfPosePrior(std::move(clusters), std::move(labels));
}

}  // namespace posebench::fitting
