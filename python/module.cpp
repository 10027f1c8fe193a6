// The `posebench` Python module (docs/python.md): errors, generation, scoring and prediction files
// here; datasets in python/datasets.cpp, forests in python/forest.cpp. Every function calls the
// library code the CLI calls, so results and error messages are the CLI's.
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "benchmarks/split.h"
#include "benchmarks/tasks.h"
#include "core/error.h"
#include "core/json.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/version.h"
#include "metrics/prediction_files.h"
#include "python/bindings.h"
#include "scenes/generate.h"
#include "scenes/generators.h"

namespace posebench::python {
namespace {

namespace fs = std::filesystem;

// posebench.Error (RuntimeError) for every core::Error; posebench.BadInputError (also a
// ValueError) for bad input, which the CLI answers with exit code 2. The text is the CLI's message
// without its "posebench: error: " prefix.
PyObject* g_error = nullptr;
PyObject* g_bad_input_error = nullptr;

// Runs with the default thread pool resized to `threads` (when given), then restores it.
class ScopedThreads {
 public:
  explicit ScopedThreads(std::optional<int> threads) {
    if (!threads) return;
    if (*threads < 1) throw core::Error::BadInput("threads", "must be >= 1");
    previous_ = core::DefaultThreadCount();
    core::SetDefaultThreadCount(*threads);
  }
  ~ScopedThreads() {
    if (previous_ > 0) core::SetDefaultThreadCount(previous_);
  }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int previous_ = 0;
};

// quiet: like the CLI's --quiet, warnings and errors only for the duration of one call.
class ScopedQuiet {
 public:
  explicit ScopedQuiet(bool quiet) : previous_(core::GetLogLevel()), quiet_(quiet) {
    if (quiet_ && core::LogEnabled(core::LogLevel::kInfo))
      core::SetLogLevel(core::LogLevel::kWarning);
  }
  ~ScopedQuiet() {
    if (quiet_) core::SetLogLevel(previous_);
  }
  ScopedQuiet(const ScopedQuiet&) = delete;
  ScopedQuiet& operator=(const ScopedQuiet&) = delete;

 private:
  core::LogLevel previous_;
  bool quiet_;
};

scenes::Shard ShardArgument(const py::object& shard) {
  if (shard.is_none()) return {};
  if (py::isinstance<py::str>(shard)) return scenes::ParseShard(shard.cast<std::string>(), "shard");
  const auto pair = shard.cast<std::pair<int, int>>();
  return scenes::ParseShard(core::StrCat(pair.first, "/", pair.second), "shard");
}

py::object JsonToPython(const core::Json& json) {
  return py::module_::import("json").attr("loads")(json.dump());
}

py::dict Generate(const fs::path& config, const fs::path& out, std::optional<int64_t> frames,
                  const py::object& shard, std::optional<int> threads, bool resume, bool quiet) {
  scenes::GenerateRunOptions options;
  if (frames && *frames <= 0) throw core::Error::BadInput("frames", "must be positive");
  options.frames = frames;
  options.shard = ShardArgument(shard);
  options.resume = resume;
  if (quiet) {
    options.progress.mode = core::ProgressMode::kSilent;
  } else {
    // The CLI's progress (core/progress.h), written to sys.stderr so notebooks show it too.
    options.progress.sink = [](std::string_view text) {
      py::gil_scoped_acquire gil;
      py::module_::import("sys").attr("stderr").attr("write")(std::string(text));
    };
  }
  scenes::GenerateRunSummary summary;
  {
    py::gil_scoped_release release;
    const ScopedThreads scoped(threads);
    const ScopedQuiet silence(quiet);
    summary = scenes::GenerateFromConfig(config, out, options);
  }
  py::dict d;
  d["kind"] = summary.kind;
  d["frames"] = summary.frames;
  d["shard"] = core::StrCat(summary.shard.index, "/", summary.shard.count);
  d["frames_in_shard"] = summary.writer.frames_in_shard;
  d["frames_generated"] = summary.writer.frames_generated;
  d["frames_skipped"] = summary.writer.frames_skipped;
  d["elapsed_s"] = summary.writer.elapsed_s;
  d["frames_per_s"] = summary.writer.frames_per_s;
  d["threads"] = summary.threads;
  d["out"] = out;
  d["summary"] = scenes::GenerateRunLine(summary, out);
  return d;
}

// The dict `posebench eval --json` writes (benchmarks::TaskEvaluationToJson, the protocol report of
// benchmarks::EvaluateProtocol, and the dataset and predictions as given).
py::object Evaluate(const std::string& task, const fs::path& dataset, const fs::path& predictions,
                    int bootstrap_resamples, uint64_t seed, std::optional<int> threads,
                    const std::optional<fs::path>& train_dataset) {
  if (bootstrap_resamples <= 0)
    throw core::Error::BadInput("bootstrap_resamples", "must be positive");
  benchmarks::EvalOptions options;
  options.bootstrap.num_resamples = bootstrap_resamples;
  options.bootstrap.seed = seed;
  core::Json json;
  {
    py::gil_scoped_release release;
    const ScopedThreads scoped(threads);
    const benchmarks::TaskEvaluation evaluation =
        benchmarks::EvaluateTask(task, dataset, predictions, options);
    json = benchmarks::TaskEvaluationToJson(evaluation);
    const benchmarks::EvalProtocol protocol =
        benchmarks::EvaluateProtocol(dataset, train_dataset.value_or(fs::path()));
    json["leakage"] = protocol.leakage;
    json["split"] = protocol.split;
  }
  json["dataset"] = dataset.string();
  json["predictions"] = predictions.string();
  return JsonToPython(json);
}

metrics::JointSet JointsArgument(const py::handle& value, const std::string& where) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw core::Error::BadInput(where, "joints must be a (joints, 3) array of metres");
  metrics::JointSet set(a.shape(0), 3);
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) set.data()[i] = p[i];
  return set;
}

