// `posebench bench stereo --json FILE`: the prediction speed of the stereo paper's pipeline
// ("Human Pose Estimation in Stereo Images", which reports 35 frames/s) as frames per second on
// `--threads` threads (default 2), frames in parallel. stereo_grid_fps times the whole per-frame
// pipeline of `stereo_grid` on frames already in memory: the foreground and its points, the grid
// feature (Eq. 1), the orientation forest (§3.3), the top clusters' pose forests (§3.4) and the
// per-joint mean shift (§3.5). *_fps_with_io time `posebench predict` as it runs (model loading,
// frame reading, the prediction file) for stereo_grid and stereo_depthcmp alike; the
// stereo_depthcmp pipeline has no entry point of its own, so its stereo_depthcmp_fps is its
// with-I/O time less the separately timed model loading and frame reading, and stereo_grid's is
// given the same way beside it, so that the two compare like for like. The data is the quick
// human_stereo config (320 x 240) on a split of its own, both methods trained once with modest
// settings (reported, with the training times).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "benchmarks/tasks.h"
#include "cli/bench.h"
#include "cli/cli.h"
#include "cli/validators.h"
#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "methods/method.h"
#include "methods/stereo_depthcmp.h"
#include "methods/stereo_grid.h"
#include "scenes/human_dataset.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kConfig = "scenes/configs/human_stereo_quick.yaml";
// Training frames from body shapes 0-11 and the first 80% of every clip, test frames from shapes
// 12-14 and the rest: no body and pose on both sides.
const std::vector<std::string> kTrainSet = {"body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]",
                                            "pose.frame_range=[0, 0.8]", "seed=501"};
const std::vector<std::string> kTestSet = {"body.shapes=[12, 13, 14]", "pose.frame_range=[0.8, 1]",
                                           "seed=502"};

// Modest training (the paper's K = 10 and 5 trees a forest, fewer k-means restarts); the
// prediction settings (predict_pixels, top_clusters, vote_bandwidth_m) stay the defaults, since
// they set the cost timed.
constexpr std::string_view kDefaultParams =
    "{num_clusters: 10, kmeans_restarts: 20, stage1_trees: 5, stage1_depth: 20, stage2_trees: 5, "
    "stage2_depth: 20}";
// stereo_depthcmp's own candidates, fewer than §4.2's 500 to keep its training short; they do not
// change the cost of a prediction.
constexpr int kDepthCmpCandidates = 100;

struct BenchStereoArgs {
  std::string json;
  int64_t frames = 100;
  int64_t train_frames = 200;
  int threads = 2;
  int passes = 3;
  std::string params = std::string(kDefaultParams);
  std::vector<std::string> set;  // Dataset overrides on both sides (smaller scales).
};

std::vector<std::string> Overrides(const BenchStereoArgs& args, bool train) {
  std::vector<std::string> set = train ? kTrainSet : kTestSet;
  set.insert(set.end(), args.set.begin(), args.set.end());
  return set;
}

double Fps(int64_t frames, double seconds) {
  return seconds > 0.0 ? static_cast<double>(frames) / seconds : 0.0;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// Every frame's sensor buffers in memory, read in parallel; the seconds it took in `*seconds`.
std::vector<scenes::HumanFrame> ReadFrames(const scenes::HumanDataset& data, double* seconds) {
  std::vector<scenes::HumanFrame> frames(static_cast<size_t>(data.frames()));
  const auto start = core::SteadyClock::now();
  core::ParallelFor(0, data.frames(), 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f)
      frames[static_cast<size_t>(f)] = data.Read(f, {.depth = true, .parts = false, .mask = true});
  });
  *seconds = core::SecondsSince(start);
  return frames;
}

// The seconds of one pass of stereo_grid's per-frame pipeline over `frames`, frames in parallel
// as its Predict runs them.
double TimeGridPipeline(const methods::StereoGridModel& model,
                        const std::vector<scenes::HumanFrame>& frames, uint64_t seed) {
  std::vector<methods::StereoGridFrame> out(frames.size());
  const auto start = core::SteadyClock::now();
  core::ParallelFor(0, static_cast<int64_t>(frames.size()), 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f)
      out[static_cast<size_t>(f)] =
          methods::PredictStereoGridFrame(model, frames[static_cast<size_t>(f)], seed);
  });
  return core::SecondsSince(start);
}

// The fraction of joints within 10 cm, a check that the models work.
double JointAccuracy(const fs::path& test, const fs::path& predictions) {
  return benchmarks::EvaluateTask("human_joints", test, predictions)
      .metrics.at("joint_acc@0.10")
      .value;
}

