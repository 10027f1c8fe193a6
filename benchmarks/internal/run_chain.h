// The models and predictions of a suite's runs, each cached under the hash of everything that
// determines it: a model by its method, parameters, training set and the predictions it trains on;
// predictions by their model, task, dataset and the predictions they read. A chained run's keys
// therefore cover the whole chain above it, and a change upstream invalidates what depends on it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "benchmarks/suite.h"
#include "core/json.h"

namespace posebench::benchmarks::internal {

struct ChainDataset {
  std::filesystem::path dir;
  std::string hash;
};

struct ChainModel {
  std::filesystem::path path;
  std::string key;
  double train_s = 0.0;  // 0 when reused from the cache.
};

struct ChainPredictions {
  std::filesystem::path path;
  std::string key;
  double predict_s = 0.0;
  int64_t frames = 0;
};

class RunChain {
 public:
  // `key_prefix` names the build (version and commit), so another build never reuses a model.
  RunChain(const Suite& suite, std::map<std::string, ChainDataset> datasets,
           std::filesystem::path cache_dir, std::string key_prefix);

  // Run `run`'s model: reused from the cache, or trained (predicting its training inputs first).
  const ChainModel& Model(size_t run);
  // Run `run`'s predictions of `dataset` (predicting its inputs first), once per RunChain.
  const ChainPredictions& Predict(size_t run, const std::string& dataset);
  // The results entry's `inputs` of run `run`: per input the upstream run, method, task, training
  // set, the predictions it was given ("RUN_ID@DATASET", for prediction and training) and the
  // chain key of the predicted input; null for a run without inputs.
  core::Json InputsJson(size_t run) const;

  int models_trained() const { return models_trained_; }
  int models_reused() const { return models_reused_; }

 private:
  const ChainModel& EnsureModel(size_t run, bool count_reuse);
  std::string ModelKey(size_t run) const;
  std::string PredictionKey(size_t run, const std::string& dataset) const;

  const Suite& suite_;
  std::map<std::string, ChainDataset> datasets_;
  std::filesystem::path cache_dir_;
  std::string key_prefix_;
  std::map<std::string, ChainModel> models_;             // By key.
  std::map<std::string, ChainPredictions> predictions_;  // By key.
  int models_trained_ = 0, models_reused_ = 0;
};

}  // namespace posebench::benchmarks::internal
