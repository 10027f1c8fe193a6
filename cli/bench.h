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

#include <filesystem>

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

// Writes `results` with a "machine" member (BenchMachineJson) added, atomically, to `path`.
void WriteBenchJson(const std::filesystem::path& path, core::Json results);

}  // namespace posebench::cli
