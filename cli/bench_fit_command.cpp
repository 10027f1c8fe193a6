// `posebench bench fit --json FILE`: the speed of body-model fitting (fitting/fit_pose.h) on
// rendered frames, 1 thread: L-BFGS on the frame's correspondences alone (fit_ms_per_frame) and
// with articulated ICP (fit_icp_ms_per_frame, 10 alternations), plus the training time of the
// MSIG correspondence forest over the PARTS one on the same data and settings
// (msig_over_parts_train_time). The correspondences are the frames' true ones (every foreground
// pixel with its rendered base-mesh vertex), so the timing measures the fitter and not a forest;
// the joint errors are reported beside it as a check that the fits converge.
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "benchmarks/suite.h"
#include "bodymodels/body_model.h"
#include "cli/bench.h"
#include "cli/cli.h"
#include "cli/validators.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "fitting/fit_body.h"
#include "fitting/fit_pose.h"
#include "fitting/pose_prior.h"
#include "methods/method.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"
#include "scenes/human_dataset.h"

#ifndef POSEBENCH_SOURCE_DIR
#define POSEBENCH_SOURCE_DIR ""
#endif

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

struct BenchFitArgs {
  std::string json;
  int64_t frames = 20;
  int64_t train_frames = 80;
  std::string forest_params;
  bool skip_forests = false;
};

// Small forests, so that the ratio is measured in a minute; --forest-params gives the suite's.
constexpr std::string_view kDefaultForestParams =
    "{num_trees: 1, max_depth: 12, pixels_per_image: 300, candidate_features: 100, "
    "candidate_thresholds: 16, repopulate_pixels_per_image: 300}";

// The quick human_depth config (320x240, MakeHuman, correspondences) with a split of its own:
// training frames from shapes 0-11 and the first 80% of every clip, test frames from shapes 12-14
// and the rest.
fs::path Generate(const fs::path& dir, bool train, int64_t frames) {
  return GenerateBenchDataset(
      "scenes/configs/human_depth_quick.yaml",
      train ? std::vector<std::string>{"body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]",
                                       "pose.frame_range=[0, 0.8]", "seed=301"}
            : std::vector<std::string>{"body.shapes=[12, 13, 14]", "pose.frame_range=[0.8, 1]",
                                       "seed=302"},
      "bench fit", frames, dir / (train ? "train" : "test"));
}

struct FrameInput {
  std::vector<fitting::Correspondence> correspondences;
  std::vector<Eigen::Vector3d> points_m;
  std::vector<Eigen::Vector3d> joints_m;
};

FrameInput ReadFrame(const scenes::HumanDataset& data, int64_t f) {
  const scenes::HumanFrame frame =
      data.Read(f, {.depth = true, .parts = false, .mask = true, .correspondences = true});
  FrameInput input;
  input.joints_m = frame.joints_camera_m;
  for (int y = 0; y < frame.depth_m.height(); ++y) {
    for (int x = 0; x < frame.depth_m.width(); ++x) {
      const float z = frame.depth_m(x, y);
      if (frame.mask(x, y) == 0 || !(z > 0.0f)) continue;
      const Eigen::Vector3d p = frame.camera.intrinsics.Unproject(Eigen::Vector2d(x, y), z);
      input.points_m.push_back(p);
      const uint32_t vertex = frame.vertex_index(x, y);
      if (vertex != scenes::kNoCorrespondence) input.correspondences.push_back({p, vertex, 1.0});
    }
  }
  return input;
}

// Mean joint distance (m) between a fit and the truth.
double MeanJointError(const fitting::FitResult& fit, const std::vector<Eigen::Vector3d>& truth) {
  double sum = 0.0;
  for (size_t j = 0; j < truth.size(); ++j) sum += (fit.joints_m[j] - truth[j]).norm();
  return sum / static_cast<double>(truth.size());
}

core::Json BenchFits(const fs::path& train, const fs::path& test) {
  const scenes::HumanDataset train_data = scenes::HumanDataset::Open(train);
  std::vector<std::vector<double>> thetas;
  for (int64_t f = 0; f < train_data.frames(); ++f)
    thetas.push_back(train_data.Read(f, {.depth = false, .parts = false, .mask = false}).theta);
  const fitting::GaussianPosePrior prior = fitting::GaussianPosePrior::Learn(thetas);
  const bodymodels::BodyModel model = bodymodels::LoadMakeHumanBody();
  const fitting::FitBody body(model);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(test);
  std::vector<FrameInput> frames;
  for (int64_t f = 0; f < data.frames(); ++f) frames.push_back(ReadFrame(data, f));

  core::Json out = core::Json::object();
  for (const int icp : {0, 10}) {
    fitting::FitOptions options;
    options.icp_iterations = icp;
    double seconds = 0.0, error_m = 0.0;
    int iterations = 0;
    core::Json statuses = core::Json::object();
    for (const FrameInput& frame : frames) {
      const auto start = core::SteadyClock::now();
      const fitting::FitResult fit =
          fitting::FitPose(body, frame.correspondences, prior, options, frame.points_m);
      seconds += core::SecondsSince(start);
      error_m += MeanJointError(fit, frame.joints_m);
      iterations += fit.summary.iterations;
      const std::string status(fitting::FitStatusName(fit.summary.status));
      statuses[status] = statuses.value(status, 0) + 1;
    }
    const double n = static_cast<double>(frames.size());
    const std::string key = icp == 0 ? "fit" : "fit_icp";
    out[key + "_ms_per_frame"] = 1000.0 * seconds / n;
    out[key + "_mean_joint_error_m"] = error_m / n;
    out[key + "_mean_lbfgs_iterations"] = iterations / n;
    out[key + "_status"] = statuses;
    core::LogInfo("bench fit: icp_iterations ", icp, ": ", 1000.0 * seconds / n,
                  " ms/frame, mean joint error ", error_m / n, " m");
  }
  size_t correspondences = 0;
  for (const FrameInput& frame : frames) correspondences += frame.correspondences.size();
  out["mean_correspondences_per_frame"] =
      static_cast<double>(correspondences) / static_cast<double>(frames.size());
  out["max_correspondences_used"] = fitting::FitOptions{}.max_correspondences;
  return out;
}

