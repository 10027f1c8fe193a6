// `posebench compare BASE.json NEW.json`: every (task, method, dataset) x metric of two suite
// results side by side, with the difference and a verdict. A metric regresses when NEW is worse
// than BASE by more than the tolerance; with use_confidence_intervals, only when NEW's value also
// lies outside BASE's interval on the worse side; with ci_overlap, only when NEW's whole interval
// lies on the worse side of BASE's whole interval (the two do not overlap). Point values at
// tolerance 0 are for builds that must agree bit for bit (determinism); ci_overlap is for comparing
// two methods, machines or training runs, whose numbers differ by chance. An entry or metric
// present in BASE but missing in NEW regresses.
#pragma once

#include <string>
#include <vector>

#include "benchmarks/results.h"

namespace posebench::benchmarks {

struct CompareOptions {
  double absolute_tolerance = 0.0;  // Differences up to this size never regress.
  bool use_confidence_intervals = false;
  // Regress only when the intervals are disjoint with NEW's on the worse side (for a metric of
  // unknown direction: disjoint either way). A metric without an interval (NaN bounds) counts as
  // the point interval [value, value].
  bool ci_overlap = false;
};

enum class Verdict { kSame, kBetter, kWorse, kChanged, kMissing, kNew };

struct MetricComparison {
  std::string task, method, dataset, metric;
  double base = 0.0;
  double current = 0.0;
  Verdict verdict = Verdict::kSame;
  bool regression = false;
};

struct CompareSummary {
  std::vector<MetricComparison> rows;
  int regressions = 0;
  int improvements = 0;
  std::string markdown;  // The table, ready to print.
};

CompareSummary CompareResults(const SuiteResults& base, const SuiteResults& current,
                              const CompareOptions& options = {});

}  // namespace posebench::benchmarks
