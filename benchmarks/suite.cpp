#include "benchmarks/suite.h"

#include <chrono>
#include <cstdlib>
#include <set>

#include <yaml-cpp/yaml.h>

#include "benchmarks/leaderboard.h"
#include "benchmarks/tasks.h"
#include "bodymodels/cache.h"
#include "core/config.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "core/sha256.h"
#include "core/strings.h"
#include "core/version.h"
#include "methods/method.h"
#include "scenes/dataset.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"

#ifndef POSEBENCH_SOURCE_DIR
#define POSEBENCH_SOURCE_DIR ""
#endif

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string CacheKeyPrefix() {
  const core::BuildInfo& build = core::GetBuildInfo();
  return core::StrCat("posebench ", build.version, " ", build.commit, "\n");
}

struct PreparedDataset {
  fs::path dir;
  std::string hash;
  double generate_s = 0.0;
};

PreparedDataset PrepareDataset(const Suite& suite, const SuiteDataset& d, const fs::path& cache,
                               RunSuiteSummary& summary) {
  const std::string where = core::StrCat(suite.file.string(), ": datasets.", d.name);
  const std::string text = ApplyConfigOverrides(core::ReadFileToString(d.config), d.set, where);
  const scenes::LoadedGenerator loaded =
      scenes::LoadGeneratorFromText(text, core::StrCat(d.config.string(), " (", where, ")"),
                                    d.frames > 0 ? std::optional<int64_t>(d.frames) : std::nullopt);
  PreparedDataset prepared;
  prepared.hash = core::Sha256Hex(core::StrCat(CacheKeyPrefix(), loaded.generator->kind(), "\n",
                                               loaded.generator->seed(), "\n", loaded.frames, "\n",
                                               loaded.generator->ResolvedConfigYaml()));
  prepared.dir = cache / "datasets" / core::StrCat(d.name, "-", prepared.hash.substr(0, 16));
  std::error_code ec;
  if (fs::exists(prepared.dir / scenes::kManifestFile, ec) &&
      scenes::Dataset::Open(prepared.dir).complete()) {
    ++summary.datasets_reused;
    core::LogInfo("bench ", suite.name, ": dataset ", d.name, " reused from ",
                  prepared.dir.string());
    return prepared;
  }
  const auto start = std::chrono::steady_clock::now();
  const fs::path partial = prepared.dir.string() + ".partial";
  fs::create_directories(partial.parent_path());
  scenes::GenerateOptions options;
  options.frames = loaded.frames;
  // A partial folder of the same config is resumed, so an interrupted run redoes nothing done.
  options.resume = fs::exists(partial / ".posebench", ec);
  if (!options.resume) fs::remove_all(partial, ec);
  scenes::GenerateDataset(*loaded.generator, partial, options);
  fs::remove_all(prepared.dir, ec);
  fs::rename(partial, prepared.dir);
  prepared.generate_s = Seconds(start);
  ++summary.datasets_generated;
  core::LogInfo("bench ", suite.name, ": dataset ", d.name, " (", loaded.frames, " frames) in ",
                prepared.generate_s, " s");
  return prepared;
}

}  // namespace

std::string ApplyConfigOverrides(const std::string& yaml, const std::vector<std::string>& set,
                                 std::string_view where) {
  if (set.empty()) return yaml;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw core::Error::BadInput(where, core::StrCat("config: ", e.what()));
  }
  for (const std::string& entry : set) {
    const size_t eq = entry.find('=');
    if (eq == std::string::npos || eq == 0)
      throw core::Error::BadInput(core::StrCat(where, ".set"),
                                  core::StrCat("'", entry, "' is not dotted.key=value"));
    const std::vector<std::string> keys = core::StrSplit(entry.substr(0, eq), '.');
    YAML::Node value;
    try {
      value = YAML::Load(entry.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw core::Error::BadInput(core::StrCat(where, ".set"),
                                  core::StrCat("'", entry, "': ", e.what()));
    }
    // yaml-cpp nodes are references: walk a chain of handles and assign at the end.
    std::vector<YAML::Node> chain = {root};
    for (size_t i = 0; i + 1 < keys.size(); ++i) {
      YAML::Node next = chain.back()[keys[i]];
      if (!next.IsDefined() || next.IsNull()) {
        chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
        next = chain.back()[keys[i]];
      } else if (!next.IsMap()) {
        throw core::Error::BadInput(core::StrCat(where, ".set"),
                                    core::StrCat("'", entry, "': ", keys[i], " is not a map"));
      }
      chain.push_back(next);
    }
    chain.back()[keys.back()] = value;
  }
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

fs::path FindSuiteFile(const std::string& name_or_path) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  const fs::path relative = fs::path("benchmarks") / "suites" / (name_or_path + ".yaml");
  if (fs::is_regular_file(relative, ec)) return relative;
  const fs::path source = fs::path(POSEBENCH_SOURCE_DIR) / relative;
  if (!std::string(POSEBENCH_SOURCE_DIR).empty() && fs::is_regular_file(source, ec)) return source;
  throw core::Error::BadInput("--suite", core::StrCat("no suite '", name_or_path, "' (looked for ",
                                                      relative.string(), ")"));
}

