// `posebench bench`: the benchmark command (cli/bench.h). Suites are its subcommands, each added
// from its own file.
#include <fstream>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "cli/bench.h"
#include "cli/cli.h"
#include "core/thread_pool.h"
#include "core/version.h"

namespace posebench::cli {

CLI::App* BenchCommand(CLI::App& app) {
  const auto existing =
      app.get_subcommands([](CLI::App* command) { return command->get_name() == "bench"; });
  if (!existing.empty()) return existing.front();
  CLI::App* bench = app.add_subcommand(
      "bench", "Run a benchmark suite and write its results as JSON (see `bench --help`)");
  bench->require_subcommand(1);
  bench->fallthrough();
  return bench;
}

core::Json BenchMachineJson() {
  std::string cpu = "unknown";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.starts_with("model name")) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  }
  const core::BuildInfo& build = core::GetBuildInfo();
  return {{"cpu", cpu},
          {"hardware_threads", std::thread::hardware_concurrency()},
          {"threads", core::DefaultThreadCount()},
          {"version", build.version},
          {"commit", build.commit},
          {"build_type", build.build_type},
          {"compiler", build.compiler},
          {"sanitizers", build.sanitizers}};
}

void WriteBenchJson(const std::filesystem::path& path, core::Json results) {
  results["machine"] = BenchMachineJson();
  core::WriteJsonFile(path, results);
}

}  // namespace posebench::cli
