// `posebench compare [--tolerance T] [--use-ci | --ci-overlap] BASE.json NEW.json`: a markdown
// table of every method x metric of two suite results; exit 1 when a metric regressed
// (benchmarks/compare.h), 0 otherwise, 2 for bad files or options.
#include <iostream>

#include <CLI/CLI.hpp>

#include "benchmarks/compare.h"
#include "cli/cli.h"
#include "cli/validators.h"

namespace posebench::cli {
namespace {

void AddCompareCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions& /*globals*/) {
  struct Args {
    std::string base;
    std::string current;
    benchmarks::CompareOptions options;
  };
  auto args = std::make_shared<Args>();
  auto* command = app.add_subcommand(
      "compare", "Compare two results.json files; exit 1 if any metric got worse (for CI gating)");
  command->add_option("BASE", args->base, "Reference results, e.g. results/smoke/results.json")
      ->required();
  command->add_option("NEW", args->current, "Results to check")->required();
  command
      ->add_option("--tolerance", args->options.absolute_tolerance,
                   "Absolute difference that never counts as a regression (default 0)")
      ->check(NonNegativeNumber());
  auto* use_ci = command->add_flag("--use-ci", args->options.use_confidence_intervals,
                                   "Regress only when NEW's value falls outside BASE's confidence "
                                   "interval on the worse side");
  command
      ->add_flag("--ci-overlap", args->options.ci_overlap,
                 "Regress only when NEW's whole confidence interval lies on the worse side of "
                 "BASE's (intervals disjoint): for comparing two methods, machines or runs")
      ->excludes(use_ci);
  registry.Add(command, [args] {
    const benchmarks::SuiteResults base = benchmarks::ReadSuiteResults(args->base);
    const benchmarks::SuiteResults current = benchmarks::ReadSuiteResults(args->current);
    const benchmarks::CompareSummary summary =
        benchmarks::CompareResults(base, current, args->options);
    std::cout << summary.markdown;
    return summary.regressions > 0 ? 1 : 0;
  });
}

POSEBENCH_REGISTER_COMMAND(80, AddCompareCommand);

}  // namespace
}  // namespace posebench::cli
