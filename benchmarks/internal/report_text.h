// Text pieces shared by the pages the benchmarks module writes (leaderboards, results index):
// HTML escaping and the "value [ci_low, ci_high]" form of an estimate. Numbers are printed with a
// fixed number of digits so that the pages are byte-identical across runs and machines.
#pragma once

#include <string>
#include <string_view>

#include "metrics/statistics.h"

namespace posebench::benchmarks::internal {

// `&`, `<`, `>` and `"` as HTML entities: safe in element text and in quoted attribute values.
std::string EscapeHtml(std::string_view text);

// `value` with `digits` decimals; "n/a" for NaN (a metric with no frame), "inf" / "-inf".
std::string FormatNumber(double value, int digits = 3);

// "0.268 [0.239, 0.295]": the value and its 95% bootstrap interval.
std::string FormatEstimate(const metrics::Estimate& estimate);

}  // namespace posebench::benchmarks::internal
