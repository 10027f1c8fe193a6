// The pose-correction framework of "Regularity Guaranteed Human Pose Correction" shared by
// rfr_correction, vmf_correction and gdpm_correction: a regression forest on the skeleton feature
// h(E) (Eq. 1) predicting the scale-normalised bias (G - E) / s(E) (Eq. 4, Shen et al.'s
// normalisation), the mapping energy E_m of its T votes (Eq. 5-6), an optional pose prior E_r
// (Eq. 13) weighted by lambda (Eq. 3 / 15), and coordinate descent (Eq. 16) from
// C^0 = E + mean vote. The caller promises skeletons in the canonical 20-joint order, metres.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/json.h"
#include "forest/features.h"
#include "forest/forest.h"
#include "forest/train_options.h"
#include "methods/internal/correction_pairs.h"

namespace posebench::methods {

using CorrectionSkeleton = internal::CorrectionSkeleton;  // 20 x 3, camera-frame metres.
inline constexpr int kCorrectionFeatureDims = 57;         // h(E) without the root (Eq. 1).
inline constexpr int kCorrectionTargetDims = 60;          // Delta over 20 joints x 3.

struct PoseCorrectionOptions {
  // Regression forest (Shen et al. 2012: T = 50). Trees are bagged (bootstrap) and draw
  // candidate_features of the 57 feature dimensions per node.
  int num_trees = 50;
  int max_depth = 12;
  int min_samples_leaf = 5;
  int candidate_features = 20;
  int candidate_thresholds = 16;
  bool bootstrap = true;
  uint64_t seed = 1;
  // Energy (§5: sigma = 0.01 m, lambda = 1.0, xi = 0.001).
  double sigma_m = 0.01;  // Bandwidth of Eq. 5 on the bias in metres (s * f_t).
  double lambda = 1.0;    // Weight of E_r (Eq. 3); rfr_correction fixes it at 0.
  double xi = 0.001;      // Outer iterations stop when the energy changes by <= xi.
  int max_outer_iterations = 10;
  // Each 1-D search of Eq. 16 spans the trees' votes for that coordinate widened by
  // search_margin_sigmas * sigma_m: grid_points evenly spaced candidates, then golden-section
  // refine_iterations around the best.
  int grid_points = 9;
  int refine_iterations = 10;
  double search_margin_sigmas = 1.0;
  // vmf_correction only: clusters of the von Mises-Fisher prior (§5: K = 16).
  int clusters = 16;
};

// Which parameters a method exposes: every method the forest and descent ones, vmf_correction
// also `clusters`; rfr_correction has no `lambda`.
struct PoseCorrectionParamSet {
  bool lambda = true;
  bool clusters = false;
};

// Reads the options from a config map (unknown keys are left for the caller's RejectUnknownKeys)
// or from PoseCorrectionOptionsToJson's form; errors name "<source>: <key>".
PoseCorrectionOptions PoseCorrectionOptionsFromConfig(const core::ConfigNode& node,
                                                      PoseCorrectionParamSet set);
PoseCorrectionOptions PoseCorrectionOptionsFromJson(const core::Json& params,
                                                    PoseCorrectionParamSet set,
                                                    std::string_view source_name);
core::Json PoseCorrectionOptionsToJson(const PoseCorrectionOptions& options,
                                       PoseCorrectionParamSet set);

// h(E) of Eq. 1 (fitting::SkeletonFeature) as 57 floats, bone after bone, written to `out`.
void CorrectionFeature(const CorrectionSkeleton& skeleton, std::span<float> out);

using CorrectionForest = forest::Forest<forest::AxisAlignedFeature::Params>;

// The individual's scale s(E) of the bias normalisation (fitting::SkeletonScale, the sum of the
// bone lengths), held to the range of the training individuals' true scales s(G). An estimator
// that fails on a frame can return a skeleton metres across; unclamped, s(E) would stretch every
// tree's vote (learned at human scale) by the same factor and move C^0 kilometres away. Clamped,
// such an ES is corrected by at most the largest bias a real individual has.
struct CorrectionScale {
  double min_m = 1e-9;
  double max_m = 1e9;
  // s(E) clamped to [min_m, max_m].
  double Of(const CorrectionSkeleton& estimate) const;
  // min and max of s(G) over the training ground truth (finite, positive); a bad-input Error for
  // none.
  static CorrectionScale Learn(std::span<const CorrectionSkeleton> ground_truth);
};

// Trains the bias forest f on pairs (E_i, G_i): features h(E_i), targets (G_i - E_i) / s(E_i)
// (Eq. 4) with s from `scale`, variance objective, mean-vector leaves. Deterministic for any
// thread count.
CorrectionForest TrainCorrectionForest(std::span<const CorrectionSkeleton> estimates,
                                       std::span<const CorrectionSkeleton> ground_truth,
                                       const CorrectionScale& scale,
                                       const PoseCorrectionOptions& options,
                                       forest::TrainSummary* summary = nullptr);

// The regularisation energy E_r(C) of Eq. 13 (or a Gaussian pairwise prior's). Thread-safe; the
// descent asks an Evaluator, one per skeleton, for E_r while one joint moves, so that a prior can
// update only the bones touching that joint.
class CorrectionPrior {
 public:
  class Evaluator {
   public:
    virtual ~Evaluator() = default;
    // The skeleton the next calls start from.
    virtual void Reset(const CorrectionSkeleton& corrected) = 0;
    // E_r of that skeleton with `joint` at `position`.
    virtual double EnergyWithJoint(int joint, const Eigen::Vector3d& position) = 0;
  };
  virtual ~CorrectionPrior() = default;
  // `scale_m` is the individual's scale, CorrectionScale::Of the ES being corrected (a prior of
  // bone offsets needs it; one of bone directions does not).
  virtual double Energy(const CorrectionSkeleton& corrected, double scale_m) const = 0;
  virtual std::unique_ptr<Evaluator> MakeEvaluator(double scale_m) const = 0;
};

struct CorrectionResult {
  CorrectionSkeleton corrected;
  CorrectionSkeleton initial;  // C^0 = E + s(E) * mean_t f_t(h(E)), s from CorrectionScale.
  double energy = 0.0;         // E(C) of Eq. 3 at `corrected`.
  int outer_iterations = 0;
  bool converged = false;  // |E(C^{k-1}) - E(C^k)| <= xi within max_outer_iterations.
};

// Minimises E(C; E) = E_m + lambda E_r (Eq. 15) by coordinate descent (Eq. 16) for one finite
// ES. `prior` may be null only when options.lambda == 0 (then E_r is never evaluated).
CorrectionResult CorrectSkeleton(const CorrectionForest& forest, const CorrectionScale& scale,
                                 const CorrectionPrior* prior, const PoseCorrectionOptions& options,
                                 const CorrectionSkeleton& estimate);

// The mapping energy E_m(C; E) of Eq. 5-6 alone, from scratch (tests check the descent's
// incremental form against it).
double MappingEnergy(const CorrectionForest& forest, const CorrectionScale& scale,
                     const PoseCorrectionOptions& options, const CorrectionSkeleton& estimate,
                     const CorrectionSkeleton& corrected);

}  // namespace posebench::methods