// joints: (frames, J, 3) array (frame k = row k) or {frame: (J, 3)}; NaN rows are written as null
// (not predicted).
void WriteJointPredictions(const fs::path& path, const py::object& joints) {
  std::map<int64_t, metrics::JointPredictionFrame> frames;
  if (py::isinstance<py::dict>(joints)) {
    for (const auto& [key, value] : joints.cast<py::dict>()) {
      const auto frame = key.cast<int64_t>();
      if (frame < 0) throw core::Error::BadInput("joints", "frame indices must be >= 0");
      frames[frame].joints = JointsArgument(value, core::StrCat("joints[", frame, "]"));
    }
  } else {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(joints);
    if (!a || a.ndim() != 3 || a.shape(2) != 3)
      throw core::Error::BadInput("joints",
                                  "must be a (frames, joints, 3) array or a dict frame -> "
                                  "(joints, 3) array");
    for (py::ssize_t f = 0; f < a.shape(0); ++f) {
      metrics::JointSet set(a.shape(1), 3);
      for (py::ssize_t j = 0; j < a.shape(1); ++j) {
        for (int c = 0; c < 3; ++c) set(j, c) = a.at(f, j, c);
      }
      frames[f].joints = std::move(set);
    }
  }
  py::gil_scoped_release release;
  metrics::WriteJointPredictions(path, frames);
}

py::dict ReadJointPredictions(const fs::path& path, int num_joints) {
  std::map<int64_t, metrics::JointPredictionFrame> frames;
  {
    py::gil_scoped_release release;
    frames = metrics::ReadJointPredictions(path, num_joints);
  }
  py::dict out;
  for (const auto& [frame, entry] : frames) {
    py::array_t<double> joints({static_cast<py::ssize_t>(entry.joints.rows()), py::ssize_t{3}});
    auto r = joints.mutable_unchecked<2>();
    for (Eigen::Index j = 0; j < entry.joints.rows(); ++j) {
      for (int c = 0; c < 3; ++c) r(j, c) = entry.joints(j, c);
    }
    out[py::int_(frame)] = joints;
  }
  return out;
}

}  // namespace

