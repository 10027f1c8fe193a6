// `posebench forest info FILE [--json]`: what a forest model file holds (types, sizes, trees),
// after the same validation (magic, version, endianness, structure, checksum) loading does.
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "core/json.h"
#include "forest/model_file.h"

namespace posebench::cli {
namespace {

core::Json InfoJson(const forest::ModelInfo& info) {
  core::Json trees = core::Json::array();
  for (const auto& t : info.trees)
    trees.push_back({{"nodes", t.nodes}, {"leaves", t.leaves}, {"depth", t.depth}});
  return {{"format_version", info.version},
          {"feature", info.feature_name},
          {"objective", info.objective_name},
          {"leaf", info.leaf_name},
          {"split_parameter_bytes", info.params_size},
          {"leaf_floats", info.leaf_size},
          {"file_bytes", info.file_bytes},
          {"metadata", info.metadata},
          {"trees", trees}};
}

void AddForestCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions& /*globals*/) {
  auto* forest = app.add_subcommand("forest", "Inspect decision-forest model files");
  forest->require_subcommand(1);
  auto* info = forest->add_subcommand("info", "Print a forest model file's types, sizes and trees");
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  info->add_option("FILE", *file, "Model file written by posebench")->required();
  info->add_flag("--json", *json, "Print one JSON object instead of text");
  registry.Add(info, [file, json] {
    const forest::ModelInfo model = forest::ReadModelInfo(*file);
    if (*json) {
      std::cout << InfoJson(model).dump(2) << '\n';
      return 0;
    }
    std::cout << *file << "\n  format     version " << model.version << ", " << model.file_bytes
              << " bytes, checksum ok\n  feature    " << model.feature_name << " ("
              << model.params_size << " bytes per split)\n  objective  " << model.objective_name
              << "\n  leaf       " << model.leaf_name << " (" << model.leaf_size
              << " floats)\n  trees      " << model.trees.size() << '\n';
    for (size_t t = 0; t < model.trees.size(); ++t)
      std::cout << "    tree " << t << ": " << model.trees[t].nodes << " nodes, "
                << model.trees[t].leaves << " leaves, depth " << model.trees[t].depth << '\n';
    if (!model.metadata.empty()) std::cout << "  metadata   " << model.metadata << '\n';
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(80, AddForestCommand);

}  // namespace
}  // namespace posebench::cli
