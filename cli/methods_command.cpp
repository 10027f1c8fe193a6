// `posebench train --method M --dataset D --out MODEL [--params FILE.yaml] [--input NAME=FILE]`,
// `posebench predict --method M --model MODEL --dataset D --out P [--task T] [--input NAME=FILE]`
// and `posebench methods`: the methods of methods/method.h, trained and run one at a time.
// `--input` gives a method that reads another method's predictions (`posebench methods` lists
// them) that prediction file of the same dataset.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "core/error.h"
#include "core/strings.h"
#include "methods/method.h"

namespace posebench::cli {
namespace {

// "NAME=FILE" entries of --input as a map; bad-input errors name the option.
methods::InputFiles ParseInputs(const std::vector<std::string>& entries) {
  methods::InputFiles files;
  for (const std::string& entry : entries) {
    const size_t eq = entry.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size())
      throw core::Error::BadInput("--input", core::StrCat("'", entry, "' is not NAME=FILE"));
    if (!files.emplace(entry.substr(0, eq), entry.substr(eq + 1)).second)
      throw core::Error::BadInput("--input",
                                  core::StrCat("input '", entry.substr(0, eq), "' given twice"));
  }
  return files;
}

void AddMethodsCommands(CLI::App& app, CommandRegistry& registry,
                        const GlobalOptions& /*globals*/) {
  std::vector<std::string> names;
  for (const auto& m : methods::Methods()) names.emplace_back(m->name());
  const std::string list = core::StrJoin(names, ", ");

  struct TrainArgs {
    std::string method, dataset, out, params;
    std::vector<std::string> inputs;
  };
  auto train = std::make_shared<TrainArgs>();
  auto* train_command = app.add_subcommand(
      "train", core::StrCat("Train a method on a dataset (methods: ", list, ")"));
  train_command->add_option("--method", train->method, "Method name")->required();
  train_command->add_option("--dataset", train->dataset, "Training dataset folder")->required();
  train_command->add_option("--out", train->out, "Model file to write")->required();
  train_command->add_option("--params", train->params, "Method parameters (YAML map)");
  train_command->add_option("--input", train->inputs,
                            "NAME=FILE: another method's predictions of the training set, for a "
                            "method that trains on them (repeatable)");
  registry.Add(train_command, [train] {
    const methods::Method& method = methods::FindMethod(train->method);
    const core::Json params = methods::ResolveParamsFromFile(method, train->params);
    const methods::InputFiles inputs = ParseInputs(train->inputs);
    methods::RequireInputs(method, inputs, true, "--input");
    const methods::TrainSummary summary = method.Train(train->dataset, params, train->out, inputs);
    std::cout << method.name() << ": trained on " << summary.train_frames << " frame(s)";
    if (summary.validation_frames > 0)
      std::cout << " (+" << summary.validation_frames << " validation)";
    std::cout << " in " << summary.elapsed_s << " s -> " << train->out << '\n';
    if (!summary.details.empty()) std::cout << summary.details.dump() << '\n';
    return 0;
  });

  struct PredictArgs {
    std::string method, model, dataset, out, task;
    std::vector<std::string> inputs;
  };
  auto predict = std::make_shared<PredictArgs>();
  auto* predict_command = app.add_subcommand(
      "predict", "Predict every frame of a dataset with a trained model into a prediction file");
  predict_command->add_option("--method", predict->method, "Method name")->required();
  predict_command->add_option("--model", predict->model, "Model file from `posebench train`")
      ->required();
  predict_command->add_option("--dataset", predict->dataset, "Dataset folder")->required();
  predict_command->add_option("--out", predict->out, "Prediction file (or folder) to write")
      ->required();
  predict_command->add_option(
      "--task", predict->task,
      "Task to predict for (default the method's first; `posebench methods` lists them)");
  predict_command->add_option("--input", predict->inputs,
                              "NAME=FILE: another method's predictions of the dataset, for a "
                              "method that reads them (repeatable)");
  registry.Add(predict_command, [predict] {
    const methods::Method& method = methods::FindMethod(predict->method);
    const std::string task = predict->task.empty() ? method.task() : predict->task;
    methods::RequireTask(method, task);
    const methods::InputFiles inputs = ParseInputs(predict->inputs);
    methods::RequireInputs(method, inputs, false, "--input");
    const methods::PredictSummary summary = method.Predict(
        predict->model, predict->dataset, predict->out, task, ParseInputs(predict->inputs));
    std::cout << method.name() << ": " << summary.frames << " frame(s) in " << summary.elapsed_s
              << " s -> " << predict->out << '\n';
    return 0;
  });

  auto* list_command = app.add_subcommand("methods", "List the methods and their tasks");
  registry.Add(list_command, [] {
    for (const auto& m : methods::Methods()) {
      std::cout << m->name() << "\t" << core::StrJoin(m->tasks(), ",") << "\t" << m->summary();
      for (const methods::MethodInput& input : m->inputs())
        std::cout << " (input " << input.name << ": " << input.task << ", " << input.summary
                  << (input.training ? ", also for training" : "") << ")";
      std::cout << '\n';
    }
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(72, AddMethodsCommands);

}  // namespace
}  // namespace posebench::cli