void BindEvaluation(py::module_& m) {
  m.def("generate", &Generate, py::arg("config"), py::arg("out"), py::kw_only(),
        py::arg("frames") = py::none(), py::arg("shard") = py::none(),
        py::arg("threads") = py::none(), py::arg("resume") = false, py::arg("quiet") = false,
        R"doc(
Generates a dataset from a config, as `posebench generate CONFIG --out OUT` does: same files,
byte for byte. frames overrides the config's count; shard is "I/N" or (I, N); threads sizes the
thread pool for this call (default: $POSEBENCH_THREADS or all cores); resume continues an
interrupted run. Progress goes to sys.stderr unless quiet. Returns the run's summary as a dict.)doc");
  m.def("evaluate", &Evaluate, py::arg("task"), py::arg("dataset"), py::arg("predictions"),
        py::kw_only(), py::arg("bootstrap_resamples") = 1000, py::arg("seed") = 1,
        py::arg("threads") = py::none(), py::arg("train_dataset") = py::none(),
        R"doc(
Scores a prediction file against a dataset, as `posebench eval --task TASK --dataset D
--predictions P [--train-dataset T] --json OUT` does; returns the dict that command writes:
"metrics" (name -> {"value", "ci_low", "ci_high", ...}), "curves", "frames", "missing_frames",
"leakage" (None when no training set is known), "split", ...)doc");
  m.def("tasks", &benchmarks::Tasks, "The tasks evaluate() knows");
  m.def(
      "kinds",
      [] {
        std::vector<std::string> names;
        for (const auto& kind : scenes::DatasetKinds()) names.push_back(kind.name);
        return names;
      },
      "The dataset kinds generate() can write");
  m.def("write_joint_predictions", &WriteJointPredictions, py::arg("path"), py::arg("joints"),
        R"doc(
Writes a joint prediction file (docs/formats.md) for evaluate(..., task="human_joints"): joints is
a (frames, 20, 3) array (row k = frame k) or a dict frame -> (20, 3) array, camera-frame metres in
the canonical joint order; a NaN row means "not predicted". Written atomically.)doc");
  m.def("read_joint_predictions", &ReadJointPredictions, py::arg("path"),
        py::arg("num_joints") = 20, "A joint prediction file as a dict frame -> (20, 3) array");
  m.def(
      "set_threads",
      [](int threads) {
        if (threads < 1) throw core::Error::BadInput("threads", "must be >= 1");
        core::SetDefaultThreadCount(threads);
      },
      py::arg("threads"),
      "Sizes posebench's thread pool (default: $POSEBENCH_THREADS or all cores)");
  m.def("threads", &core::DefaultThreadCount, "Threads of posebench's thread pool");
}

}  // namespace posebench::python

PYBIND11_MODULE(posebench, m) {
  namespace py = pybind11;
  using posebench::python::g_bad_input_error;
  using posebench::python::g_error;
  m.doc() =
      "posebench: synthetic pose-estimation datasets as numpy arrays, generation, scoring, "
      "prediction files, forest inference and body-model fitting (docs/python.md)";
  m.attr("__version__") = posebench::core::GetBuildInfo().version;

  g_error = PyErr_NewExceptionWithDoc(
      "posebench.Error", "A posebench error; the message is the one the posebench CLI prints.",
      PyExc_RuntimeError, nullptr);
  const py::tuple bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
  g_bad_input_error = PyErr_NewExceptionWithDoc(
      "posebench.BadInputError",
      "Bad input (a file, key or argument), which the CLI answers with exit code 2.", bases.ptr(),
      nullptr);
  if (g_error == nullptr || g_bad_input_error == nullptr) throw py::error_already_set();
  m.attr("Error") = py::handle(g_error);
  m.attr("BadInputError") = py::handle(g_bad_input_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const posebench::core::Error& e) {
      PyErr_SetString(
          e.kind() == posebench::core::ErrorKind::kBadInput ? g_bad_input_error : g_error,
          e.what());
    }
  });

  posebench::python::BindDatasets(m);
  posebench::python::BindForest(m);
  posebench::python::BindEvaluation(m);
  posebench::python::BindImagePredictions(m);
  posebench::python::BindFitting(m);
}