Suite LoadSuite(const fs::path& path) {
  const core::ConfigNode root = core::LoadYamlConfig(path);
  Suite suite;
  suite.file = path;
  suite.name = root.Required<std::string>("name");
  const core::ConfigNode bootstrap = root.Child("bootstrap");
  suite.bootstrap_resamples = bootstrap.GetInRange<int>("resamples", 1000, 1, 1000000);
  suite.bootstrap_seed = bootstrap.Get<uint64_t>("seed", 1);
  const fs::path base = path.parent_path();
  const core::ConfigNode datasets = root.Child("datasets");
  std::set<std::string> names;
  for (const std::string& name : datasets.Keys()) {
    const core::ConfigNode d = datasets.Child(name);
    SuiteDataset dataset;
    dataset.name = name;
    const fs::path config = d.Required<std::string>("config");
    dataset.config = config.is_absolute() ? config : base / config;
    if (!fs::is_regular_file(dataset.config))
      throw core::Error::BadInput(d.Where("config"),
                                  core::StrCat("no such file ", dataset.config.string()));
    dataset.frames = d.GetInRange<int64_t>("frames", 0, 0, int64_t{1} << 40);
    dataset.set = d.Get<std::vector<std::string>>("set", {});
    names.insert(name);
    suite.datasets.push_back(std::move(dataset));
  }
  if (suite.datasets.empty()) throw core::Error::BadInput(root.Where("datasets"), "no datasets");
  const std::vector<core::ConfigNode> runs = root.Sequence("runs");
  if (runs.empty()) throw core::Error::BadInput(root.Where("runs"), "no runs");
  for (const core::ConfigNode& r : runs) {
    SuiteRun run;
    run.method = r.Required<std::string>("method");
    const methods::Method* method = nullptr;
    for (const auto& m : methods::Methods())
      if (m->name() == run.method) method = m.get();
    if (method == nullptr)
      throw core::Error::BadInput(r.Where("method"),
                                  core::StrCat("unknown method '", run.method, "'"));
    run.params = method->ResolveParams(r.Child("params"));
    run.task = r.Get<std::string>("task", method->task());
    if (!method->HasTask(run.task))
      throw core::Error::BadInput(
          r.Where("task"),
          core::StrCat(run.method, " does not predict task '", run.task, "' (it predicts ",
                       core::StrJoin(method->tasks(), ", "), ")"));
    run.train = r.Required<std::string>("train");
    run.test = r.Required<std::string>("test");
    for (const std::string* n : {&run.train, &run.test})
      if (!names.contains(*n))
        throw core::Error::BadInput(r.Where(n == &run.train ? "train" : "test"),
                                    core::StrCat("no dataset '", *n, "' in datasets"));
    run.metrics = r.Get<std::vector<std::string>>("metrics", {});
    const std::vector<std::string>& known = TaskMetricNames(run.task);
    for (const std::string& m : run.metrics) {
      if (std::find(known.begin(), known.end(), m) == known.end())
        throw core::Error::BadInput(r.Where("metrics"),
                                    core::StrCat("unknown metric '", m, "' for ", run.task,
                                                 " (known: ", core::StrJoin(known, ", "), ")"));
    }
    suite.runs.push_back(std::move(run));
  }
  root.RejectUnknownKeys();
  return suite;
}

