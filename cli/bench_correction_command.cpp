// `posebench bench correction --json FILE`: the speed of pose correction (the pose-correction
// paper, Regularity Guaranteed Human Pose Correction: about 36 ms a frame for its coordinate
// descent, §4) on 1 thread, as milliseconds per test skeleton of each method's Predict
// (vmf_ms_per_skeleton, rfr_ms_per_skeleton, also ksys_nn and gdpm_correction): model loading,
// the forest, the descent and the prediction file, as `posebench predict` runs them. The data is
// the skeleton_pairs simulator's (scenes/configs/skeleton_pairs_quick.yaml) on a split of its own,
// as the pose_correction suite splits it: training pairs from body shapes 0-10 and the first 75%
// of every clip, test pairs from shapes 11-14 and the rest, so no sequence (body and camera)
// is on both sides. Each method trains with its default parameters (T = 50 trees); the msJE of
// each correction is reported beside its time as a check that the models work.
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
#include "methods/method.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kConfig = "scenes/configs/skeleton_pairs_quick.yaml";
// The sides of the split, as the pose_correction suite's pairs_train and pairs_test.
const std::vector<std::string> kCommon = {"motion.frame_stride=2", "motion.sequence_frames=30",
                                          "output.write_depth=false"};
const std::vector<std::string> kTrainSet = {"body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]",
                                            "motion.frame_range=[0, 0.75]", "seed=401"};
const std::vector<std::string> kTestSet = {"body.shapes=[11, 12, 13, 14]",
                                           "motion.frame_range=[0.75, 1]", "seed=402"};

// The methods timed, with the results key of each.
struct Timed {
  const char* method;
  const char* key;
};
constexpr Timed kMethods[] = {{"vmf_correction", "vmf"},
                              {"rfr_correction", "rfr"},
                              {"ksys_nn", "ksys"},
                              {"gdpm_correction", "gdpm"}};

struct BenchCorrectionArgs {
  std::string json;
  int64_t frames = 300;
  int64_t train_frames = 1200;
  int num_trees = 0;  // 0: each method's default.
};

std::vector<std::string> Overrides(bool train) {
  std::vector<std::string> set = kCommon;
  for (const std::string& s : train ? kTrainSet : kTestSet) set.push_back(s);
  return set;
}

// The simulator's estimates of `dataset` as a joint prediction file.
fs::path Estimates(const fs::path& model, const fs::path& dataset, const fs::path& out) {
  const methods::Method& simulator = methods::FindMethod("skeleton_simulator");
  simulator.Predict(model, dataset, out, simulator.task(), {});
  return out;
}

double MsJE(const fs::path& test, const fs::path& predictions) {
  return benchmarks::EvaluateTask("skeleton_correction", test, predictions)
      .metrics.at("msJE")
      .value;
}

