#include "benchmarks/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/strings.h"

namespace posebench::benchmarks {
namespace {

std::string Key(const ResultEntry& e) {
  return core::StrCat(e.task, "\x1f", e.method, "\x1f", e.dataset, "\x1f", e.run);
}

// The method column: a run id tells two runs of one method apart.
std::string MethodColumn(const ResultEntry& e) {
  return e.run.empty() ? e.method : core::StrCat(e.method, " [", e.run, "]");
}

std::string Format(double value) {
  if (std::isnan(value)) return "—";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4g", value);
  return buffer;
}

const char* VerdictText(const MetricComparison& row) {
  switch (row.verdict) {
    case Verdict::kSame:
      return "same";
    case Verdict::kBetter:
      return "better";
    case Verdict::kWorse:
      return row.regression ? "**WORSE**" : "worse (within tolerance)";
    case Verdict::kChanged:
      return row.regression ? "**CHANGED**" : "changed (within tolerance)";
    case Verdict::kMissing:
      return "**MISSING**";
    case Verdict::kNew:
      return "new";
  }
  return "?";
}

struct Interval {
  double low, high;
};

// The estimate's confidence interval; the point value where the interval is missing (NaN).
Interval IntervalOf(const metrics::Estimate& e) {
  if (std::isnan(e.ci_low) || std::isnan(e.ci_high)) return {e.value, e.value};
  return {std::min(e.ci_low, e.value), std::max(e.ci_high, e.value)};
}

MetricComparison Compare(const ResultEntry& entry, const std::string& name,
                         const metrics::Estimate& base, const metrics::Estimate& current,
                         const CompareOptions& options) {
  MetricComparison row{entry.task, MethodColumn(entry), entry.dataset,
                       name,       base.value,          current.value};
  const bool base_nan = std::isnan(base.value);
  const bool current_nan = std::isnan(current.value);
  if (base_nan || current_nan) {
    row.verdict = base_nan && current_nan ? Verdict::kSame : Verdict::kChanged;
    row.regression = current_nan && !base_nan;
    return row;
  }
  const double diff = current.value - base.value;
  if (diff == 0.0) return row;
  const MetricDirection direction = DirectionOf(name);
  const bool worse = (direction == MetricDirection::kHigherIsBetter && diff < 0) ||
                     (direction == MetricDirection::kLowerIsBetter && diff > 0);
  if (direction == MetricDirection::kUnknown) {
    row.verdict = Verdict::kChanged;
  } else {
    row.verdict = worse ? Verdict::kWorse : Verdict::kBetter;
  }
  if (row.verdict == Verdict::kBetter) return row;
  bool beyond = std::abs(diff) > options.absolute_tolerance;
  if (options.ci_overlap) {
    const Interval b = IntervalOf(base);
    const Interval c = IntervalOf(current);
    const bool below = c.high < b.low;
    const bool above = c.low > b.high;
    const bool disjoint_worse = direction == MetricDirection::kHigherIsBetter  ? below
                                : direction == MetricDirection::kLowerIsBetter ? above
                                                                               : (below || above);
    beyond = beyond && disjoint_worse;
  } else if (options.use_confidence_intervals) {
    const bool outside = direction == MetricDirection::kHigherIsBetter ? current.value < base.ci_low
                         : direction == MetricDirection::kLowerIsBetter
                             ? current.value > base.ci_high
                             : (current.value < base.ci_low || current.value > base.ci_high);
    beyond = beyond && outside;
  }
  row.regression = beyond;
  return row;
}

}  // namespace

CompareSummary CompareResults(const SuiteResults& base, const SuiteResults& current,
                              const CompareOptions& options) {
  CompareSummary summary;
  std::map<std::string, const ResultEntry*> current_by_key;
  for (const auto& entry : current.entries) current_by_key[Key(entry)] = &entry;
  std::map<std::string, bool> base_keys;
  for (const auto& entry : base.entries) {
    base_keys[Key(entry)] = true;
    const auto found = current_by_key.find(Key(entry));
    for (const auto& [name, estimate] : entry.metrics) {
      const ResultEntry* now = found == current_by_key.end() ? nullptr : found->second;
      const auto metric = now ? now->metrics.find(name) : decltype(entry.metrics.end()){};
      if (now == nullptr || metric == now->metrics.end()) {
        summary.rows.push_back({entry.task, MethodColumn(entry), entry.dataset, name,
                                estimate.value, std::nan(""), Verdict::kMissing, true});
        continue;
      }
      summary.rows.push_back(Compare(entry, name, estimate, metric->second, options));
    }
    if (found != current_by_key.end()) {
      for (const auto& [name, estimate] : found->second->metrics) {
        if (entry.metrics.count(name) == 0) {
          summary.rows.push_back({entry.task, MethodColumn(entry), entry.dataset, name,
                                  std::nan(""), estimate.value, Verdict::kNew, false});
        }
      }
    }
  }
  for (const auto& entry : current.entries) {
    if (base_keys.count(Key(entry)) != 0) continue;
    for (const auto& [name, estimate] : entry.metrics) {
      summary.rows.push_back({entry.task, MethodColumn(entry), entry.dataset, name, std::nan(""),
                              estimate.value, Verdict::kNew, false});
    }
  }

  std::ostringstream md;
  md << "| task | method | dataset | metric | base | new | Δ | verdict |\n";
  md << "|---|---|---|---|---:|---:|---:|---|\n";
  for (const auto& row : summary.rows) {
    summary.regressions += row.regression;
    summary.improvements += row.verdict == Verdict::kBetter;
    md << "| " << row.task << " | " << row.method << " | " << row.dataset << " | " << row.metric
       << " | " << Format(row.base) << " | " << Format(row.current) << " | "
       << (std::isnan(row.base) || std::isnan(row.current) ? "—" : Format(row.current - row.base))
       << " | " << VerdictText(row) << " |\n";
  }
  md << "\nRegression: "
     << (options.ci_overlap ? "NEW's confidence interval wholly on the worse side of BASE's"
         : options.use_confidence_intervals ? "NEW's value outside BASE's confidence interval"
                                            : "any worse point value")
     << (options.absolute_tolerance > 0 ? core::StrCat(" by more than ", options.absolute_tolerance)
                                        : std::string())
     << ".\n"
     << summary.rows.size() << " metrics compared: " << summary.regressions << " regressed, "
     << summary.improvements << " improved.\n";
  summary.markdown = md.str();
  return summary;
}

}  // namespace posebench::benchmarks
