// `posebench bench <suite>`: the benchmark command. Each suite is a subcommand of `bench` added by
// its own cli/*_command.cpp: its registered AddXCommand function calls BenchCommand(app) and adds
// a subcommand to the App it returns, e.g.
//
//   void AddBenchForestCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
//     CLI::App* forest = BenchCommand(app)->add_subcommand("forest", "...");
//     registry.Add(forest, [] { ...; return 0; });
//   }
//   POSEBENCH_REGISTER_COMMAND(90, AddBenchForestCommand);
//
// Suites write their results with WriteBenchJson, so every file describes the machine it ran on.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/json.h"

namespace CLI {
class App;
}

namespace posebench::cli {

// The `bench` subcommand of `app`, created by the first call; later calls return the same one.
// `posebench bench` alone is a usage error (a suite is required).
CLI::App* BenchCommand(CLI::App& app);

// The machine and build a benchmark ran on: CPU model, cores, thread count, posebench version,
// commit, build type, compiler.
core::Json BenchMachineJson();

// A file of the repository by its path from the root (a dataset config, a suite): relative to the
// working directory when it is there, else in the source tree the binary was built from.
std::filesystem::path RepositoryFile(const std::filesystem::path& relative);

// Generates `frames` frames of the repository's dataset config `config` (RepositoryFile) with the
// `set` overrides ("key=value", as a suite's) into `out`; errors name `where`. Returns `out`.
std::filesystem::path GenerateBenchDataset(const std::filesystem::path& config,
                                           const std::vector<std::string>& set,
                                           std::string_view where, int64_t frames,
                                           const std::filesystem::path& out);

// Writes `results` with a "machine" member (BenchMachineJson) added, atomically, to `path`.
void WriteBenchJson(const std::filesystem::path& path, core::Json results);

}  // namespace posebench::cli
