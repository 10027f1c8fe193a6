// `posebench eval --task TASK --dataset D --predictions P [--json OUT]`: scores a prediction file
// (ours or any external method's) with the task's metrics and bootstrap intervals, and reports
// leakage (benchmarks/split.h) against the training set the dataset's split record names (or
// --train-dataset);
// `posebench export-gt --task TASK --dataset D --out FILE`: the ground truth in the same format.
#include <iomanip>
#include <iostream>

#include <CLI/CLI.hpp>

#include "benchmarks/split.h"
#include "benchmarks/tasks.h"
#include "cli/cli.h"
#include "cli/validators.h"
#include "core/json.h"
#include "core/log.h"
#include "core/strings.h"

namespace posebench::cli {
namespace {

void AddEvalCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions& /*globals*/) {
  struct Args {
    std::string task, dataset, predictions, json, train_dataset;
    int resamples = 1000;
    uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  auto* command =
      app.add_subcommand("eval", core::StrCat("Score a prediction file against a dataset (tasks: ",
                                              core::StrJoin(benchmarks::Tasks(), ", "), ")"));
  command->add_option("--task", args->task, "Task, e.g. human_joints")->required();
  command->add_option("--dataset", args->dataset, "Dataset folder")->required();
  command->add_option("--predictions", args->predictions, "Prediction file (docs/formats.md)")
      ->required();
  command->add_option("--json", args->json, "Write every metric, interval and curve here");
  command->add_option("--train-dataset", args->train_dataset,
                      "Training dataset for the leakage report (default: the one the dataset's "
                      "split record names, if any)");
  command->add_option("--bootstrap-resamples", args->resamples, "Bootstrap resamples")
      ->capture_default_str()
      ->check(PositiveNumber());
  command->add_option("--seed", args->seed, "Bootstrap seed")->capture_default_str();
  registry.Add(command, [args] {
    benchmarks::EvalOptions options;
    options.bootstrap.num_resamples = args->resamples;
    options.bootstrap.seed = args->seed;
    const benchmarks::TaskEvaluation evaluation =
        benchmarks::EvaluateTask(args->task, args->dataset, args->predictions, options);
    if (evaluation.missing_frames > 0)
      core::LogWarning("eval: ", evaluation.missing_frames, " of ", evaluation.frames,
                       " frame(s) have no prediction and count as missed");
    std::cout << "| metric | value | 95% interval |\n|---|---|---|\n";
    for (const auto& [name, e] : evaluation.metrics)
      std::cout << "| " << name << " | " << e.value << " | [" << e.ci_low << ", " << e.ci_high
                << "] |\n";
    // The training set: named on the command line, or by the split record the suites write.
    const benchmarks::EvalProtocol protocol =
        benchmarks::EvaluateProtocol(args->dataset, args->train_dataset);
    if (!protocol.warning.empty()) core::LogWarning("eval: ", protocol.warning);
    if (protocol.leakage.is_object() && protocol.leakage.value("flagged", false))
      core::LogWarning("eval: test poses lie within 1 cm of training poses of ",
                       protocol.leakage.value("train_dataset", std::string()));
    std::cout << "\nleakage: " << benchmarks::LeakageLine(protocol.leakage) << '\n';
    if (!args->json.empty()) {
      core::Json json = benchmarks::TaskEvaluationToJson(evaluation);
      json["leakage"] = protocol.leakage;
      json["split"] = protocol.split;
      json["dataset"] = args->dataset;
      json["predictions"] = args->predictions;
      core::WriteJsonFile(args->json, json);
    }
    return 0;
  });

  struct ExportArgs {
    std::string task, dataset, out;
  };
  auto exp = std::make_shared<ExportArgs>();
  auto* export_gt = app.add_subcommand(
      "export-gt", "Write a dataset's ground truth in the task's prediction format");
  export_gt->add_option("--task", exp->task, "Task, e.g. human_joints")->required();
  export_gt->add_option("--dataset", exp->dataset, "Dataset folder")->required();
  export_gt->add_option("--out", exp->out, "Output file")->required();
  registry.Add(export_gt, [exp] {
    benchmarks::ExportGroundTruth(exp->task, exp->dataset, exp->out);
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(70, AddEvalCommand);

}  // namespace
}  // namespace posebench::cli
