// `posebench merge DIR_SHARD... --out DIR` and `posebench verify DIR`: dataset folders of any kind.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "scenes/dataset.h"
#include "scenes/dataset_writer.h"
#include "scenes/manifest.h"

namespace posebench::cli {
namespace {

void AddDatasetCommands(CLI::App& app, CommandRegistry& registry,
                        const GlobalOptions& /*globals*/) {
  auto shards = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto* merge =
      app.add_subcommand("merge", "Merge the complete shards of one dataset into a new folder");
  merge->add_option("SHARDS", *shards, "Shard folders written by `generate --shard I/N`")
      ->required();
  merge->add_option("--out", *out, "New (or empty) folder for the merged dataset")->required();
  registry.Add(merge, [shards, out] {
    std::vector<std::filesystem::path> dirs(shards->begin(), shards->end());
    scenes::MergeDatasets(dirs, *out);
    std::cout << "merged " << dirs.size() << " shard(s) into " << *out << '\n';
    return 0;
  });

  auto dir = std::make_shared<std::string>();
  auto* verify = app.add_subcommand("verify",
                                    "Check every file of a dataset against its manifest's SHA-256; "
                                    "exit 1 if any is missing, corrupt or extra");
  verify->add_option("DIR", *dir, "Dataset folder")->required();
  registry.Add(verify, [dir] {
    // Exit 0 when intact, 1 otherwise (one line per problem, naming the file, on stdout); a DIR
    // that is not a folder is a bad argument (exit 2, from the thrown Error).
    const scenes::VerifySummary summary = scenes::VerifyDataset(*dir);
    auto note = [&](const std::string& path) {
      return path == scenes::kManifestFile && !summary.manifest_problem.empty()
                 ? " (" + summary.manifest_problem + ")"
                 : std::string();
    };
    for (const auto& path : summary.missing) std::cout << "missing: " << path << note(path) << '\n';
    for (const auto& path : summary.corrupt) std::cout << "corrupt: " << path << note(path) << '\n';
    for (const auto& path : summary.extra) std::cout << "extra: " << path << '\n';
    if (summary.incomplete) {
      std::cout << "incomplete: " << *dir
                << " is not complete (its writer was interrupted; finish it with generate "
                   "--resume)\n";
    }
    std::cout << *dir << ": " << summary.files_checked << " files checked, "
              << (summary.ok() ? "intact" : "NOT intact") << '\n';
    return summary.ok() ? 0 : 1;
  });
}

POSEBENCH_REGISTER_COMMAND(40, AddDatasetCommands);

}  // namespace
}  // namespace posebench::cli
