// Parameter sweeps among a suite's entries, for the leaderboards: runs of one method on one task
// and test set whose resolved parameters differ in exactly one numeric key, shown as each metric
// of the task against that key (as the pose-correction paper's Fig. 5 plots msJE against the
// weight λ and against the number of clusters K). Found from the results alone; no method named.
#pragma once

#include <string>
#include <vector>

#include "benchmarks/results.h"

namespace posebench::benchmarks::internal {

// A sweep needs at least this many distinct values of its key in one series.
inline constexpr size_t kMinSweepPoints = 3;

// One line of a sweep plot: entries of one method (and upstream inputs) whose parameters agree
// except for the sweep's key, by ascending key value.
struct SweepSeries {
  std::string label;  // The method (EntryLabel without the run id), with the fixed parameters
                      // that tell it from another series of the same method in the sweep.
  std::vector<double> x;
  std::vector<const ResultEntry*> entries;  // entries[i] has the key at x[i].
};

struct Sweep {
  std::string task, dataset, key;
  std::vector<SweepSeries> series;  // In the order their first entries appear in the results.
};

// Every sweep of `results`, in the order of their first entries. The pointers point into
// `results`. Entries with equal parameters (the same point twice) count once, the first kept.
std::vector<Sweep> FindSweeps(const SuiteResults& results);

// The metrics a sweep is plotted for: the task's metrics (TaskMetricNames) that its entries
// have; for a task the benchmarks do not define, every metric of its entries, by name.
std::vector<std::string> SweepMetrics(const Sweep& sweep);

// An SVG plot of `metric` against the sweep's key, one line per series with the 95% intervals as
// error bars; x on a log scale when the values are positive and span two decades or more.
std::string SweepSvg(const Sweep& sweep, const std::string& metric);

// The sweep as a Markdown table: one row per series and key value, one column per metric.
std::string SweepMarkdown(const Sweep& sweep);

// The opening of a standalone SVG of `w` x `h` pixels on white, titled `title` (accessible title
// and a bold heading at x = `left`), shared by the leaderboard's plots.
std::string SvgOpening(double w, double h, double left, const std::string& title);

// The colour of the k-th line of a leaderboard plot.
const char* SeriesColour(size_t k);

}  // namespace posebench::benchmarks::internal
