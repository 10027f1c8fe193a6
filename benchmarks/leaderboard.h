// Leaderboards of a suite's results: a markdown table per task (every metric with its 95%
// interval, timings, paper figures for context), and a self-contained HTML page (inline CSS and
// SVG, no scripts, no external resources) with the same tables and plots of the curves. Runs of
// one method that differ in one numeric parameter get a section of their own: a table, and plots
// of the task's metrics against that parameter (benchmarks/internal/sweep_plot.h).
#pragma once

#include <filesystem>
#include <string>

#include "benchmarks/results.h"

namespace posebench::benchmarks {

std::string LeaderboardMarkdown(const SuiteResults& results);
std::string LeaderboardHtml(const SuiteResults& results);
void WriteLeaderboardMarkdown(const std::filesystem::path& path, const SuiteResults& results);
void WriteLeaderboardHtml(const std::filesystem::path& path, const SuiteResults& results);

// An SVG line plot of one curve per entry (x, y from each entry's curve `name`); empty when no
// entry has it.
std::string CurveSvg(const SuiteResults& results, const std::string& curve_name,
                     const std::string& title);

}  // namespace posebench::benchmarks
