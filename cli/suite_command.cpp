// `posebench bench --suite NAME [--out out/NAME] [--cache DIR]`: runs a benchmark suite end to end
// (benchmarks/suite.h). The default output folder is git-ignored, so running a suite in a checkout
// leaves it clean; the committed reference results under results/ are refreshed only on purpose
// (scripts/refresh-results.sh). It is an option of the `bench` command itself, so `bench render`
// and `bench forest` stay subcommands while `bench --suite` needs none.
// `posebench bench --index DIR` writes DIR/index.md and DIR/index.html, the index of every suite's
// results in DIR (benchmarks/results_index.h). A suite run into a folder whose parent already has
// an index.md regenerates that index, so an index, once made, follows the runs written beside it.
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "benchmarks/results_index.h"
#include "benchmarks/suite.h"
#include "cli/bench.h"
#include "cli/cli.h"
#include "core/error.h"
#include "core/log.h"
#include "core/timing.h"
#include "core/version.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

void PrintIndex(const benchmarks::ResultsIndexSummary& summary) {
  std::cout << "index of " << summary.suites << (summary.suites == 1 ? " suite: " : " suites: ")
            << summary.markdown_path.string() << " and " << summary.html_path.string() << '\n';
}

// The folder holding `out_dir` ("." for a bare name; a trailing slash names the same folder).
fs::path ParentFolder(const fs::path& out_dir) {
  fs::path out = out_dir.lexically_normal();
  if (!out.has_filename()) out = out.parent_path();
  return out.has_parent_path() ? out.parent_path() : fs::path(".");
}

// Regenerates the index beside a finished suite run if there is one. The run's own files are
// written by then, so a failure here (another suite's malformed results.json) is a warning.
void RefreshIndexBeside(const fs::path& out_dir) {
  const fs::path dir = ParentFolder(out_dir);
  std::error_code ec;
  if (!fs::is_regular_file(dir / "index.md", ec)) return;
  try {
    PrintIndex(benchmarks::WriteResultsIndex(dir));
  } catch (const core::Error& e) {
    core::LogWarning((dir / "index.md").string(), ": not regenerated: ", e.what());
  }
}

void AddBenchSuiteCommand(CLI::App& app, CommandRegistry& registry,
                          const GlobalOptions& /*globals*/) {
  struct Args {
    std::string suite, out, cache, index;
  };
  auto args = std::make_shared<Args>();
  CLI::App* bench = BenchCommand(app);
  bench->require_subcommand(0, 1);
  CLI::Option* suite_option = bench->add_option(
      "--suite", args->suite, "Run the suite benchmarks/suites/NAME.yaml (or a suite file)");
  CLI::Option* out_option = bench->add_option(
      "--out", args->out,
      "Output folder (default out/NAME; the committed references live in results/NAME)");
  CLI::Option* cache_option = bench->add_option(
      "--cache", args->cache,
      "Dataset and model cache (default $POSEBENCH_CACHE_DIR or ~/.cache/posebench)");
  bench
      ->add_option("--index", args->index,
                   "Write DIR/index.md and DIR/index.html: every DIR/*/results.json, newest first")
      ->excludes(suite_option)
      ->excludes(out_option)
      ->excludes(cache_option);
  registry.Add(bench, [args] {
    if (!args->index.empty()) {
      PrintIndex(benchmarks::WriteResultsIndex(args->index));
      return 0;
    }
    if (args->suite.empty())
      throw core::Error::BadInput(
          "bench", "give --suite NAME, --index DIR or a subcommand (see bench --help)");
    const benchmarks::Suite suite = benchmarks::LoadSuite(benchmarks::FindSuiteFile(args->suite));
    benchmarks::RunSuiteOptions options;
    options.out_dir = args->out.empty() ? std::filesystem::path("out") / suite.name
                                        : std::filesystem::path(args->out);
    options.cache_dir = args->cache;
    options.machine = BenchMachineJson();
    options.commit = core::GetBuildInfo().commit;
    options.date = core::UtcNowIso8601();
    const benchmarks::RunSuiteSummary summary = benchmarks::RunSuite(suite, options);
    std::cout << "bench " << suite.name << ": " << summary.results.entries.size() << " entries in "
              << summary.elapsed_s << " s (datasets generated " << summary.datasets_generated
              << ", reused " << summary.datasets_reused << "; models trained "
              << summary.models_trained << ", reused " << summary.models_reused << ")\n"
              << "leaderboard: " << (options.out_dir / "leaderboard.md").string() << " and "
              << (options.out_dir / "leaderboard.html").string() << '\n';
    RefreshIndexBeside(options.out_dir);
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(85, AddBenchSuiteCommand);

}  // namespace
}  // namespace posebench::cli