int RunBenchCorrection(const BenchCorrectionArgs& args) {
  // Every method's parameters, checked before any work starts.
  std::vector<core::Json> params;
  for (const Timed& t : kMethods) {
    const methods::Method& method = methods::FindMethod(t.method);
    core::Json resolved = methods::ResolveParamsFromText(method, "{}", "defaults");
    if (args.num_trees > 0 && resolved.contains("num_trees"))
      resolved = methods::ResolveParamsFromText(
          method, core::StrCat("{num_trees: ", args.num_trees, "}"), "--num-trees");
    params.push_back(resolved);
  }
  core::ScopedTempDir temp("posebench-bench-correction");
  const fs::path train = GenerateBenchDataset(kConfig, Overrides(true), "bench correction",
                                              args.train_frames, temp.path() / "train");
  const fs::path test = GenerateBenchDataset(kConfig, Overrides(false), "bench correction",
                                             args.frames, temp.path() / "test");
  const methods::Method& simulator = methods::FindMethod("skeleton_simulator");
  const fs::path simulator_model = temp.path() / "simulator.model";
  simulator.Train(train, methods::ResolveParamsFromText(simulator, "{}", "defaults"),
                  simulator_model, {});
  const fs::path es_train = Estimates(simulator_model, train, temp.path() / "es_train.jsonl");
  const fs::path es_test = Estimates(simulator_model, test, temp.path() / "es_test.jsonl");

  std::string invocation = core::StrCat("posebench bench correction --frames ", args.frames,
                                        " --train-frames ", args.train_frames);
  if (args.num_trees > 0) invocation = core::StrCat(invocation, " --num-trees ", args.num_trees);
  core::Json results = {
      {"benchmark", "correction"},
      {"command", core::StrCat(invocation, " --json ", args.json)},
      {"test_skeletons", args.frames},
      {"train_skeletons", args.train_frames},
      {"threads", 1},
      {"data",
       {{"config", kConfig},
        {"train_set", Overrides(true)},
        {"test_set", Overrides(false)},
        {"split",
         "skeleton_pairs simulator pairs; training from body shapes 0-10 and the first 75% of "
         "every clip, test from shapes 11-14 and the rest: no shared sequence"}}},
      {"es_msJE", MsJE(test, es_test)}};
  core::Json per_method = core::Json::object();
  for (size_t k = 0; k < std::size(kMethods); ++k) {
    const Timed& t = kMethods[k];
    const methods::Method& method = methods::FindMethod(t.method);
    const fs::path model = temp.path() / core::StrCat(t.method, ".model");
    const methods::InputFiles train_inputs = {{"estimates", es_train}};
    const methods::TrainSummary trained = method.Train(train, params[k], model, train_inputs);
    core::LogInfo("bench correction: ", t.method, " trained in ", trained.elapsed_s, " s");
    const fs::path predictions = temp.path() / core::StrCat(t.method, ".jsonl");
    const methods::InputFiles test_inputs = {{"estimates", es_test}};
    // Prediction on one thread: the latency of correcting one skeleton after another.
    const int threads = core::DefaultThreadCount();
    core::SetDefaultThreadCount(1);
    const methods::PredictSummary predicted =
        method.Predict(model, test, predictions, method.task(), test_inputs);
    core::SetDefaultThreadCount(threads);
    const double ms = 1000.0 * predicted.elapsed_s / static_cast<double>(args.frames);
    const double msje = MsJE(test, predictions);
    results[core::StrCat(t.key, "_ms_per_skeleton")] = ms;
    per_method[t.method] = {{"ms_per_skeleton", ms},
                            {"predict_s", predicted.elapsed_s},
                            {"train_s", trained.elapsed_s},
                            {"msJE", msje},
                            {"params", params[k]}};
    core::LogInfo("bench correction: ", t.method, ": ", ms, " ms per skeleton, msJE ", msje,
                  " m (ES ", results["es_msJE"].get<double>(), " m)");
  }
  results["methods"] = per_method;
  WriteBenchJson(args.json, results);
  std::cout << results.dump(2) << '\n';
  return 0;
}

void AddBenchCorrectionCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
  CLI::App* command = BenchCommand(app)->add_subcommand(
      "correction",
      "Pose-correction speed per skeleton (1 thread): vMF, RFR, K-SYS and GDPM on simulated pairs");
  auto args = std::make_shared<BenchCorrectionArgs>();
  command->add_option("--json", args->json, "Results file")->required();
  command->add_option("--frames", args->frames, "Test skeletons to correct")
      ->capture_default_str()
      ->check(PositiveNumber());
  command->add_option("--train-frames", args->train_frames, "Training pairs")
      ->capture_default_str()
      ->check(PositiveNumber());
  command
      ->add_option("--num-trees", args->num_trees,
                   "Trees of every forest (default: each method's own, 50)")
      ->check(PositiveNumber());
  registry.Add(command, [args] { return RunBenchCorrection(*args); });
}

POSEBENCH_REGISTER_COMMAND(94, AddBenchCorrectionCommand);

}  // namespace
}  // namespace posebench::cli