int RunBenchStereo(const BenchStereoArgs& args) {
  const methods::Method& grid = methods::FindMethod("stereo_grid");
  const methods::Method& depthcmp = methods::FindMethod("stereo_depthcmp");
  const core::Json grid_params = methods::ResolveParamsFromText(grid, args.params, "--params");
  // The same settings (but the grid search, which it refuses) and its own candidate count.
  core::Json depthcmp_text = grid_params;
  depthcmp_text.erase("grid_search_max");
  depthcmp_text["depth_candidate_features"] = kDepthCmpCandidates;
  const core::Json depthcmp_params =
      methods::ResolveParamsFromText(depthcmp, depthcmp_text.dump(), "--params");

  const int threads_before = core::DefaultThreadCount();
  core::SetDefaultThreadCount(args.threads);
  core::ScopedTempDir temp("posebench-bench-stereo");
  const fs::path train = GenerateBenchDataset(kConfig, Overrides(args, true), "bench stereo",
                                              args.train_frames, temp.path() / "train");
  const fs::path test = GenerateBenchDataset(kConfig, Overrides(args, false), "bench stereo",
                                             args.frames, temp.path() / "test");
  const scenes::HumanDataset data = scenes::HumanDataset::Open(test);

  std::string sets;
  for (const std::string& s : args.set) sets = core::StrCat(sets, " --set ", core::ShellQuote(s));
  core::Json results = {
      {"benchmark", "stereo"},
      {"command",
       core::StrCat("posebench bench stereo --frames ", args.frames, " --train-frames ",
                    args.train_frames, " --threads ", args.threads, " --passes ", args.passes,
                    " --params ", core::ShellQuote(args.params), sets, " --json ", args.json)},
      {"frames", args.frames},
      {"train_frames", args.train_frames},
      {"threads", args.threads},
      {"passes", args.passes},
      {"resolution", {{"width", data.width()}, {"height", data.height()}}},
      {"paper_fps", 35},
      {"target_fps", 100},
      {"data",
       {{"config", kConfig},
        {"train_set", Overrides(args, true)},
        {"test_set", Overrides(args, false)},
        {"split",
         "training frames from body shapes 0-11 and the first 80% of every clip, test frames "
         "from shapes 12-14 and the rest"}}}};

  // Training, once per method.
  core::Json per_method = core::Json::object();
  const struct {
    const methods::Method* method;
    const core::Json* params;
  } trained_methods[] = {{&grid, &grid_params}, {&depthcmp, &depthcmp_params}};
  for (const auto& [method, params] : trained_methods) {
    const fs::path model = temp.path() / core::StrCat(method->name(), ".model");
    const methods::TrainSummary trained = method->Train(train, *params, model, {});
    core::LogInfo("bench stereo: ", method->name(), " trained in ", trained.elapsed_s, " s");
    per_method[method->name()] = {
        {"params", *params}, {"train_s", trained.elapsed_s}, {"train_details", trained.details}};
  }

  // The pieces of I/O around a prediction, timed alone.
  double read_s = 0.0;
  const std::vector<scenes::HumanFrame> frames = ReadFrames(data, &read_s);
  const fs::path grid_model = temp.path() / "stereo_grid.model";
  const fs::path depthcmp_model = temp.path() / "stereo_depthcmp.model";
  auto start = core::SteadyClock::now();
  const methods::StereoGridModel loaded = methods::LoadStereoGridModel(grid_model);
  const double grid_load_s = core::SecondsSince(start);
  start = core::SteadyClock::now();
  methods::LoadStereoDepthCmpModel(depthcmp_model);
  const double depthcmp_load_s = core::SecondsSince(start);
  per_method["stereo_grid"]["load_s"] = grid_load_s;
  per_method["stereo_depthcmp"]["load_s"] = depthcmp_load_s;
  results["read_frames_s"] = read_s;
  results["read_fps"] = Fps(args.frames, read_s);

  // The pipeline alone, the median of the passes.
  const uint64_t seed = data.dataset().manifest().seed;
  std::vector<double> pass_fps;
  for (int p = 0; p < args.passes; ++p)
    pass_fps.push_back(Fps(args.frames, TimeGridPipeline(loaded, frames, seed)));
  results["stereo_grid_fps"] = Median(pass_fps);
  results["stereo_grid_pass_fps"] = pass_fps;
  core::LogInfo("bench stereo: stereo_grid pipeline ", Median(pass_fps), " frames/s on ",
                args.threads, " threads");

  // Predict as `posebench predict` runs it, each method the same number of times.
  for (const auto& [method, params] : trained_methods) {
    const std::string name(method->name());
    const fs::path model = name == "stereo_grid" ? grid_model : depthcmp_model;
    const fs::path predictions = temp.path() / core::StrCat(name, ".jsonl");
    std::vector<double> seconds;
    for (int p = 0; p < args.passes; ++p)
      seconds.push_back(method->Predict(model, test, predictions, "human_joints", {}).elapsed_s);
    const double with_io_s = Median(seconds);
    const double load_s = per_method[name]["load_s"].get<double>();
    const double pipeline_s = with_io_s - load_s - read_s;
    core::Json& m = per_method[name];
    m["predict_with_io_s"] = with_io_s;
    m["fps_with_io"] = Fps(args.frames, with_io_s);
    m["fps_less_io"] = Fps(args.frames, pipeline_s);
    m["joint_acc@0.10"] = JointAccuracy(test, predictions);
    results[core::StrCat(name, "_fps_with_io")] = m["fps_with_io"];
    core::LogInfo("bench stereo: ", name, " ", m["fps_with_io"].get<double>(),
                  " frames/s with I/O, ", m["fps_less_io"].get<double>(),
                  " less I/O; joint_acc@0.10 ", m["joint_acc@0.10"].get<double>());
  }
  results["stereo_depthcmp_fps"] = per_method["stereo_depthcmp"]["fps_less_io"];
  results["stereo_grid_fps_less_io"] = per_method["stereo_grid"]["fps_less_io"];
  const double depthcmp_with_io = per_method["stereo_depthcmp"]["fps_with_io"].get<double>();
  const double depthcmp_less_io = per_method["stereo_depthcmp"]["fps_less_io"].get<double>();
  results["ratios"] = {
      {"threads", args.threads},
      {"grid_over_depthcmp_with_io",
       depthcmp_with_io > 0.0 ? results["stereo_grid_fps_with_io"].get<double>() / depthcmp_with_io
                              : 0.0},
      {"grid_over_depthcmp_less_io",
       depthcmp_less_io > 0.0 ? results["stereo_grid_fps_less_io"].get<double>() / depthcmp_less_io
                              : 0.0},
      {"grid_over_paper", results["stereo_grid_fps"].get<double>() / 35.0}};
  results["definitions"] = {
      {"stereo_grid_fps",
       "stereo_grid's per-frame pipeline on frames in memory (foreground, grid feature, "
       "orientation forest, pose forests, mean shift), median of the passes"},
      {"fps_with_io",
       "posebench predict as it runs: model loading, frame reading, prediction "
       "file; median of the passes"},
      {"fps_less_io", "the with-I/O time less the model loading and frame reading timed alone"},
      {"stereo_depthcmp_fps", "stereo_depthcmp's fps_less_io"}};
  results["methods"] = per_method;
  core::SetDefaultThreadCount(threads_before);
  WriteBenchJson(args.json, results);
  std::cout << results.dump(2) << '\n';
  return 0;
}

void AddBenchStereoCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
  CLI::App* command = BenchCommand(app)->add_subcommand(
      "stereo",
      "Stereo pose prediction speed (frames/s, 2 threads): stereo_grid's pipeline and "
      "stereo_depthcmp");
  auto args = std::make_shared<BenchStereoArgs>();
  command->add_option("--json", args->json, "Results file")->required();
  command->add_option("--frames", args->frames, "Test frames to predict")
      ->capture_default_str()
      ->check(PositiveNumber());
  command->add_option("--train-frames", args->train_frames, "Training frames")
      ->capture_default_str()
      ->check(PositiveNumber());
  command->add_option("--threads", args->threads, "Threads of the prediction (and training)")
      ->capture_default_str()
      ->check(PositiveNumber());
  command->add_option("--passes", args->passes, "Timed passes over the test frames (median)")
      ->capture_default_str()
      ->check(PositiveNumber());
  command
      ->add_option("--params", args->params,
                   "stereo_grid parameters as a YAML flow map, shared by stereo_depthcmp")
      ->capture_default_str();
  command->add_option("--set", args->set,
                      "KEY=VALUE override of the dataset config, both sides (repeatable)");
  registry.Add(command, [args] { return RunBenchStereo(*args); });
}

POSEBENCH_REGISTER_COMMAND(95, AddBenchStereoCommand);

}  // namespace
}  // namespace posebench::cli
