// scikit-learn's RandomForestClassifier as a second reference for the forest benchmark
// (forest/bench.cpp, docs/forest.md): the same dense classification data, trained and scored by
// Debian's own python3 (/usr/bin/python3, which need not be the first python3 on PATH) with
// python3-sklearn, in a child process. Nothing of scikit-learn is linked into posebench.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace posebench::forest {

struct ScikitLearnOptions {
  std::string python = "/usr/bin/python3";
  int trees = 10;              // n_estimators
  int max_depth = 20;          // max_depth
  int max_features = 8;        // max_features: candidate features per node
  int min_samples_split = 10;  // min_samples_split
  bool bootstrap = true;
  // criterion: "entropy" scores splits by Shannon information gain, as ShannonObjective does
  // (scikit-learn's own default is "gini").
  std::string criterion = "entropy";
  int n_jobs = 2;
  uint64_t seed = 1;  // random_state (taken modulo 2^32)
};

struct ScikitLearnSummary {
  bool available = false;  // false: python3 or scikit-learn missing; `reason` says which.
  std::string reason;
  std::string version;       // sklearn.__version__
  double train_s = 0.0;      // Wall time of fit() alone (no import, no data loading).
  double train_cpu_s = 0.0;  // Process CPU time of fit() (all its threads).
  double accuracy = 0.0;     // On the test rows.
  int n_jobs = 0;
  std::string criterion;  // As run.
};

// Rows are sample-major (num_samples x features, float32), labels in [0, classes). Writes the data
// to a temporary folder as raw little-endian arrays, runs the script there and reads its result.
// Throws core::Error (Internal) when the child fails for another reason than a missing module.
ScikitLearnSummary RunScikitLearnForest(std::span<const float> train_rows,
                                        std::span<const int32_t> train_labels,
                                        std::span<const float> test_rows,
                                        std::span<const int32_t> test_labels, int features,
                                        const ScikitLearnOptions& options);

}  // namespace posebench::forest
