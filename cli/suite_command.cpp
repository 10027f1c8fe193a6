// `posebench bench --suite NAME [--out out/NAME] [--cache DIR]`: runs a benchmark suite end to end
// (benchmarks/suite.h). The default output folder is git-ignored, so running a suite in a checkout
// leaves it clean; the committed reference results under results/ are refreshed only on purpose
// (scripts/refresh-results.sh). It is an option of the `bench` command itself, so `bench render`
// and `bench forest` stay subcommands while `bench --suite` needs none.
#include <iostream>

#include <CLI/CLI.hpp>

#include "benchmarks/suite.h"
#include "cli/bench.h"
#include "cli/cli.h"
#include "core/error.h"
#include "core/timing.h"
#include "core/version.h"

namespace posebench::cli {
namespace {

void AddBenchSuiteCommand(CLI::App& app, CommandRegistry& registry,
                          const GlobalOptions& /*globals*/) {
  struct Args {
    std::string suite, out, cache;
  };
  auto args = std::make_shared<Args>();
  CLI::App* bench = BenchCommand(app);
  bench->require_subcommand(0, 1);
  bench->add_option("--suite", args->suite,
                    "Run the suite benchmarks/suites/NAME.yaml (or a suite file)");
  bench->add_option(
      "--out", args->out,
      "Output folder (default out/NAME; the committed references live in results/NAME)");
  bench->add_option("--cache", args->cache,
                    "Dataset and model cache (default $POSEBENCH_CACHE_DIR or ~/.cache/posebench)");
  registry.Add(bench, [args] {
    if (args->suite.empty())
      throw core::Error::BadInput("bench", "give --suite NAME or a subcommand (see bench --help)");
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
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(85, AddBenchSuiteCommand);

}  // namespace
}  // namespace posebench::cli
