// The pose prior of "Regularity Guaranteed Human Pose Correction" (§4.2, "Learning Pose Prior"):
// ground-truth skeletons are partitioned by Normalized Cut on the cosine similarity of their bone
// directions (Eq. 7), and within each cluster every bone direction is a von Mises-Fisher
// distribution on S² (Eq. 8–11). E_r(C) = -log P(C) of Eq. 12–13 regularises corrected skeletons.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/json.h"
#include "fitting/normalized_cut.h"
#include "fitting/skeleton_feature.h"

namespace posebench::fitting {

using BoneConcentrations = Eigen::Matrix<double, kNumBones, 1>;

struct VmfPriorOptions {
  // K, the number of Normalized Cut clusters (the paper's default is 16).
  int clusters = 16;
  // The Normalized Cut affinity of two distinct skeletons is w = exp(-(1 - s) / σ), s the Eq. 7
  // similarity (1 - s is the mean over bones of 1 - cos(angle); 0.05 is a mean bone-angle
  // difference of about 18°), and 0 from a skeleton to itself. σ = affinity_bandwidth, or when
  // that is 0 the mean of 1 - s over all pairs of training skeletons, which adapts the kernel to
  // how varied the training set is.
  double affinity_bandwidth = 0.0;
  // Upper bound on every κ (Eq. 11 diverges as R̄ -> 1; R̄ is first clamped below 1 - 1e-9). A
  // cluster of one skeleton has R̄ = 1 and gets exactly this κ on every bone; 1000 is an angular
  // spread of about 1/sqrt(κ) = 1.8°.
  double max_concentration = 1000.0;
  // The Normalized Cut's remaining settings; its `clusters` is replaced by the one above.
  NormalizedCutOptions cut;
};

// One cluster's model: π_k and, per bone, μ_j^k (Eq. 9) and κ_j^k (Eq. 11).
struct VmfPoseCluster {
  int size = 0;         // N_k, training skeletons in the cluster.
  double weight = 0.0;  // π_k = N_k / N.
  BoneDirections mean_directions = BoneDirections::Zero();
  BoneConcentrations concentrations = BoneConcentrations::Zero();
};

class VmfPosePrior {
 public:
  // Learns the prior from ground-truth skeletons (Eq. 7–11). Bad-input Error when there are no
  // skeletons, fewer than options.clusters, a joint is not finite, or an option is out of range.
  static VmfPosePrior Learn(std::span<const JointPositions> ground_truth,
                            const VmfPriorOptions& options = {});

  // Eq. 13: E_r(C) = -log P(C), with Eq. 12 read as the mixture P(C) = Σ_k π_k Π_j vMF(h_j(C);
  // μ_j^k, κ_j^k) and the normalised density vMF(x; μ, κ) = C_3(κ) exp(κ <μ, x>), C_3(κ) = κ / (4π
  // sinh κ). Evaluated as a log-sum-exp over clusters; a 57-value dot product per cluster. c must
  // be finite (not checked: this is the hot path); the energy may be negative.
  double Energy(const JointPositions& c) const;
  double EnergyOfFeature(const BoneDirections& h) const;

  // For callers that move one joint at a time: log π_k + Σ_j log vMF(h_j; μ_j^k, κ_j^k) for every
  // cluster (`terms` has clusters() values), log vMF of one bone in one cluster, and the energy
  // -log Σ_k exp(terms_k) of such terms. EnergyOfFeature(h) == EnergyOfClusterTerms(terms of h).
  void ClusterLogTerms(const BoneDirections& h, std::span<double> terms) const;
  double BoneLogDensity(int cluster, int bone, const Eigen::Vector3d& direction) const;
  static double EnergyOfClusterTerms(std::span<const double> terms);

  int clusters() const { return static_cast<int>(clusters_.size()); }
  const VmfPoseCluster& cluster(int k) const { return clusters_.at(static_cast<size_t>(k)); }
  // The cluster of each training skeleton, in the order given to Learn.
  const std::vector<int>& training_labels() const { return training_labels_; }

  // {"format": "posebench.vmf_pose_prior", "version": 1, "bones": [19 child joint names],
  // "clusters": [{"size": N_k, "mean_directions": [19 x [x, y, z]], "concentrations": [19]}],
  // "training_labels": [N]}; π_k is recomputed from the sizes. FromJson checks every field (unit
  // directions, finite positive κ, labels consistent with the sizes); errors are bad-input Errors
  // "<where>: <key>: <what>".
  core::Json ToJson() const;
  static VmfPosePrior FromJson(const core::Json& json, std::string_view where);

 private:
  VmfPosePrior(std::vector<VmfPoseCluster> clusters, std::vector<int> training_labels);

  std::vector<VmfPoseCluster> clusters_;
  std::vector<int> training_labels_;
  // Per cluster: κ_j μ_j for all bones (57 values, row-major like BoneDirections), and the
  // constant log π_k + Σ_j log C_3(κ_j), so that a cluster's term is constant + <κμ, h>.
  std::vector<BoneDirections> scaled_means_;
  std::vector<double> log_constants_;
};

// log C_3(κ) = log(κ / (4π sinh κ)), the vMF normaliser on S², stable for small and large κ.
double VmfLogNormalizer(double kappa);

}  // namespace posebench::fitting