RunSuiteSummary RunSuite(const Suite& suite, const RunSuiteOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunSuiteSummary summary;
  const fs::path cache =
      options.cache_dir.empty() ? bodymodels::CacheDirectory() : options.cache_dir;
  fs::create_directories(options.out_dir);

  std::map<std::string, PreparedDataset> datasets;
  for (const SuiteDataset& d : suite.datasets)
    datasets[d.name] = PrepareDataset(suite, d, cache, summary);

  SuiteResults& results = summary.results;
  results.suite = suite.name;
  results.commit = options.commit;
  results.machine = options.machine;
  for (const SuiteRun& run : suite.runs) {
    const methods::Method& method = methods::FindMethod(run.method);
    const PreparedDataset& train = datasets.at(run.train);
    const PreparedDataset& test = datasets.at(run.test);
    const std::string model_hash = core::Sha256Hex(
        core::StrCat(CacheKeyPrefix(), method.name(), "\n", run.params.dump(), "\n", train.hash));
    const fs::path model =
        cache / "models" / core::StrCat(method.name(), "-", model_hash.substr(0, 16), ".model");
    ResultEntry entry;
    entry.task = run.task;
    entry.method = run.method;
    entry.dataset = run.test;
    std::error_code ec;
    if (fs::exists(model, ec)) {
      ++summary.models_reused;
      core::LogInfo("bench ", suite.name, ": ", run.method, " model reused from ", model.string());
    } else {
      fs::create_directories(model.parent_path());
      const methods::TrainSummary trained = method.Train(train.dir, run.params, model);
      entry.timings_s["train_s"] = trained.elapsed_s;
      ++summary.models_trained;
      core::LogInfo("bench ", suite.name, ": ", run.method, " trained on ", run.train, " in ",
                    trained.elapsed_s, " s");
    }
    // Joints are a JSON-lines file; the per-pixel tasks write a folder of images.
    const fs::path predictions =
        cache / "predictions" /
        core::StrCat(method.name(), "-", run.task, "-", model_hash.substr(0, 16), "-",
                     test.hash.substr(0, 16), run.task == "human_joints" ? ".jsonl" : "");
    fs::create_directories(predictions.parent_path());
    const methods::PredictSummary predicted =
        method.Predict(model, test.dir, predictions, run.task);
    entry.timings_s["predict_s"] = predicted.elapsed_s;
    entry.timings_s["predict_frames_per_s"] =
        predicted.elapsed_s > 0.0 ? static_cast<double>(predicted.frames) / predicted.elapsed_s
                                  : 0.0;
    const auto eval_start = std::chrono::steady_clock::now();
    EvalOptions eval;
    eval.bootstrap.num_resamples = suite.bootstrap_resamples;
    eval.bootstrap.seed = suite.bootstrap_seed;
    TaskEvaluation evaluation = EvaluateTask(run.task, test.dir, predictions, eval);
    entry.timings_s["eval_s"] = Seconds(eval_start);
    if (train.generate_s > 0.0) entry.timings_s["generate_train_s"] = train.generate_s;
    if (test.generate_s > 0.0) entry.timings_s["generate_test_s"] = test.generate_s;
    for (const auto& [name, estimate] : evaluation.metrics) {
      if (run.metrics.empty() ||
          std::find(run.metrics.begin(), run.metrics.end(), name) != run.metrics.end())
        entry.metrics[name] = estimate;
    }
    entry.curves = std::move(evaluation.curves);
    std::string scores;
    for (const auto& [name, estimate] : evaluation.metrics)
      scores += core::StrCat(" ", name, " ", estimate.value);
    core::LogInfo("bench ", suite.name, ": ", run.method, " ", run.task, " on ", run.test, ":",
                  scores);
    results.entries.push_back(std::move(entry));
  }
  summary.elapsed_s = Seconds(start);
  WriteSuiteResults(options.out_dir / "results.json", results);
  WriteLeaderboardMarkdown(options.out_dir / "leaderboard.md", results);
  WriteLeaderboardHtml(options.out_dir / "leaderboard.html", results);
  return summary;
}

}  // namespace posebench::benchmarks
