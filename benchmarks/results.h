// The results file of a benchmark suite, results/<suite>/results.json: which suite, commit and
// machine, and one entry per (task, method, dataset) with every metric's value and bootstrap CI.
//
//   {"suite": "smoke", "commit": "...", "date": "2026-12-22T07:05:00Z", "machine": {...},
//    "entries": [{"task": "human_joints", "method": "shotton_parts", "dataset":
//    "human_depth_quick",
//                 "metrics": {"mAP@0.10": {"value": 0.61, "ci_low": 0.58, "ci_high": 0.64}, ...},
//                 "timings": {"train_s": 12.5, ...},
//                 "split": {"train": ..., "test": ..., "disjoint": true, ...},
//                 "leakage": {"nearest_train_pose_m": {"p5": ..., "p50": ..., "p95": ...}, ...},
//                 "params": {...},
//                 "run": "parts", "inputs": {"estimates": {"run": "parts", ...}}}]}
// (run and inputs only for a named or chained run, benchmarks/suite.h).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/json.h"
#include "metrics/statistics.h"

namespace posebench::benchmarks {

// A curve of an entry for the leaderboard plots (worst-joint accuracy over D, accuracy per joint):
// y[i] at x[i]; x_names, when not empty, names each x (e.g. joints). Never compared.
struct Curve {
  std::string x_label;
  std::string y_label;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<std::string> x_names;
};

struct ResultEntry {
  std::string task;
  std::string method;
  std::string dataset;
  std::map<std::string, metrics::Estimate> metrics;
  std::map<std::string, double> timings_s;  // Wall-clock timings; never compared (machines differ).
  std::map<std::string, Curve> curves;      // Optional "curves" member; never compared.
  // Optional members, null when absent; never compared. split: {train, test, declared, disjoint,
  // shared_shapes, shared_clip_frames, camera_overlap}; leakage: benchmarks/split.h LeakageJson;
  // params: the method's resolved parameters.
  core::Json split = nullptr;
  core::Json leakage = nullptr;
  core::Json params = nullptr;
  // The suite run's id, empty when it has none; part of the entry's identity (two chained runs of
  // one method differ by it). inputs: a chained run's upstream predictions
  // (benchmarks/internal/run_chain.h InputsJson), null otherwise.
  std::string run{};
  core::Json inputs = nullptr;
};

// What a reader calls an entry: its method; for a chained run with the runs it reads
// ("identity ← parts"), for another named run with its id ("msig_corr [msig_d16]").
std::string EntryLabel(const ResultEntry& entry);

struct SuiteResults {
  std::string suite;
  std::string commit;
  std::string date;  // UTC ISO 8601 of the run; empty in files written before it was recorded.
  core::Json machine = core::Json::object();
  std::vector<ResultEntry> entries;
};

// Refuses a file that lacks a required key or has a wrong type, naming the file and key.
SuiteResults ReadSuiteResults(const std::filesystem::path& path);
SuiteResults SuiteResultsFromJson(const core::Json& json, std::string_view where);
core::Json SuiteResultsToJson(const SuiteResults& results);
void WriteSuiteResults(const std::filesystem::path& path, const SuiteResults& results);
core::Json CurveToJson(const Curve& curve);
Curve CurveFromJson(const core::Json& json, std::string_view where);

// Whether larger values of a metric are better, from its name: accuracies, AP and F-measure are
// higher-is-better; errors (msJE, names ending in "error" or "_m") lower-is-better. Unknown names
// give kUnknown, and any change of them counts as a regression.
enum class MetricDirection { kHigherIsBetter, kLowerIsBetter, kUnknown };
MetricDirection DirectionOf(std::string_view metric_name);

}  // namespace posebench::benchmarks
