#include "methods/correspondence_fit.h"

#include <array>
#include <limits>
#include <map>

#include "bodymodels/body_model.h"
#include "bodymodels/capsule_body.h"
#include "core/error.h"
#include "core/json_params.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "fitting/fit_body.h"
#include "fitting/fit_pose.h"
#include "fitting/pose_prior.h"
#include "forest/model_file.h"
#include "methods/canonical_body.h"
#include "methods/internal/correspondence_forest.h"
#include "methods/internal/human_frames.h"
#include "methods/mean_pose.h"
#include "metrics/prediction_files.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

constexpr int kJoints = 20;
static_assert(CorrespondenceFitOptions{}.min_correspondences == fitting::kPoseDegreesOfFreedom);
static_assert(CorrespondenceFitOptions{}.max_correspondences ==
              fitting::FitOptions{}.max_correspondences);
constexpr std::array<std::string_view, 5> kFitKeys = {"icp_iterations", "fit_max_iterations",
                                                      "prior_weight", "max_correspondences",
                                                      "min_correspondences"};

template <typename Params>
CorrespondenceFitOptions ReadFitOptions(const Params& node) {
  CorrespondenceFitOptions o;
  o.icp_iterations = node.template GetInRange<int>("icp_iterations", o.icp_iterations, 0, 100);
  o.fit_max_iterations =
      node.template GetInRange<int>("fit_max_iterations", o.fit_max_iterations, 1, 100000);
  o.prior_weight = node.template GetInRange<double>("prior_weight", o.prior_weight, 0.0, 1e6);
  o.max_correspondences =
      node.template GetInRange<int>("max_correspondences", o.max_correspondences, 0, 1 << 24);
  o.min_correspondences = node.template GetInRange<int>(
      "min_correspondences", o.min_correspondences, fitting::kPoseDegreesOfFreedom, 1 << 24);
  return o;
}

core::Json FitOptionsJson(const CorrespondenceFitOptions& o) {
  return {{"icp_iterations", o.icp_iterations},
          {"fit_max_iterations", o.fit_max_iterations},
          {"prior_weight", o.prior_weight},
          {"max_correspondences", o.max_correspondences},
          {"min_correspondences", o.min_correspondences}};
}

// Resolved params: the forest's keys and the fit's, side by side.
struct ResolvedOptions {
  CorrespondenceForestOptions forest;
  CorrespondenceFitOptions fit;
};

ResolvedOptions OptionsFromJson(const core::Json& params, const std::string& where) {
  if (!params.is_object()) throw core::Error::BadInput(where, "params must be a map");
  core::Json forest = params, fit = core::Json::object();
  for (const std::string_view key : kFitKeys) {
    if (const auto it = forest.find(key); it != forest.end()) {
      fit[std::string(key)] = *it;
      forest.erase(it);
    }
  }
  ResolvedOptions options;
  options.forest = CorrespondenceForestOptionsFromJson(forest, where);
  const core::JsonParams reader(fit, where);
  options.fit = ReadFitOptions(reader);
  reader.RejectUnknownKeys();
  return options;
}

bodymodels::BodyModel FitBodyModel(const std::string& name) {
  return name == "capsule" ? bodymodels::MakeCapsuleBody() : bodymodels::LoadMakeHumanBody();
}

struct FitModel {
  CorrespondenceForestModel forest;
  fitting::GaussianPosePrior prior = fitting::GaussianPosePrior::Isotropic(1.0);
  std::array<Eigen::Vector3d, kJoints> fallback_offsets_m;
  CorrespondenceFitOptions fit;
};

FitModel LoadFitModel(const std::filesystem::path& path, CorrespondenceObjective objective) {
  const std::string name = core::StrCat(CorrespondenceMethodName(objective), "_fit");
  const std::string format = core::StrCat("posebench.", name);
  const std::string where = path.string();
  forest::Forest<forest::DepthComparisonFeature::Params> forest =
      LoadCorrespondenceForest(path, objective);
  const core::Json meta = core::ParseJson(forest.metadata, where);
  // Copies, not get<>() through the object: gcc 12 warns of a null dereference otherwise.
  if (!meta.is_object() || meta.value("format", core::Json()) != core::Json(format))
    throw core::Error::BadInput(where, core::StrCat("not a ", name, " model (metadata format)"));
  const core::Json version = meta.value("version", core::Json(0));
  if (version != core::Json(kCorrespondenceFitModelVersion))
    throw core::Error::BadInput(where, core::StrCat(name, " model version ", version.dump(),
                                                    ", expected ", kCorrespondenceFitModelVersion));
  for (const char* key : {"forest", "prior", "fallback_offsets_m", "fit"})
    if (!meta.contains(key)) throw core::Error::BadInput(where, core::StrCat("metadata: no ", key));
  FitModel model;
  model.forest =
      CorrespondenceForestModelFromForest(std::move(forest), objective, meta.at("forest"), where);
  model.prior = fitting::GaussianPosePrior::FromJson(meta.at("prior"),
                                                     core::StrCat(where, ": metadata prior"));
  const core::Json& rows = meta.at("fallback_offsets_m");
  if (!rows.is_array() || rows.size() != kJoints)
    throw core::Error::BadInput(where, "metadata: fallback_offsets_m must list 20 joints");
  for (int j = 0; j < kJoints; ++j) {
    const core::Json& row = rows[static_cast<size_t>(j)];
    if (!row.is_array() || row.size() != 3 || !row[0].is_number() || !row[1].is_number() ||
        !row[2].is_number())
      throw core::Error::BadInput(
          where, core::StrCat("metadata: fallback_offsets_m[", j, "] must be [x, y, z]"));
    model.fallback_offsets_m[static_cast<size_t>(j)] = {row[0].get<double>(), row[1].get<double>(),
                                                        row[2].get<double>()};
  }
  const core::JsonParams reader(meta.at("fit"), core::StrCat(where, ": metadata fit"));
  model.fit = ReadFitOptions(reader);
  reader.RejectUnknownKeys();
  return model;
}

