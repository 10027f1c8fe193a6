// Test fixture data of the pose-correction tests: tiny skeleton_pairs training and test sets
// (generated once per test process into a temporary folder) and the skeleton_simulator's
// predictions of both, the input `estimates` the correction methods read in a chain.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "core/progress.h"
#include "core/temp_dir.h"
#include "methods/method.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"

namespace posebench::methods::internal {

// One body shape, so that the individual's scale is the same in every frame and the analytic
// tests are exact.
inline constexpr std::string_view kCorrectionTestConfig = R"(kind: skeleton_pairs
seed: 3
frames: 24
camera: {width: 64, height: 48}
motion: {clips: [bvh_01_01, bvh_boxing_toes], frame_stride: 9, sequence_frames: 4}
body: {shapes: [0]}
)";

class CorrectionTestData {
 public:
  static const CorrectionTestData& Get() {
    static const CorrectionTestData* data = new CorrectionTestData();
    return *data;
  }
  const std::filesystem::path& dir() const { return dir_->path(); }
  std::filesystem::path train() const { return dir() / "train"; }
  std::filesystem::path test() const { return dir() / "test"; }
  // The skeleton_simulator's predictions of each set.
  std::filesystem::path train_estimates() const { return dir() / "train_es.jsonl"; }
  std::filesystem::path test_estimates() const { return dir() / "test_es.jsonl"; }

 private:
  CorrectionTestData() : dir_(std::make_unique<core::ScopedTempDir>("posebench-correction")) {
    for (const auto& [name, seed, frames] :
         {std::tuple{"train", "seed: 3", 24}, std::tuple{"test", "seed: 4", 8}}) {
      std::string yaml(kCorrectionTestConfig);
      yaml.replace(yaml.find("seed: 3"), 7, seed);
      const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(yaml, "tiny.yaml");
      scenes::GenerateOptions options;
      options.frames = frames;
      options.progress.mode = core::ProgressMode::kSilent;
      scenes::GenerateDataset(*loaded.generator, dir() / name, options);
    }
    const Method& simulator = FindMethod("skeleton_simulator");
    simulator.Train(train(), core::Json::object(), dir() / "simulator.model", {});
    simulator.Predict(dir() / "simulator.model", train(), train_estimates(), "human_joints", {});
    simulator.Predict(dir() / "simulator.model", test(), test_estimates(), "human_joints", {});
  }
  std::unique_ptr<core::ScopedTempDir> dir_;
};

}  // namespace posebench::methods::internal
