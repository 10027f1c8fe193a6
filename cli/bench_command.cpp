// `posebench bench`: the benchmark command (cli/bench.h). Suites are its subcommands, each added
// from its own file; `bench render` and `bench leaderboard` live here with the command itself.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "benchmarks/leaderboard.h"
#include "benchmarks/results.h"
#include "benchmarks/suite.h"
#include "cli/bench.h"
#include "cli/cli.h"
#include "cli/validators.h"
#include "core/data_paths.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "core/mesh_io.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "core/version.h"
#include "render/benchmark.h"
#include "render/renderer.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"

#ifndef POSEBENCH_SOURCE_DIR
#define POSEBENCH_SOURCE_DIR ""
#endif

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

std::filesystem::path RepositoryFile(const std::filesystem::path& relative) {
  if (std::filesystem::is_regular_file(relative)) return relative;
  return std::filesystem::path(POSEBENCH_SOURCE_DIR) / relative;
}

std::filesystem::path GenerateBenchDataset(const std::filesystem::path& config,
                                           const std::vector<std::string>& set,
                                           std::string_view where, int64_t frames,
                                           const std::filesystem::path& out) {
  const std::filesystem::path file = RepositoryFile(config);
  const std::string text =
      benchmarks::ApplyConfigOverrides(core::ReadFileToString(file), set, std::string(where));
  const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(text, file.string(), frames);
  scenes::GenerateOptions options;
  options.frames = loaded.frames;
  scenes::GenerateDataset(*loaded.generator, out, options);
  return out;
}

void WriteBenchJson(const std::filesystem::path& path, core::Json results) {
  results["machine"] = BenchMachineJson();
  core::WriteJsonFile(path, results);
}

namespace {

struct BenchRenderArgs {
  std::string json;
  std::vector<std::string> backends;  // Empty: every available backend.
  std::vector<int> threads = {1, 2};
  double min_time_s = 1.0;
  bool in_process = false;
};

// Runs the cases of the current process (one thread count) and returns them as JSON.
core::Json RunInProcess(const BenchRenderArgs& args, const std::vector<std::string>& backends) {
  const core::TriangleMesh body = core::LoadMesh(core::RequireDataFile("makehuman"));
  render::RenderBenchmarkOptions options;
  options.backends = backends;
  options.min_time_s = args.min_time_s;
  core::Json cases = core::Json::array();
  for (const auto& result : render::RunRenderBenchmark(body, options)) {
    cases.push_back(render::ToJson(result));
    core::LogInfo("bench render: ", result.backend, " ", result.width, "x", result.height, ", ",
                  result.threads, " thread(s): ", result.images_per_s, " images/s (raw ray cast ",
                  result.raw_raycast_images_per_s, "; per frame: update ", result.update_ms,
                  " ms, render ", result.render_ms, " ms)");
  }
  return {{"cases", cases}};
}

// Every (backend, thread count) runs in a child process of its own: llvmpipe reads its thread
// count ($LP_NUM_THREADS) once per process, and each case should start from a cold, private
// process state. One thread means LP_NUM_THREADS=0 (rasterise on the calling thread).
int RunBenchRender(const BenchRenderArgs& args) {
  std::vector<std::string> backends = args.backends;
  if (backends.empty()) backends = render::AvailableBackends();
  if (args.in_process) {
    WriteBenchJson(args.json, RunInProcess(args, backends));
    return 0;
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw core::Error::Internal("bench render: cannot find the posebench executable");
  core::ScopedTempDir temp("posebench-bench-render");
  core::Json cases = core::Json::array();
  for (int threads : args.threads) {
    for (const std::string& backend : backends) {
      const std::filesystem::path part = temp.path() / core::StrCat(backend, "_", threads, ".json");
      const std::string command = core::StrCat(
          "LP_NUM_THREADS=", threads == 1 ? 0 : threads, " ", core::ShellQuote(exe.string()),
          " --threads ", threads, core::GetLogLevel() < core::LogLevel::kInfo ? " --quiet" : "",
          " bench render --in-process --backends ", core::ShellQuote(backend), " --min-time ",
          args.min_time_s, " --json ", core::ShellQuote(part.string()));
      if (std::system(command.c_str()) != 0) {
        throw core::Error::Internal(core::StrCat("bench render: the case ", backend, " with ",
                                                 threads, " thread(s) failed"));
      }
      core::Json child = core::ReadJsonFile(part);
      for (auto& c : child["cases"]) cases.push_back(std::move(c));
    }
  }
  WriteBenchJson(args.json, {{"suite", "render"},
                             {"scene",
                              "MakeHuman base mesh (28,796 triangles), re-posed every frame, "
                              "filling about a third of the frame; buffers: depth, triangle id, "
                              "nearest vertex"},
                             {"parallelism",
                              {{"frame_parallel",
                                "each thread renders whole frames with a renderer (scene, BVH, "
                                "refits) of its own, frames in parallel: how posebench generate "
                                "renders datasets; raw rays likewise, whole images per thread"},
                               {"image_split",
                                "all threads on one image (rows of tiles in parallel), one image "
                                "after another: the latency of one frame, as posebench render"}}},
                             {"cases", cases}});
  return 0;
}

void AddBenchRenderCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
  auto args = std::make_shared<BenchRenderArgs>();
  CLI::App* command = BenchCommand(app)->add_subcommand(
      "render", "Render throughput per backend, size and thread count, against raw Embree rays");
  command->add_option("--json", args->json, "Results file")->required();
  command->add_option("--backends", args->backends,
                      "Backends to measure (default: every available one)");
  command->add_option("--threads-list", args->threads, "Thread counts to measure")
      ->capture_default_str();
  command->add_option("--min-time", args->min_time_s, "Seconds per measurement")
      ->capture_default_str()
      ->check(PositiveNumber());
  command->add_flag("--in-process", args->in_process,
                    "Measure only the current --threads in this process (used by the parent run)");
  registry.Add(command, [args] { return RunBenchRender(*args); });
}

POSEBENCH_REGISTER_COMMAND(80, AddBenchRenderCommand);

// `bench leaderboard DIR`: rewrites DIR/leaderboard.md and DIR/leaderboard.html from
// DIR/results.json, after a change to the leaderboards themselves. They depend on nothing else,
// so no suite needs to run again and any build gives the same pages.
void AddBenchLeaderboardCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
  auto dir = std::make_shared<std::string>();
  CLI::App* command = BenchCommand(app)->add_subcommand(
      "leaderboard", "Rewrite DIR/leaderboard.{md,html} from DIR/results.json");
  command->add_option("DIR", *dir, "A suite's output folder, e.g. results/msig")->required();
  registry.Add(command, [dir] {
    const std::filesystem::path folder = *dir;
    const benchmarks::SuiteResults results = benchmarks::ReadSuiteResults(folder / "results.json");
    benchmarks::WriteLeaderboardMarkdown(folder / "leaderboard.md", results);
    benchmarks::WriteLeaderboardHtml(folder / "leaderboard.html", results);
    std::cout << "leaderboard: " << (folder / "leaderboard.md").string() << " and "
              << (folder / "leaderboard.html").string() << '\n';
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(81, AddBenchLeaderboardCommand);

}  // namespace

}  // namespace posebench::cli