class CorrespondenceFitMethod final : public Method {
 public:
  explicit CorrespondenceFitMethod(CorrespondenceObjective objective)
      : objective_(objective),
        name_(core::StrCat(CorrespondenceMethodName(objective), "_fit")),
        format_(core::StrCat("posebench.", name_)) {}

  std::string_view name() const override { return name_; }
  std::vector<std::string> tasks() const override { return {"human_joints"}; }
  std::string_view summary() const override {
    return objective_ == CorrespondenceObjective::kMsig
               ? "MSIG paper: msig_corr correspondences, body model fitted by L-BFGS (Eq. 22) "
                 "and articulated ICP"
               : "MSIG paper: vitruvian_parts correspondences, body model fitted by L-BFGS "
                 "(Eq. 22) and articulated ICP";
  }
  core::Json ResolveParams(const core::ConfigNode& params) const override {
    core::Json json =
        CorrespondenceForestOptionsToJson(CorrespondenceForestOptionsFromConfig(params));
    const core::Json fit = FitOptionsJson(ReadFitOptions(params));
    for (const auto& [key, value] : fit.items()) json[key] = value;
    return json;
  }

  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override {
    RequireInputs(*this, inputs, true, model_path.string());
    const auto start = core::SteadyClock::now();
    const ResolvedOptions options = OptionsFromJson(params, core::StrCat(name_, " params"));
    const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
    const auto body = CanonicalBody::ForDataset(dataset_dir);
    internal::CorrespondenceTrainReport report;
    CorrespondenceForestModel model =
        internal::TrainCorrespondenceForest(data, *body, objective_, options.forest, &report);
    // The prior (MSIG Eq. 20) from the training poses.
    std::vector<std::vector<double>> thetas;
    for (int64_t f = 0; f < data.frames(); ++f)
      thetas.push_back(data.Read(f, {.depth = false, .parts = false, .mask = false}).theta);
    const fitting::GaussianPosePrior prior = fitting::GaussianPosePrior::Learn(thetas);
    const MeanJointOffsets fallback = TrainMeanJointOffsets(dataset_dir);
    core::Json offsets = core::Json::array();
    for (const Eigen::Vector3d& v : fallback.offsets_m) offsets.push_back({v.x(), v.y(), v.z()});
    const core::Json meta = {{"format", format_},
                             {"version", kCorrespondenceFitModelVersion},
                             {"forest", core::ParseJson(model.forest.metadata, "forest metadata")},
                             {"prior", prior.ToJson()},
                             {"fallback_offsets_m", offsets},
                             {"fit", FitOptionsJson(options.fit)}};
    model.forest.metadata = meta.dump();
    forest::SaveForest(model_path, model.forest);
    TrainSummary summary;
    summary.elapsed_s = core::SecondsSince(start);
    summary.train_frames = data.frames();
    summary.details = {{"forest_nodes", report.structure.num_nodes},
                       {"forest_train_s", report.structure.elapsed_s},
                       {"repopulate_s", report.repopulate_s},
                       {"prior_poses", thetas.size()}};
    return summary;
  }

  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override {
    RequireTask(*this, task);
    RequireInputs(*this, inputs, false, predictions_path.string());
    const auto start = core::SteadyClock::now();
    const CorrespondenceFitter fitter = CorrespondenceFitter::Load(model_path, objective_);
    const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
    const int64_t frames = data.frames();
    std::vector<metrics::JointPredictionFrame> predicted(static_cast<size_t>(frames));
    std::vector<fitting::FitStatus> status(static_cast<size_t>(frames));
    core::ParallelFor(0, frames, 1, [&](int64_t b, int64_t e) {
      for (int64_t f = b; f < e; ++f) {
        const CorrespondenceFitter::FrameFit fit =
            fitter.Fit(data.Read(f, {.depth = true, .parts = false, .mask = true}));
        status[static_cast<size_t>(f)] = fit.fit.summary.status;
        metrics::JointSet& joints = predicted[static_cast<size_t>(f)].joints;
        joints = metrics::JointSet::Constant(kJoints, 3, std::numeric_limits<double>::quiet_NaN());
        if (fit.has_joints)
          for (int j = 0; j < kJoints; ++j)
            joints.row(j) = fit.joints_m[static_cast<size_t>(j)].transpose();
      }
    });
    std::map<int64_t, metrics::JointPredictionFrame> file;
    std::map<std::string, int> counts;
    for (int64_t f = 0; f < frames; ++f) {
      file[f] = std::move(predicted[static_cast<size_t>(f)]);
      ++counts[std::string(fitting::FitStatusName(status[static_cast<size_t>(f)]))];
    }
    metrics::WriteJointPredictions(predictions_path, file);
    std::string tally;
    for (const auto& [name, n] : counts) tally += core::StrCat(" ", name, " ", n);
    core::LogInfo(name_, ": fitted ", frames, " frame(s) in ", core::SecondsSince(start),
                  " s; status:", tally);
    return {core::SecondsSince(start), frames};
  }

