#include "forest/sklearn_reference.h"

#include <cstdlib>
#include <filesystem>

#include <sys/wait.h>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/temp_dir.h"

namespace posebench::forest {
namespace {

// Exit status of the script when numpy or scikit-learn cannot be imported.
constexpr int kMissingModule = 3;

// Reads the arrays next to it, trains, scores and writes result.json. fit() alone is timed.
constexpr const char* kScript = R"PY(import json, os, sys, time
folder = sys.argv[1]
try:
    import numpy as np
    import sklearn
    from sklearn.ensemble import RandomForestClassifier
except ImportError as e:
    print("cannot import %s" % e.name, file=sys.stderr)
    sys.exit(3)
meta = json.load(open(os.path.join(folder, "meta.json")))
f = meta["features"]
def load(name, dtype):
    return np.fromfile(os.path.join(folder, name), dtype=dtype)
x_train = load("train_x.f32", "<f4").reshape(-1, f)
y_train = load("train_y.i32", "<i4")
x_test = load("test_x.f32", "<f4").reshape(-1, f)
y_test = load("test_y.i32", "<i4")
forest = RandomForestClassifier(n_estimators=meta["trees"], max_depth=meta["max_depth"],
                                max_features=meta["max_features"],
                                min_samples_split=meta["min_samples_split"],
                                bootstrap=meta["bootstrap"], criterion=meta["criterion"],
                                n_jobs=meta["n_jobs"], random_state=meta["seed"])
wall, cpu = time.perf_counter(), time.process_time()
forest.fit(x_train, y_train)
wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
accuracy = float((forest.predict(x_test) == y_test).mean())
json.dump({"version": sklearn.__version__, "train_s": wall, "train_cpu_s": cpu,
           "accuracy": accuracy, "n_jobs": meta["n_jobs"], "criterion": forest.criterion},
          open(os.path.join(folder, "result.json"), "w"))
)PY";

template <typename T>
std::string_view Bytes(std::span<const T> values) {
  return {reinterpret_cast<const char*>(values.data()), values.size_bytes()};
}

}  // namespace

ScikitLearnSummary RunScikitLearnForest(std::span<const float> train_rows,
                                        std::span<const int32_t> train_labels,
                                        std::span<const float> test_rows,
                                        std::span<const int32_t> test_labels, int features,
                                        const ScikitLearnOptions& options) {
  if (features <= 0 || train_rows.size() != train_labels.size() * static_cast<size_t>(features) ||
      test_rows.size() != test_labels.size() * static_cast<size_t>(features))
    throw core::Error::Internal("RunScikitLearnForest: rows do not match labels x features");
  ScikitLearnSummary summary;
  std::error_code ec;
  if (!std::filesystem::exists(options.python, ec)) {
    summary.reason = core::StrCat(options.python, " does not exist");
    return summary;
  }
  core::ScopedTempDir folder("posebench-sklearn");
  const core::Durability fast = core::Durability::kRename;
  core::WriteFileAtomically(folder / "train_x.f32", Bytes(train_rows), fast);
  core::WriteFileAtomically(folder / "train_y.i32", Bytes(train_labels), fast);
  core::WriteFileAtomically(folder / "test_x.f32", Bytes(test_rows), fast);
  core::WriteFileAtomically(folder / "test_y.i32", Bytes(test_labels), fast);
  const core::Json meta = {{"features", features},
                           {"trees", options.trees},
                           {"max_depth", options.max_depth},
                           {"max_features", options.max_features},
                           {"min_samples_split", options.min_samples_split},
                           {"bootstrap", options.bootstrap},
                           {"criterion", options.criterion},
                           {"n_jobs", options.n_jobs},
                           {"seed", options.seed % (uint64_t{1} << 32)}};
  core::WriteFileAtomically(folder / "meta.json", meta.dump(), fast);
  core::WriteFileAtomically(folder / "reference.py", kScript, fast);
  const std::filesystem::path log = folder / "log.txt";
  const std::string command = core::StrCat(core::ShellQuote(options.python), " -I ",
                                           core::ShellQuote((folder / "reference.py").string()),
                                           " ", core::ShellQuote(folder.path().string()), " >",
                                           core::ShellQuote(log.string()), " 2>&1");
  const int status = std::system(command.c_str());
  const int code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::string output;
  if (std::filesystem::exists(log, ec)) output = core::ReadFileToString(log);
  while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
  if (code == kMissingModule) {
    summary.reason = core::StrCat(options.python, ": ", output, " (Debian python3-sklearn)");
    return summary;
  }
  if (code != 0)
    throw core::Error::Internal(
        core::StrCat("scikit-learn reference failed (exit ", code, "): ", output));
  const core::Json result = core::ReadJsonFile(folder / "result.json");
  summary.available = true;
  summary.version = result.at("version").get<std::string>();
  summary.train_s = result.at("train_s").get<double>();
  summary.train_cpu_s = result.at("train_cpu_s").get<double>();
  summary.accuracy = result.at("accuracy").get<double>();
  summary.n_jobs = result.at("n_jobs").get<int>();
  summary.criterion = result.at("criterion").get<std::string>();
  return summary;
}

}  // namespace posebench::forest
