#include "benchmarks/suite.h"

#include <cstdlib>
#include <set>

#include <yaml-cpp/yaml.h>

#include "benchmarks/internal/run_chain.h"
#include "benchmarks/leaderboard.h"
#include "benchmarks/split.h"
#include "benchmarks/tasks.h"
#include "bodymodels/cache.h"
#include "core/config.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "core/sha256.h"
#include "core/strings.h"
#include "core/timing.h"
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

std::string CacheKeyPrefix() {
  const core::BuildInfo& build = core::GetBuildInfo();
  return core::StrCat("posebench ", build.version, " ", build.commit, "\n");
}

struct PreparedDataset {
  fs::path dir;
  std::string hash;
  double generate_s = 0.0;
};

std::string DatasetWhere(const Suite& suite, const SuiteDataset& d) {
  return core::StrCat(suite.file.string(), ": datasets.", d.name);
}

std::string DatasetConfigText(const Suite& suite, const SuiteDataset& d) {
  return ApplyConfigOverrides(core::ReadFileToString(d.config), d.set, DatasetWhere(suite, d));
}

PoseMaterial DatasetMaterial(const Suite& suite, const SuiteDataset& d) {
  return ReadPoseMaterial(DatasetConfigText(suite, d), DatasetWhere(suite, d));
}

const SuiteDataset& FindDataset(const Suite& suite, const std::string& name) {
  for (const SuiteDataset& d : suite.datasets)
    if (d.name == name) return d;
  throw core::Error::Internal(core::StrCat("no dataset ", name));
}

// `split_key`: empty, or what a test set's cache key adds (its training set's hash), so that the
// split record beside it always describes the training set it was prepared with.
PreparedDataset PrepareDataset(const Suite& suite, const SuiteDataset& d, const fs::path& cache,
                               RunSuiteSummary& summary, const std::string& split_key) {
  const std::string where = DatasetWhere(suite, d);
  const std::string text = DatasetConfigText(suite, d);
  const scenes::LoadedGenerator loaded =
      scenes::LoadGeneratorFromText(text, core::StrCat(d.config.string(), " (", where, ")"),
                                    d.frames > 0 ? std::optional<int64_t>(d.frames) : std::nullopt);
  PreparedDataset prepared;
  prepared.hash = core::Sha256Hex(core::StrCat(CacheKeyPrefix(), loaded.generator->kind(), "\n",
                                               loaded.generator->seed(), "\n", loaded.frames, "\n",
                                               loaded.generator->ResolvedConfigYaml(), split_key));
  prepared.dir = cache / "datasets" / core::StrCat(d.name, "-", prepared.hash.substr(0, 16));
  std::error_code ec;
  if (fs::exists(prepared.dir / scenes::kManifestFile, ec) &&
      scenes::Dataset::Open(prepared.dir).complete()) {
    ++summary.datasets_reused;
    core::LogInfo("bench ", suite.name, ": dataset ", d.name, " reused from ",
                  prepared.dir.string());
    return prepared;
  }
  const auto start = core::SteadyClock::now();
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
  prepared.generate_s = core::SecondsSince(start);
  ++summary.datasets_generated;
  core::LogInfo("bench ", suite.name, ": dataset ", d.name, " (", loaded.frames, " frames) in ",
                prepared.generate_s, " s");
  return prepared;
}

// The results entry's split: which datasets, whether the test set declares this training set
// (test_of) and what CheckSplit finds for the pair.
core::Json RunSplitJson(const Suite& suite, const SuiteRun& run) {
  const SuiteDataset& test = FindDataset(suite, run.test);
  const SplitCheck check = CheckSplit(DatasetMaterial(suite, FindDataset(suite, run.train)),
                                      DatasetMaterial(suite, test));
  core::Json json = {
      {"train", run.train},
      {"test", run.test},
      {"declared", test.test_of == run.train},
      {"disjoint", check.disjoint},
      {"shared_shapes", check.shared_shapes},
      // Unknown without the clips' lengths when ranges overlap.
      {"shared_clip_frames", check.overlapping_clips.empty() ? core::Json(0) : core::Json(nullptr)},
      {"camera_overlap", check.camera_overlap}};
  if (!check.disjoint) json["problem"] = check.problem;
  return json;
}