 private:
  CorrespondenceObjective objective_;
  std::string name_;
  std::string format_;
};

}  // namespace

struct CorrespondenceFitter::State {
  FitModel model;
  std::unique_ptr<const bodymodels::BodyModel> body_model;
  std::unique_ptr<const fitting::FitBody> body;
  fitting::FitOptions options;
};

CorrespondenceFitter::CorrespondenceFitter(std::shared_ptr<const State> state)
    : state_(std::move(state)) {}

CorrespondenceFitter CorrespondenceFitter::Load(const std::filesystem::path& path,
                                                CorrespondenceObjective objective) {
  auto state = std::make_shared<State>();
  state->model = LoadFitModel(path, objective);
  const CorrespondenceForestModel& forest = state->model.forest;
  state->body_model = std::make_unique<const bodymodels::BodyModel>(FitBodyModel(forest.body));
  if (state->body_model->rest_mesh.num_vertices() != forest.body_vertices)
    throw core::Error::BadInput(
        path.string(),
        core::StrCat("trained on a ", forest.body, " body of ", forest.body_vertices,
                     " vertices, this one has ", state->body_model->rest_mesh.num_vertices()));
  state->body = std::make_unique<const fitting::FitBody>(*state->body_model);
  const CorrespondenceFitOptions& fit = state->model.fit;
  state->options.icp_iterations = fit.icp_iterations;
  state->options.max_iterations = fit.fit_max_iterations;
  state->options.prior_weight = fit.prior_weight;
  state->options.max_correspondences = fit.max_correspondences;
  state->options.min_correspondences = fit.min_correspondences;
  return CorrespondenceFitter(std::move(state));
}

const bodymodels::BodyModel& CorrespondenceFitter::body() const {
  return *state_->body_model;
}

CorrespondenceFitter::FrameFit CorrespondenceFitter::Fit(const scenes::HumanFrame& frame) const {
  const FitModel& model = state_->model;
  FrameFit out;
  const internal::Foreground fg = internal::ExtractForeground(frame);
  out.correspondences = PredictFrameCorrespondences(model.forest, frame);
  std::vector<fitting::Correspondence> correspondences;
  correspondences.reserve(out.correspondences.size());
  for (const PixelCorrespondence& c : out.correspondences)
    correspondences.push_back({c.point_m, c.vertex, static_cast<double>(c.confidence)});
  out.fit =
      fitting::FitPose(*state_->body, correspondences, model.prior, state_->options, fg.points_m);
  out.fitted = out.fit.summary.status == fitting::FitStatus::kConverged ||
               out.fit.summary.status == fitting::FitStatus::kMaxIterations;
  if (out.fitted) {
    out.joints_m = out.fit.joints_m;
    out.has_joints = true;
    return out;
  }
  // Not fitted: the training set's mean skeleton at the foreground centroid.
  Eigen::Vector3d c;
  if (!internal::ForegroundCentroid(fg, &c)) return out;  // Nothing seen: nothing predicted.
  for (int j = 0; j < kJoints; ++j)
    out.joints_m[static_cast<size_t>(j)] = c + model.fallback_offsets_m[static_cast<size_t>(j)];
  out.has_joints = true;
  return out;
}

std::unique_ptr<Method> MakeCorrespondenceFitMethod(CorrespondenceObjective objective) {
  return std::make_unique<CorrespondenceFitMethod>(objective);
}

}  // namespace posebench::methods
