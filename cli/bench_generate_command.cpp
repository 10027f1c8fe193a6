// `posebench bench generate --json FILE`: dataset generation speed per kind, writing to disk, on
// the current thread count. Each kind runs its benchmark config (scenes/configs/bench/<kind>.yaml,
// at the resolutions of the throughput targets) for --frames frames into a temporary folder; the
// time to load the generator (body, rig, meshes) is reported apart from the frames.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/bench.h"
#include "cli/cli.h"
#include "cli/validators.h"
#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "scenes/dataset.h"
#include "scenes/generators.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

struct BenchGenerateArgs {
  std::string json;
  std::vector<std::string> kinds;
  int64_t frames = 200;
  std::string config_dir;
  std::string work_dir;
  bool quick = false;
};

// Throughput targets on 2 cores, in camera images per second (0: report only). The target
// "object_rgbd at 640x480 >= 30 frames/s" counts camera frames, i.e. 640x480 RGB-D images (one
// view: RGB, depth and masks); a dataset frame of object_rgbd is a BOP scene of several views.
double TargetImagesPerS(const std::string& kind) {
  if (kind == "human_depth") return 150.0;
  if (kind == "object_rgbd") return 30.0;
  return 0.0;
}

fs::path DefaultConfigDir() {
  const fs::path relative = "scenes/configs/bench";
  if (fs::is_directory(relative)) return relative;
  return fs::path(POSEBENCH_SOURCE_DIR) / relative;
}

core::Json BenchKind(const std::string& kind, const fs::path& config, int64_t frames,
                     const fs::path& work_dir) {
  const auto load_start = core::SteadyClock::now();
  const scenes::LoadedGenerator loaded = scenes::LoadGenerator(config, frames);
  const double load_s = core::SecondsSince(load_start);
  const fs::path out = work_dir / kind;
  scenes::GenerateOptions options;
  options.frames = loaded.frames;
  const scenes::GenerateSummary summary = scenes::GenerateDataset(*loaded.generator, out, options);

  const scenes::Dataset dataset = scenes::Dataset::Open(out);
  uintmax_t bytes = 0;
  int64_t bop_images = 0;  // BOP layout: one frame is a scene of several images (rgb/*.png).
  for (const auto& [path, sha] : dataset.manifest().files) {
    bytes += fs::file_size(out / path);
    if (path.find("/rgb/") != std::string::npos) ++bop_images;
  }
  std::error_code ec;
  fs::remove_all(out, ec);

  core::Json result = {
      {"config", config.string()},
      {"frames", summary.frames_generated},
      {"load_s", load_s},
      {"generate_s", summary.elapsed_s},
      {"frames_per_s", summary.frames_per_s},
      {"bytes_per_frame", static_cast<double>(bytes) / static_cast<double>(frames)}};
  // What the targets count: camera images (a BOP scene frame holds several).
  const int64_t images = bop_images > 0 ? bop_images : summary.frames_generated;
  const double images_per_s =
      summary.elapsed_s > 0 ? static_cast<double>(images) / summary.elapsed_s : 0.0;
  result["images"] = images;
  result["images_per_frame"] =
      static_cast<double>(images) / static_cast<double>(std::max<int64_t>(1, frames));
  result["images_per_s"] = images_per_s;
  const double target = TargetImagesPerS(kind);
  if (target > 0.0) {
    result["target_images_per_s"] = target;
    result["meets_target"] = images_per_s >= target;
  }
  core::LogInfo(kind, ": ", summary.frames_generated, " frames in ", summary.elapsed_s,
                " s = ", summary.frames_per_s, " frames/s (load ", load_s, " s, ",
                static_cast<double>(bytes) / static_cast<double>(frames) / 1024.0, " KiB/frame)");
  return result;
}

void AddBenchGenerateCommand(CLI::App& app, CommandRegistry& registry,
                             const GlobalOptions& /*globals*/) {
  CLI::App* command = BenchCommand(app)->add_subcommand(
      "generate", "Dataset generation speed per kind, writing to disk");
  auto args = std::make_shared<BenchGenerateArgs>();
  command->add_option("--json", args->json, "Write the results as one JSON object to this file")
      ->required();
  command->add_option("--kinds", args->kinds, "Kinds to run (default: every kind)");
  command->add_option("--frames", args->frames, "Frames per kind")->check(PositiveNumber());
  command->add_option("--config-dir", args->config_dir,
                      "Folder of <kind>.yaml benchmark configs (default: scenes/configs/bench)");
  command->add_option("--work-dir", args->work_dir,
                      "Where the datasets are written (default: a temporary folder; removed)");
  command->add_flag("--quick", args->quick, "A smoke run: 8 frames per kind");
  registry.Add(command, [args] {
    std::vector<std::string> kinds = args->kinds;
    if (kinds.empty()) {
      for (const auto& kind : scenes::DatasetKinds()) kinds.push_back(kind.name);
    }
    const fs::path config_dir =
        args->config_dir.empty() ? DefaultConfigDir() : fs::path(args->config_dir);
    std::unique_ptr<core::ScopedTempDir> temp;
    fs::path work_dir = args->work_dir;
    if (work_dir.empty()) {
      temp = std::make_unique<core::ScopedTempDir>("posebench-bench-generate");
      work_dir = temp->path();
    }
    const int64_t frames = args->quick ? 8 : args->frames;
    core::Json results = {
        {"benchmark", "generate"}, {"frames_per_kind", frames}, {"quick", args->quick}};
    core::Json per_kind = core::Json::object();
    for (const auto& kind : kinds) {
      const fs::path config = config_dir / (kind + ".yaml");
      if (!fs::is_regular_file(config)) {
        throw core::Error::BadInput(config.string(), "no benchmark config for this kind");
      }
      per_kind[kind] = BenchKind(kind, config, frames, work_dir);
    }
    results["kinds"] = per_kind;
    results["units"] = {
        {"frames_per_s",
         "dataset frames (what generate --frames counts) per second of generate_s; an object_rgbd "
         "frame is one BOP scene of camera.views_per_scene images"},
        {"images_per_s",
         "camera images per second of generate_s: one view with all its files (object_rgbd: "
         "RGB, depth and masks); the frames/s targets count these"},
        {"generate_s",
         "wall time of writing the dataset (render, encode, hash, write, final flush); load_s "
         "(meshes, body, rig) is apart"}};
    results["blender_reference"] =
        "Blender-based generators: seconds to a minute per image in their users' reports "
        "(not measured here)";
    WriteBenchJson(args->json, results);
    std::cout << results.dump(2) << '\n';
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(91, AddBenchGenerateCommand);

}  // namespace
}  // namespace posebench::cli
