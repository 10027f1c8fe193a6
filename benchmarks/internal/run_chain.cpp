#include "benchmarks/internal/run_chain.h"

#include <algorithm>

#include "core/log.h"
#include "core/sha256.h"
#include "core/strings.h"
#include "methods/method.h"

namespace posebench::benchmarks::internal {
namespace {

namespace fs = std::filesystem;

bool TrainsOn(const methods::Method& method, const std::string& input) {
  for (const methods::MethodInput& i : method.inputs())
    if (i.name == input) return i.training;
  return false;
}

}  // namespace

RunChain::RunChain(const Suite& suite, std::map<std::string, ChainDataset> datasets,
                   fs::path cache_dir, std::string key_prefix)
    : suite_(suite),
      datasets_(std::move(datasets)),
      cache_dir_(std::move(cache_dir)),
      key_prefix_(std::move(key_prefix)) {}

std::string RunChain::ModelKey(size_t run) const {
  const SuiteRun& r = suite_.runs.at(run);
  const methods::Method& method = methods::FindMethod(r.method);
  std::string text = core::StrCat(key_prefix_, method.name(), "\n", r.params.dump(), "\n",
                                  datasets_.at(r.train).hash);
  // Without training inputs the key is the one of an unchained model, so such caches carry over.
  for (const SuiteInput& input : r.inputs)
    if (TrainsOn(method, input.name))
      text += core::StrCat("\ninput ", input.name, " ", PredictionKey(input.run_index, r.train));
  return core::Sha256Hex(text);
}

std::string RunChain::PredictionKey(size_t run, const std::string& dataset) const {
  const SuiteRun& r = suite_.runs.at(run);
  std::string text = core::StrCat(ModelKey(run), "\n", r.task, "\n", datasets_.at(dataset).hash);
  for (const SuiteInput& input : r.inputs)
    text += core::StrCat("\ninput ", input.name, " ", PredictionKey(input.run_index, dataset));
  return core::Sha256Hex(text);
}

const ChainModel& RunChain::Model(size_t run) {
  return EnsureModel(run, true);
}

const ChainModel& RunChain::EnsureModel(size_t run, bool count_reuse) {
  const std::string key = ModelKey(run);
  if (const auto found = models_.find(key); found != models_.end()) {
    if (count_reuse) ++models_reused_;
    return found->second;
  }
  const SuiteRun& r = suite_.runs.at(run);
  const methods::Method& method = methods::FindMethod(r.method);
  ChainModel model;
  model.key = key;
  model.path =
      cache_dir_ / "models" / core::StrCat(method.name(), "-", key.substr(0, 16), ".model");
  std::error_code ec;
  if (fs::exists(model.path, ec)) {
    ++models_reused_;
    core::LogInfo("bench ", suite_.name, ": ", r.method, " model reused from ",
                  model.path.string());
  } else {
    methods::InputFiles files;
    for (const SuiteInput& input : r.inputs)
      if (TrainsOn(method, input.name)) files[input.name] = Predict(input.run_index, r.train).path;
    fs::create_directories(model.path.parent_path());
    model.train_s = method.Train(datasets_.at(r.train).dir, r.params, model.path, files).elapsed_s;
    ++models_trained_;
    core::LogInfo("bench ", suite_.name, ": ", r.method, " trained on ", r.train, " in ",
                  model.train_s, " s");
  }
  return models_.emplace(key, std::move(model)).first->second;
}

const ChainPredictions& RunChain::Predict(size_t run, const std::string& dataset) {
  const std::string key = PredictionKey(run, dataset);
  if (const auto found = predictions_.find(key); found != predictions_.end()) return found->second;
  const SuiteRun& r = suite_.runs.at(run);
  const methods::Method& method = methods::FindMethod(r.method);
  const fs::path model = EnsureModel(run, false).path;
  methods::InputFiles files;
  for (const SuiteInput& input : r.inputs)
    files[input.name] = Predict(input.run_index, dataset).path;
  ChainPredictions predictions;
  predictions.key = key;
  // Joints are a JSON-lines file; the per-pixel tasks write a folder of images.
  predictions.path = cache_dir_ / "predictions" /
                     core::StrCat(method.name(), "-", r.task, "-", key.substr(0, 16),
                                  r.task == "human_joints" ? ".jsonl" : "");
  fs::create_directories(predictions.path.parent_path());
  const methods::PredictSummary summary =
      method.Predict(model, datasets_.at(dataset).dir, predictions.path, r.task, files);
  predictions.predict_s = summary.elapsed_s;
  predictions.frames = summary.frames;
  core::LogInfo("bench ", suite_.name, ": ", r.id.empty() ? r.method : r.id, " predicted ", dataset,
                " (", r.task, ") in ", summary.elapsed_s, " s");
  return predictions_.emplace(key, std::move(predictions)).first->second;
}

core::Json RunChain::InputsJson(size_t run) const {
  const SuiteRun& r = suite_.runs.at(run);
  if (r.inputs.empty()) return nullptr;
  const methods::Method& method = methods::FindMethod(r.method);
  core::Json json = core::Json::object();
  for (const SuiteInput& input : r.inputs) {
    const SuiteRun& upstream = suite_.runs.at(input.run_index);
    json[input.name] = {
        {"run", input.run},
        {"method", upstream.method},
        {"task", upstream.task},
        {"upstream_train", upstream.train},
        {"predictions", core::StrCat(input.run, "@", r.test)},
        {"training_predictions", TrainsOn(method, input.name)
                                     ? core::Json(core::StrCat(input.run, "@", r.train))
                                     : core::Json(nullptr)},
        {"chain", PredictionKey(input.run_index, r.test).substr(0, 16)}};
  }
  return json;
}

}  // namespace posebench::benchmarks::internal
