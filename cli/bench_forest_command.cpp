// `posebench bench forest --json FILE`: the forest engine against OpenCV's RTrees on the same
// dense task in the same run, depth-feature throughput, MSIG versus Shannon, and inference speed.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/bench.h"
#include "cli/cli.h"
#include "forest/bench.h"

namespace posebench::cli {
namespace {

void AddBenchForestCommand(CLI::App& app, CommandRegistry& registry,
                           const GlobalOptions& /*globals*/) {
  CLI::App* command = BenchCommand(app)->add_subcommand(
      "forest", "Forest training vs OpenCV RTrees, depth features, MSIG vs Shannon, inference");
  auto json = std::make_shared<std::string>();
  auto options = std::make_shared<forest::BenchOptions>();
  auto quick = std::make_shared<bool>(false);
  command->add_option("--json", *json, "Write the results as one JSON object to this file")
      ->required();
  command->add_flag("--quick", *quick, "A small run (smoke test): 20k dense samples, 8 images");
  command->add_option("--seed", options->seed, "Seed of the generated data and forests");
  command->add_flag("!--no-opencv", options->run_opencv, "Skip the OpenCV reference");
  command->add_flag("!--no-sklearn", options->run_sklearn,
                    "Skip the scikit-learn reference (run when /usr/bin/python3 has it)");
  auto skip = std::make_shared<std::vector<std::string>>();
  command
      ->add_option("--skip", *skip,
                   "Parts to leave out (shorter runs): dense, dense-1-thread (on more than one "
                   "thread, then no like-for-like speedup_vs_opencv), shannon, msig, inference")
      ->check(CLI::IsMember({"dense", "dense-1-thread", "shannon", "msig", "inference"}));
  command->add_option("--save-model", options->save_model,
                      "Also save the 3-tree depth-feature forest to this model file");
  registry.Add(command, [json, options, quick, skip] {
    forest::BenchOptions o = *options;
    for (const std::string& part : *skip) {
      if (part == "dense") o.run_dense = false;
      if (part == "dense-1-thread") o.run_dense_one_thread = false;
      if (part == "shannon") o.run_shannon = false;
      if (part == "msig") o.run_msig = false;
      if (part == "inference") o.run_inference = false;
    }
    if (*quick) {
      o.dense_train_samples = 15000;
      o.dense_test_samples = 5000;
      o.depth_images = 8;
      o.inference_frames = 3;
      o.depth_depth = 12;
    }
    core::Json results = forest::RunForestBenchmark(o);
    results["quick"] = *quick;
    results["skipped"] = *skip;
    WriteBenchJson(*json, results);
    std::cout << results.dump(2) << '\n';
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(90, AddBenchForestCommand);

}  // namespace
}  // namespace posebench::cli