// A run's `inputs` (a map of input name to RUN_ID or RUN_ID@DATASET), checked against the method's
// inputs, the earlier runs and the protocol (docs/benchmarks.md, "Chained runs").
std::vector<SuiteInput> ReadRunInputs(const Suite& suite, const SuiteRun& run,
                                      const methods::Method& method, const core::ConfigNode& r) {
  const core::ConfigNode node = r.Child("inputs");
  std::vector<SuiteInput> inputs;
  for (const std::string& name : r.Has("inputs") ? node.Keys() : std::vector<std::string>{}) {
    const std::string where = node.Where(name);
    const std::vector<methods::MethodInput> wanted = method.inputs();
    const auto spec = std::find_if(wanted.begin(), wanted.end(),
                                   [&](const methods::MethodInput& i) { return i.name == name; });
    if (spec == wanted.end()) {
      std::vector<std::string> names;
      for (const methods::MethodInput& i : wanted) names.push_back(i.name);
      throw core::Error::BadInput(
          where,
          core::StrCat(run.method, " reads no input '", name, "' (it reads ",
                       names.empty() ? std::string("none") : core::StrJoin(names, ", "), ")"));
    }
    const std::string ref = node.Required<std::string>(name);
    const size_t at = ref.find('@');
    SuiteInput input;
    input.name = name;
    input.run = ref.substr(0, at);
    const std::string dataset = at == std::string::npos ? run.test : ref.substr(at + 1);
    const auto upstream = std::find_if(suite.runs.begin(), suite.runs.end(),
                                       [&](const SuiteRun& u) { return u.id == input.run; });
    if (input.run.empty() || upstream == suite.runs.end())
      throw core::Error::BadInput(
          where, core::StrCat("no earlier run with id '", input.run,
                              "' (an input names a run above it: RUN_ID@DATASET)"));
    input.run_index = static_cast<size_t>(upstream - suite.runs.begin());
    if (dataset != run.test)
      throw core::Error::BadInput(
          where, core::StrCat("'", ref,
                              "': the input must be predictions of the dataset this run "
                              "predicts ('",
                              run.test, "')"));
    if (upstream->task != spec->task)
      throw core::Error::BadInput(
          where, core::StrCat("run '", input.run, "' predicts ", upstream->task, ", input '", name,
                              "' is ", spec->task));
    if (upstream->train == run.test)
      throw core::Error::BadInput(where, core::StrCat("run '", input.run, "' trains on '", run.test,
                                                      "', the test set of this run"));
    if (const SuiteDataset& test = FindDataset(suite, run.test); !test.test_of.empty()) {
      const SplitCheck check =
          CheckSplit(DatasetMaterial(suite, FindDataset(suite, upstream->train)),
                     DatasetMaterial(suite, test));
      if (!check.disjoint)
        throw core::Error::BadInput(
            where,
            core::StrCat("run '", input.run, "' trains on '", upstream->train,
                         "', not disjoint from the test set '", run.test, "': ", check.problem));
    }
    inputs.push_back(std::move(input));
  }
  for (const methods::MethodInput& i : method.inputs())
    if (std::none_of(inputs.begin(), inputs.end(),
                     [&](const SuiteInput& in) { return in.name == i.name; }))
      throw core::Error::BadInput(
          r.Where("inputs"), core::StrCat(run.method, " needs input '", i.name, "' (", i.summary,
                                          "): inputs: {", i.name, ": RUN_ID@", run.test, "}"));
  std::sort(inputs.begin(), inputs.end(),
            [](const SuiteInput& a, const SuiteInput& b) { return a.name < b.name; });
  return inputs;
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
  std::map<std::string, std::string> test_of_where;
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
    dataset.test_of = d.Get<std::string>("test_of", "");
    if (!dataset.test_of.empty()) test_of_where[name] = d.Where("test_of");
    names.insert(name);
    suite.datasets.push_back(std::move(dataset));
  }
  if (suite.datasets.empty()) throw core::Error::BadInput(root.Where("datasets"), "no datasets");
  for (const SuiteDataset& test : suite.datasets) {
    if (test.test_of.empty()) continue;
    const std::string& where = test_of_where.at(test.name);
    if (!names.contains(test.test_of) || test.test_of == test.name)
      throw core::Error::BadInput(
          where, core::StrCat("no other dataset '", test.test_of, "' in datasets"));
    const SuiteDataset& train = FindDataset(suite, test.test_of);
    if (!train.test_of.empty())
      throw core::Error::BadInput(
          where, core::StrCat("'", train.name, "' is itself a test set (test_of ", train.test_of,
                              "); name a training set"));
    const SplitCheck check =
        CheckSplit(DatasetMaterial(suite, train), DatasetMaterial(suite, test));
    if (!check.disjoint)
      throw core::Error::BadInput(
          where, core::StrCat("not disjoint from '", train.name, "': ", check.problem));
  }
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
    if (const SuiteDataset& test = FindDataset(suite, run.test);
        !test.test_of.empty() && test.test_of != run.train)
      throw core::Error::BadInput(
          r.Where("train"),
          core::StrCat("'", run.test, "' is the test set of '", test.test_of, "' (datasets.",
                       run.test, ".test_of); a run on it trains on that"));
    run.metrics = r.Get<std::vector<std::string>>("metrics", {});
    const std::vector<std::string>& known = TaskMetricNames(run.task);
    for (const std::string& m : run.metrics) {
      if (std::find(known.begin(), known.end(), m) == known.end())
        throw core::Error::BadInput(r.Where("metrics"),
                                    core::StrCat("unknown metric '", m, "' for ", run.task,
                                                 " (known: ", core::StrJoin(known, ", "), ")"));
    }
    run.id = r.Get<std::string>("id", "");
    if (r.Has("id")) {
      if (run.id.empty() ||
          run.id.find_first_not_of(
              "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
              std::string::npos)
        throw core::Error::BadInput(
            r.Where("id"),
            core::StrCat("'", run.id, "' is not a name of letters, digits, _ and -"));
      for (const SuiteRun& earlier : suite.runs)
        if (earlier.id == run.id)
          throw core::Error::BadInput(r.Where("id"),
                                      core::StrCat("a second run with id '", run.id, "'"));
    }
    run.inputs = ReadRunInputs(suite, run, *method, r);
    suite.runs.push_back(std::move(run));
  }
  root.RejectUnknownKeys();
  return suite;
}

