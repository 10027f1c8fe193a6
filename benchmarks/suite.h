// Benchmark suites (benchmarks/suites/*.yaml): dataset configs x methods x metrics, run end to end
// by `posebench bench --suite NAME`. Datasets and models are cached by the hash of everything that
// determines them, so a second run reuses them; predictions are scored with benchmarks/tasks.h and
// written as results/<suite>/results.json plus leaderboards (benchmarks/leaderboard.h).
//
//   name: smoke
//   bootstrap: {resamples: 200, seed: 1}
//   datasets:                                   # name -> a dataset config, frames, overrides
//     train: {config: ../../scenes/configs/human_depth_quick.yaml, frames: 40, set: [seed=11]}
//     test:  {config: ../../scenes/configs/human_depth_quick.yaml, frames: 20, set: [seed=12],
//             test_of: train}             # optional: a checked disjoint split (benchmarks/split.h)
//   runs:
//     - {method: shotton_parts, train: train, test: test, params: {num_trees: 1},
//        metrics: [mAP@0.10, msJE]}          # metrics: optional, default every metric of the task
//     - {method: shotton_parts, task: human_parts, train: train, test: test, params: {num_trees:
//     1}}
//                                             # task: optional, default the method's first task;
//                                             # the same method, params and train set share a model
//     - {id: parts, method: shotton_parts, train: train, test: test}
//     - {method: identity, train: train, test: test, inputs: {estimates: parts@test}}
//                                             # a chained run: input `estimates` is the predictions
//                                             # of the earlier run `parts` (its model) on `test`
//
// Paths in a suite are relative to the suite file. `set` entries are "dotted.key=value" overrides
// of the dataset config (the value is parsed as YAML), e.g. "camera.width=160".
//
// Chained runs. A run may name itself (`id`) and feed its model's predictions to a later run whose
// method reads inputs (methods/method.h MethodInput): `inputs: {NAME: RUN_ID@DATASET}` (or just
// RUN_ID), where DATASET is the dataset the later run predicts. An input the method also trains on
// is the upstream model's predictions of the later run's training set. Models and predictions are
// cached by the hash of the whole chain above them, so a change upstream (params, data, code)
// retrains and repredicts everything downstream. The upstream model must not have been trained on
// the later run's test set, and where that test set is a declared split (test_of), the upstream
// training set must be disjoint from it too.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "benchmarks/results.h"
#include "core/json.h"

namespace posebench::benchmarks {

struct SuiteDataset {
  std::string name;
  std::filesystem::path config;  // Absolute, or relative to the working directory.
  int64_t frames = 0;            // 0: the config's value.
  std::vector<std::string> set;  // "dotted.key=value" overrides.
  // The dataset whose test set this is: LoadSuite checks that the two share no body shape and no
  // mocap frame (benchmarks/split.h), and the runner records the split beside this dataset.
  std::string test_of;
};

// An input of a chained run: the predictions of run `run` (runs[run_index]) on each dataset the
// consuming run uses.
struct SuiteInput {
  std::string name;  // The method's input name, e.g. "estimates".
  std::string run;   // The upstream run's id.
  size_t run_index = 0;
};

struct SuiteRun {
  std::string id;  // Optional; unique in the suite; needed to be named by another run's inputs.
  std::string method;
  std::string task;  // One of the method's tasks; default its first (human_joints).
  core::Json params = core::Json::object();  // Resolved by the method.
  std::string train;                         // Dataset names.
  std::string test;
  std::vector<std::string> metrics;  // Empty: all.
  std::vector<SuiteInput> inputs;    // Sorted by name; every input the method reads.
};

struct Suite {
  std::string name;
  std::filesystem::path file;
  int bootstrap_resamples = 1000;
  uint64_t bootstrap_seed = 1;
  std::vector<SuiteDataset> datasets;
  std::vector<SuiteRun> runs;
};

// `name_or_path`: a suite file, or a name looked up as benchmarks/suites/<name>.yaml under the
// working directory and then under the source tree posebench was built from.
std::filesystem::path FindSuiteFile(const std::string& name_or_path);
// Reads and validates a suite (unknown keys, unknown methods, undefined dataset names, unknown
// metrics, a `test_of` split that shares a body shape or mocap frames with its training set, a run
// that trains a declared test set on another dataset, inputs that name no earlier run, a missing
// or unknown input, or an upstream model trained on (or not disjoint from) the test set are
// bad-input Errors naming the file and key).
Suite LoadSuite(const std::filesystem::path& path);

struct RunSuiteOptions {
  std::filesystem::path out_dir;    // results/<suite>
  std::filesystem::path cache_dir;  // Empty: $POSEBENCH_CACHE_DIR or ~/.cache/posebench.
  core::Json machine = core::Json::object();
  std::string commit;
  std::string date;  // UTC ISO 8601 (core::UtcNowIso8601).
};

struct RunSuiteSummary {
  SuiteResults results;
  double elapsed_s = 0.0;
  int datasets_generated = 0, datasets_reused = 0;
  int models_trained = 0, models_reused = 0;
};

// Generates or reuses the datasets, trains or reuses the models, predicts, scores, and writes
// results.json, leaderboard.md and leaderboard.html into options.out_dir.
RunSuiteSummary RunSuite(const Suite& suite, const RunSuiteOptions& options);

// The text of a dataset config with `set` overrides applied; errors name the suite entry.
std::string ApplyConfigOverrides(const std::string& yaml, const std::vector<std::string>& set,
                                 std::string_view where);

}  // namespace posebench::benchmarks
