// `posebench generate CONFIG.yaml --out DIR [--frames N] [--shard I/N] [--threads T] [--resume]`:
// writes a dataset of any kind (scenes/generators.h) deterministically; shards are merged with
// `posebench merge`.
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "cli/validators.h"
#include "core/strings.h"
#include "scenes/generate.h"
#include "scenes/generators.h"

namespace posebench::cli {
namespace {

struct GenerateArgs {
  std::string config;
  std::string out;
  int64_t frames = 0;
  std::string shard = "0/1";
  bool resume = false;
};

void AddGenerateCommand(CLI::App& app, CommandRegistry& registry,
                        const GlobalOptions& /*globals*/) {
  auto args = std::make_shared<GenerateArgs>();
  std::vector<std::string> kinds;
  for (const auto& kind : scenes::DatasetKinds()) kinds.push_back(kind.name);
  auto* command = app.add_subcommand(
      "generate", core::StrCat("Generate a dataset from a config (kinds: ",
                               kinds.empty() ? std::string("none") : core::StrJoin(kinds, ", "),
                               "; configs in scenes/configs/)"));
  command->add_option("CONFIG", args->config, "Dataset config (YAML)")->required();
  command->add_option("--out", args->out, "Output folder (new or empty, or the one to resume)")
      ->required();
  command
      ->add_option("--frames", args->frames, "Frames of the whole dataset (overrides the config)")
      ->check(PositiveNumber());
  command->add_option("--shard", args->shard,
                      "Write only shard I of N (frames I*F/N .. (I+1)*F/N)");
  command->add_flag("--resume", args->resume,
                    "Continue an interrupted run in --out (same config), redoing nothing done");
  registry.Add(command, [args] {
    scenes::GenerateRunOptions options;
    if (args->frames > 0) options.frames = args->frames;
    options.shard = scenes::ParseShard(args->shard);
    options.resume = args->resume;
    const scenes::GenerateRunSummary summary =
        scenes::GenerateFromConfig(args->config, args->out, options);
    std::cout << scenes::GenerateRunLine(summary, args->out) << '\n';
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(30, AddGenerateCommand);

}  // namespace
}  // namespace posebench::cli
