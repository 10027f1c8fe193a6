#include "methods/correction_methods.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/objectives.h"
#include "methods/internal/correction_io.h"
#include "methods/internal/correction_pairs.h"
#include "methods/internal/correction_priors.h"
#include "methods/pose_correction.h"
#include "metrics/prediction_files.h"

namespace posebench::methods {
namespace {

using Params = forest::AxisAlignedFeature::Params;

std::string_view MethodName(CorrectionPriorKind prior) {
  switch (prior) {
    case CorrectionPriorKind::kNone:
      return "rfr_correction";
    case CorrectionPriorKind::kVmf:
      return "vmf_correction";
    case CorrectionPriorKind::kGaussian:
      return "gdpm_correction";
  }
  return "";
}

PoseCorrectionParamSet ParamSetOf(CorrectionPriorKind prior) {
  return {.lambda = prior != CorrectionPriorKind::kNone,
          .clusters = prior == CorrectionPriorKind::kVmf};
}

forest::ForestTags CorrectionForestTags() {
  return {forest::AxisAlignedFeature::kTag, forest::VarianceObjective::kTag,
          forest::MeanVectorLeaf::kTag};
}

struct LoadedCorrectionModel {
  CorrectionForest forest;
  CorrectionScale scale;
  PoseCorrectionOptions options;
  std::unique_ptr<CorrectionPrior> prior;
};

class PoseCorrectionMethod final : public Method {
 public:
  explicit PoseCorrectionMethod(CorrectionPriorKind prior)
      : prior_(prior), format_(core::StrCat("posebench.", MethodName(prior))) {}

  std::string_view name() const override { return MethodName(prior_); }
  std::vector<std::string> tasks() const override {
    return {"skeleton_correction", "human_joints"};
  }
  std::string_view summary() const override {
    switch (prior_) {
      case CorrectionPriorKind::kNone:
        return "Pose correction by random forest regression of the scale-normalised bias (Shen et "
               "al. 2012; E_m alone)";
      case CorrectionPriorKind::kVmf:
        return "Pose correction: forest bias energy + von Mises-Fisher pose prior, coordinate "
               "descent (Regularity Guaranteed Human Pose Correction)";
      case CorrectionPriorKind::kGaussian:
        return "Pose correction: forest bias energy + Gaussian pairwise pose prior (the GDPM "
               "baseline)";
    }
    return "";
  }
  core::Json ResolveParams(const core::ConfigNode& params) const override {
    return PoseCorrectionOptionsToJson(PoseCorrectionOptionsFromConfig(params, set()), set());
  }
  std::vector<MethodInput> inputs() const override {
    return {internal::CorrectionEstimatesInput()};
  }

  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override {
    RequireInputs(*this, inputs, true, model_path.string());
    const auto start = core::SteadyClock::now();
    const PoseCorrectionOptions options =
        PoseCorrectionOptionsFromJson(params, set(), core::StrCat(name(), " params"));
    const internal::CorrectionTrainingPairs pairs =
        internal::ReadNonEmptyTrainingPairs(dataset_dir, inputs.at("estimates"));
    forest::TrainSummary forest_summary;
    const CorrectionScale scale = CorrectionScale::Learn(pairs.ground_truth);
    int64_t clamped_scales = 0;
    for (const CorrectionSkeleton& es : pairs.estimates)
      if (scale.Of(es) != fitting::SkeletonScale(es)) ++clamped_scales;
    CorrectionForest forest =
        TrainCorrectionForest(pairs.estimates, pairs.ground_truth, scale, options, &forest_summary);
    core::Json prior_json = nullptr;
    if (prior_ == CorrectionPriorKind::kVmf) {
      fitting::VmfPriorOptions vmf;
      vmf.clusters = options.clusters;
      prior_json = fitting::VmfPosePrior::Learn(pairs.ground_truth, vmf).ToJson();
    } else if (prior_ == CorrectionPriorKind::kGaussian) {
      prior_json = fitting::GaussianPairwisePrior::Learn(pairs.ground_truth).ToJson();
    }
    const auto train_pairs = static_cast<int64_t>(pairs.estimates.size());
    forest.metadata = core::Json{
        {"format", format_},
        {"version", kPoseCorrectionModelVersion},
        {"params", PoseCorrectionOptionsToJson(options, set())},
        {"prior", prior_json},
        {"scale_range_m", {scale.min_m, scale.max_m}},
        {"train_pairs",
         train_pairs}}.dump();
    forest::SaveForest(model_path, forest);
    TrainSummary summary;
    summary.elapsed_s = core::SecondsSince(start);
    summary.train_frames = train_pairs;
    summary.details = {{"train_pairs", train_pairs},
                       {"skipped_missing_estimate", pairs.skipped_missing},
                       {"skipped_nonfinite_estimate", pairs.skipped_nonfinite},
                       {"scale_range_m", {scale.min_m, scale.max_m}},
                       {"estimates_scale_clamped", clamped_scales},
                       {"forest_nodes", forest_summary.num_nodes},
                       {"forest_leaves", forest_summary.num_leaves},
                       {"forest_depth", forest_summary.max_depth_reached},
                       {"forest_train_s", forest_summary.elapsed_s}};
    return summary;
  }

  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override {
    RequireTask(*this, task);
    RequireInputs(*this, inputs, false, predictions_path.string());
    const auto start = core::SteadyClock::now();
    const LoadedCorrectionModel model = Load(model_path);
    const int64_t frames = internal::CorrectionDatasetFrames(dataset_dir);
    const std::map<int64_t, CorrectionSkeleton> estimates =
        internal::ReadEstimateSkeletons(inputs.at("estimates"), frames, dataset_dir);
    // A frame whose ES has a null or non-finite joint is passed through unchanged.
    const double descent_s = internal::WriteCorrectedPredictions(
        estimates,
        [&](const CorrectionSkeleton& es) {
          return CorrectSkeleton(model.forest, model.scale, model.prior.get(), model.options, es)
              .corrected;
        },
        predictions_path);
    if (!estimates.empty())
      core::LogInfo(name(), ": ", estimates.size(), " skeletons corrected, ",
                    1000.0 * descent_s / static_cast<double>(estimates.size()), " ms each on ",
                    core::DefaultThreadCount(), " thread(s)");
    return {core::SecondsSince(start), frames};
  }