RunSuiteSummary RunSuite(const Suite& suite, const RunSuiteOptions& options) {
  const auto start = core::SteadyClock::now();
  RunSuiteSummary summary;
  const fs::path cache =
      options.cache_dir.empty() ? bodymodels::CacheDirectory() : options.cache_dir;
  fs::create_directories(options.out_dir);

  // Training sets first: a test set's cache key and split record name its training set's hash.
  std::map<std::string, PreparedDataset> datasets;
  for (const SuiteDataset& d : suite.datasets)
    if (d.test_of.empty()) datasets[d.name] = PrepareDataset(suite, d, cache, summary, "");
  for (const SuiteDataset& d : suite.datasets) {
    if (d.test_of.empty()) continue;
    const PreparedDataset& train = datasets.at(d.test_of);
    const PreparedDataset& test = datasets[d.name] =
        PrepareDataset(suite, d, cache, summary, core::StrCat("test_of ", train.hash, "\n"));
    const SuiteDataset& train_d = FindDataset(suite, d.test_of);
    WriteSplitRecord(
        test.dir,
        SplitJson({train_d.name, train.dir, train.hash}, {d.name, test.dir, test.hash},
                  DatasetMaterial(suite, train_d), DatasetMaterial(suite, d),
                  CheckSplit(DatasetMaterial(suite, train_d), DatasetMaterial(suite, d))));
  }
  std::map<std::pair<std::string, std::string>, core::Json> leakage;  // By (train, test).
  std::map<std::string, internal::ChainDataset> chain_datasets;
  for (const auto& [name, d] : datasets) chain_datasets[name] = {d.dir, d.hash};
  internal::RunChain chain(suite, std::move(chain_datasets), cache, CacheKeyPrefix());
  std::set<std::string> timed_models;  // A model's training time goes to the first run using it.

  SuiteResults& results = summary.results;
  results.suite = suite.name;
  results.commit = options.commit;
  results.date = options.date;
  results.machine = options.machine;
  for (size_t r = 0; r < suite.runs.size(); ++r) {
    const SuiteRun& run = suite.runs[r];
    const PreparedDataset& train = datasets.at(run.train);
    const PreparedDataset& test = datasets.at(run.test);
    ResultEntry entry;
    entry.task = run.task;
    entry.method = run.method;
    entry.dataset = run.test;
    entry.run = run.id;
    const internal::ChainModel& model = chain.Model(r);
    if (model.train_s > 0.0 && timed_models.insert(model.key).second)
      entry.timings_s["train_s"] = model.train_s;
    const internal::ChainPredictions& predicted = chain.Predict(r, run.test);
    const fs::path& predictions = predicted.path;
    entry.timings_s["predict_s"] = predicted.predict_s;
    entry.timings_s["predict_frames_per_s"] =
        predicted.predict_s > 0.0 ? static_cast<double>(predicted.frames) / predicted.predict_s
                                  : 0.0;
    entry.inputs = chain.InputsJson(r);
    const auto eval_start = core::SteadyClock::now();
    EvalOptions eval;
    eval.bootstrap.num_resamples = suite.bootstrap_resamples;
    eval.bootstrap.seed = suite.bootstrap_seed;
    TaskEvaluation evaluation = EvaluateTask(run.task, test.dir, predictions, eval);
    entry.timings_s["eval_s"] = core::SecondsSince(eval_start);
    if (train.generate_s > 0.0) entry.timings_s["generate_train_s"] = train.generate_s;
    if (test.generate_s > 0.0) entry.timings_s["generate_test_s"] = test.generate_s;
    for (const auto& [name, estimate] : evaluation.metrics) {
      if (run.metrics.empty() ||
          std::find(run.metrics.begin(), run.metrics.end(), name) != run.metrics.end())
        entry.metrics[name] = estimate;
    }
    entry.curves = std::move(evaluation.curves);
    entry.params = run.params;
    entry.split = RunSplitJson(suite, run);
    auto found = leakage.find({run.train, run.test});
    if (found == leakage.end()) {
      const core::Json json = LeakageJson(DatasetLeakage(train.dir, test.dir), run.train);
      found = leakage.emplace(std::pair{run.train, run.test}, json).first;
      core::LogInfo("bench ", suite.name, ": leakage of ", run.test, " against ", run.train, ": ",
                    LeakageLine(json));
      if (json.value("flagged", false))
        core::LogWarning("bench ", suite.name, ": test poses of ", run.test,
                         " lie within 1 cm of training poses of ", run.train);
    }
    entry.leakage = found->second;
    std::string scores;
    for (const auto& [name, estimate] : evaluation.metrics)
      scores += core::StrCat(" ", name, " ", estimate.value);
    core::LogInfo("bench ", suite.name, ": ", run.method, " ", run.task, " on ", run.test, ":",
                  scores);
    results.entries.push_back(std::move(entry));
  }
  summary.models_trained = chain.models_trained();
  summary.models_reused = chain.models_reused();
  summary.elapsed_s = core::SecondsSince(start);
  WriteSuiteResults(options.out_dir / "results.json", results);
  WriteLeaderboardMarkdown(options.out_dir / "leaderboard.md", results);
  WriteLeaderboardHtml(options.out_dir / "leaderboard.html", results);
  return summary;
}

}  // namespace posebench::benchmarks
