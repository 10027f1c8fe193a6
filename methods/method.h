// The methods posebench trains and runs, behind one small interface: a name, the task its
// predictions are scored under, training on a dataset into a model file, and predicting a dataset
// into a prediction file (docs/formats.md). The registry is an explicit list (method.cpp), so
// linking the static library never drops a method. Training and prediction are deterministic:
// the same dataset, parameters and seed give byte-identical model and prediction files for any
// thread count. A method may take another method's predictions as inputs (pose correction takes a
// skeleton estimator's joints): a suite chains runs to provide them (benchmarks/suite.h), the
// command line takes them as `--input NAME=FILE`.
#pragma once

#include <filesystem>
#include <map>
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

// An input a method reads from another method's predictions of the same dataset.
struct MethodInput {
  std::string name;       // The key in InputFiles and in a suite run's `inputs`, e.g. "estimates".
  std::string task;       // The task whose prediction format it is (benchmarks/tasks.h).
  bool training = false;  // Whether Train reads it too (the upstream predictions of the training
                          // set); otherwise only Predict does.
  std::string summary;
};

// Input name -> the prediction file (or folder) of the dataset being trained on or predicted.
using InputFiles = std::map<std::string, std::filesystem::path>;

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
  // The predictions it reads besides the dataset; none for a method that starts from images.
  virtual std::vector<MethodInput> inputs() const { return {}; }
  // Trains on the dataset in `dataset_dir` with resolved `params` and writes `model_path`
  // atomically. `inputs` holds exactly the inputs() marked `training`, predicted on this dataset
  // (RequireInputs checks).
  virtual TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                             const std::filesystem::path& model_path,
                             const InputFiles& inputs) const = 0;
  // Predicts every frame of `dataset_dir` with the model for `task` (one of tasks(); a bad-input
  // Error otherwise) and writes `predictions_path` (a file or a folder, in the task's format,
  // docs/formats.md) atomically. `inputs` holds every one of inputs(), predicted on this dataset.
  virtual PredictSummary Predict(const std::filesystem::path& model_path,
                                 const std::filesystem::path& dataset_dir,
                                 const std::filesystem::path& predictions_path,
                                 std::string_view task, const InputFiles& inputs) const = 0;
};

// Every method, in documentation order.
const std::vector<std::unique_ptr<Method>>& Methods();
// A bad-input Error unless `method` predicts `task`.
void RequireTask(const Method& method, std::string_view task);
// A bad-input Error naming `where` unless `files` gives exactly the inputs `method` reads for
// training (`training`) or for prediction, each an existing file or folder.
void RequireInputs(const Method& method, const InputFiles& files, bool training,
                   std::string_view where);
// The method called `name`; a bad-input Error listing the known ones otherwise.
const Method& FindMethod(std::string_view name);
// Parameters from a YAML file (empty path: all defaults), resolved by `method`.
core::Json ResolveParamsFromFile(const Method& method, const std::filesystem::path& yaml_path);
// The same from YAML text; errors name `source_name`.
core::Json ResolveParamsFromText(const Method& method, std::string_view yaml,
                                 std::string_view source_name);

}  // namespace posebench::methods