 private:
  PoseCorrectionParamSet set() const { return ParamSetOf(prior_); }

  LoadedCorrectionModel Load(const std::filesystem::path& path) const {
    const std::string where = path.string();
    LoadedCorrectionModel model;
    model.forest = forest::LoadForest<Params>(path, CorrectionForestTags(), [](const Params& p) {
      return p.index < static_cast<uint32_t>(kCorrectionFeatureDims);
    });
    if (model.forest.leaf_size != kCorrectionTargetDims)
      throw core::Error::BadInput(where, "leaves do not hold 60 bias values");
    const core::Json meta = core::ParseJson(model.forest.metadata, where);
    const std::string format = meta.is_object() ? meta.value("format", "") : "";
    if (format != format_)
      throw core::Error::BadInput(
          where, core::StrCat("not a ", name(), " model",
                              format.empty() ? "" : core::StrCat(" (it holds ", format, ")")));
    if (meta.value("version", 0) != kPoseCorrectionModelVersion)
      throw core::Error::BadInput(
          where, core::StrCat(name(), " model version ", meta.value("version", 0), ", expected ",
                              kPoseCorrectionModelVersion));
    if (!meta.contains("params") || !meta.contains("prior") || !meta.contains("scale_range_m"))
      throw core::Error::BadInput(where, "metadata: needs params, prior and scale_range_m");
    const core::Json& range = meta.at("scale_range_m");
    if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number() ||
        !(range[0].get<double>() > 0.0) || !(range[1].get<double>() >= range[0].get<double>()) ||
        !std::isfinite(range[1].get<double>()))
      throw core::Error::BadInput(where,
                                  "metadata: scale_range_m must be [min, max], 0 < min <= max");
    model.scale = {.min_m = range[0].get<double>(), .max_m = range[1].get<double>()};
    model.options =
        PoseCorrectionOptionsFromJson(meta.at("params"), set(), core::StrCat(where, ": params"));
    const std::string prior_where = core::StrCat(where, ": prior");
    if (prior_ == CorrectionPriorKind::kVmf)
      model.prior = std::make_unique<internal::VmfCorrectionPrior>(
          fitting::VmfPosePrior::FromJson(meta.at("prior"), prior_where));
    else if (prior_ == CorrectionPriorKind::kGaussian)
      model.prior = std::make_unique<internal::GaussianCorrectionPrior>(
          fitting::GaussianPairwisePrior::FromJson(meta.at("prior"), prior_where));
    return model;
  }

  CorrectionPriorKind prior_;
  std::string format_;
};

}  // namespace

std::unique_ptr<Method> MakePoseCorrectionMethod(CorrectionPriorKind prior) {
  return std::make_unique<PoseCorrectionMethod>(prior);
}

}  // namespace posebench::methods
