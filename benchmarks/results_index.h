// The index of a results folder (results/index.md and results/index.html): one row per suite with
// a results.json in a sub-folder, newest first, giving its date, commit, machine, size, split and
// the best method of each task, linked to the suite's leaderboard. The pages depend only on the
// results files (no clock), so the committed index can be compared with a regenerated one.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "benchmarks/results.h"

namespace posebench::benchmarks {

// One suite of the index: the sub-folder holding its results.json (the leaderboards beside it are
// linked relative to the index) and the results read from it.
struct IndexedSuite {
  std::string folder;
  SuiteResults results;
};

// Every dir/*/results.json, newest first: by date (UTC ISO 8601, so the text order is the time
// order), files without a date after those with one, then by suite name and folder. Sub-folders
// without a results.json, and hidden ones (refresh-results.sh stages a run in results/.SUITE.*),
// are skipped. A malformed results.json is a bad-input error naming the file; `dir` not being a
// folder is one naming `dir`.
std::vector<IndexedSuite> ReadResultsIndex(const std::filesystem::path& dir);

std::string ResultsIndexMarkdown(const std::filesystem::path& dir);
// Self-contained (inline CSS, no scripts, nothing fetched), like the leaderboards.
std::string ResultsIndexHtml(const std::filesystem::path& dir);

struct ResultsIndexSummary {
  std::filesystem::path markdown_path;  // dir/index.md
  std::filesystem::path html_path;      // dir/index.html
  size_t suites = 0;
};

// Reads dir once and writes dir/index.md and dir/index.html, each atomically.
ResultsIndexSummary WriteResultsIndex(const std::filesystem::path& dir);

}  // namespace posebench::benchmarks
