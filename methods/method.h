// The methods posebench trains and runs, behind one small interface: a name, the task its
// predictions are scored under, training on a dataset into a model file, and predicting a dataset
// into a prediction file (docs/formats.md). The registry is an explicit list (method.cpp), so
// linking the static library never drops a method. Training and prediction are deterministic:
// the same dataset, parameters and seed give byte-identical model and prediction files for any
// thread count.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/json.h"

namespace posebench::methods {

struct TrainSummary {
  double elapsed_s = 0.0;
  int64_t train_frames = 0;
  int64_t validation_frames = 0;
  core::Json details = core::Json::object();  // Method-specific (e.g. forest nodes, chosen params).
};

struct PredictSummary {
  double elapsed_s = 0.0;
  int64_t frames = 0;
};

class Method {
 public:
  virtual ~Method() = default;
  virtual std::string_view name() const = 0;
  // The tasks its predictions can be scored under (benchmarks/tasks.h), e.g. "human_joints";
  // the first is the default.
  virtual std::vector<std::string> tasks() const = 0;
  std::string task() const { return tasks().front(); }
  bool HasTask(std::string_view task) const;
  virtual std::string_view summary() const = 0;
  // Reads the method's parameters from `params` (a map; unknown keys are refused, errors name the
  // key), fills in defaults and returns all of them, so that the result identifies the model.
  virtual core::Json ResolveParams(const core::ConfigNode& params) const = 0;
  // Trains on the dataset in `dataset_dir` with resolved `params` and writes `model_path`
  // atomically.
  virtual TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                             const std::filesystem::path& model_path) const = 0;
  // Predicts every frame of `dataset_dir` with the model for `task` (one of tasks(); a bad-input
  // Error otherwise) and writes `predictions_path` (a file or a folder, in the task's format,
  // docs/formats.md) atomically.
  virtual PredictSummary Predict(const std::filesystem::path& model_path,
                                 const std::filesystem::path& dataset_dir,
                                 const std::filesystem::path& predictions_path,
                                 std::string_view task) const = 0;
};

// Every method, in documentation order.
const std::vector<std::unique_ptr<Method>>& Methods();
// A bad-input Error unless `method` predicts `task`.
void RequireTask(const Method& method, std::string_view task);
// The method called `name`; a bad-input Error listing the known ones otherwise.
const Method& FindMethod(std::string_view name);
// Parameters from a YAML file (empty path: all defaults), resolved by `method`.
core::Json ResolveParamsFromFile(const Method& method, const std::filesystem::path& yaml_path);

}  // namespace posebench::methods