// Each forest's resolved parameters from the YAML text, checked before any work starts.
std::vector<std::pair<std::string, core::Json>> ForestParams(const std::string& yaml,
                                                             const std::string& source) {
  std::vector<std::pair<std::string, core::Json>> params;
  for (const char* name : {"vitruvian_parts", "msig_corr"})
    params.emplace_back(name,
                        methods::ResolveParamsFromText(methods::FindMethod(name), yaml, source));
  return params;
}

core::Json BenchForestTraining(const fs::path& train,
                               const std::vector<std::pair<std::string, core::Json>>& params,
                               const fs::path& work) {
  core::Json out = core::Json::object();
  std::map<std::string, double> seconds;
  for (const auto& [name, resolved] : params) {
    const methods::TrainSummary trained =
        methods::FindMethod(name).Train(train, resolved, work / core::StrCat(name, ".model"), {});
    seconds[name] = trained.elapsed_s;
    out[core::StrCat(name, "_train_s")] = trained.elapsed_s;
    out["forest_params"] = resolved;
    core::LogInfo("bench fit: ", name, " trained in ", trained.elapsed_s, " s");
  }
  const double parts_s = seconds.at("vitruvian_parts");
  out["msig_over_parts_train_time"] = parts_s > 0.0 ? seconds.at("msig_corr") / parts_s : 0.0;
  out["forest_threads"] = core::DefaultThreadCount();
  return out;
}

void AddBenchFitCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
  CLI::App* command = BenchCommand(app)->add_subcommand(
      "fit", "Body-model fitting speed on rendered frames (1 thread), and MSIG / PARTS training");
  auto args = std::make_shared<BenchFitArgs>();
  command->add_option("--json", args->json, "Results file")->required();
  command->add_option("--frames", args->frames, "Test frames to fit")->check(PositiveNumber());
  command
      ->add_option("--train-frames", args->train_frames,
                   "Training frames (the pose prior and the forests)")
      ->check(PositiveNumber());
  command->add_option("--forest-params", args->forest_params,
                      "YAML file of the forests' parameters (default: small forests)");
  command->add_flag("--skip-forests", args->skip_forests, "Time the fitter only");
  registry.Add(command, [args] {
    const std::string params_yaml = args->forest_params.empty()
                                        ? std::string(kDefaultForestParams)
                                        : core::ReadFileToString(args->forest_params);
    const auto forest_params = ForestParams(
        params_yaml, args->forest_params.empty() ? "--forest-params" : args->forest_params);
    core::ScopedTempDir temp("posebench-bench-fit");
    const fs::path train = Generate(temp.path(), true, args->train_frames);
    const fs::path test = Generate(temp.path(), false, args->frames);
    std::string invocation = core::StrCat("posebench bench fit --frames ", args->frames,
                                          " --train-frames ", args->train_frames);
    if (!args->forest_params.empty())
      invocation = core::StrCat(invocation, " --forest-params ", args->forest_params);
    if (args->skip_forests) invocation = core::StrCat(invocation, " --skip-forests");
    core::Json results = {{"benchmark", "fit"},
                          {"command", core::StrCat(invocation, " --json ", args->json)},
                          {"frames", args->frames},
                          {"train_frames", args->train_frames},
                          {"data",
                           "scenes/configs/human_depth_quick.yaml (320x240, MakeHuman); prior "
                           "and forests from shapes 0-11 and the first 80% of each clip, fits "
                           "of shapes 12-14 and the rest; the frames' true correspondences"}};
    {
      // The fitter is single threaded; one pool thread keeps anything around it so too.
      const int threads = core::DefaultThreadCount();
      core::SetDefaultThreadCount(1);
      results["fitting"] = BenchFits(train, test);
      core::SetDefaultThreadCount(threads);
    }
    results["fit_ms_per_frame"] = results["fitting"]["fit_ms_per_frame"];
    results["fit_icp_ms_per_frame"] = results["fitting"]["fit_icp_ms_per_frame"];
    results["fit_threads"] = 1;
    if (!args->skip_forests) {
      results["forests"] = BenchForestTraining(train, forest_params, temp.path());
      results["msig_over_parts_train_time"] = results["forests"]["msig_over_parts_train_time"];
    }
    WriteBenchJson(args->json, results);
    std::cout << results.dump(2) << '\n';
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(93, AddBenchFitCommand);

}  // namespace
}  // namespace posebench::cli
