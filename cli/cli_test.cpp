// Runs the real `posebench` binary and checks exit codes and output formats (the CLI contract).
#include <array>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "forest/model_file.h"
#include "scenes/dataset_writer.h"

namespace posebench::cli {
namespace {

struct Result {
  int exit_code = -1;
  std::string output;  // stdout only.
};

Result RunPosebench(const std::string& arguments) {
  const std::string command = std::string(POSEBENCH_CLI_PATH) + " " + arguments + " 2>/dev/null";
  Result result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(Cli, BadUsageExitsWithStatusTwo) {
  EXPECT_EQ(RunPosebench("no-such-subcommand").exit_code, 2);
  EXPECT_EQ(RunPosebench("--no-such-flag").exit_code, 2);
  EXPECT_EQ(RunPosebench("info --no-such-flag").exit_code, 2);
  EXPECT_EQ(RunPosebench("info unexpected-positional").exit_code, 2);
  EXPECT_EQ(RunPosebench("--threads 0 info").exit_code, 2);
  EXPECT_EQ(RunPosebench("--threads many info").exit_code, 2);
  EXPECT_EQ(RunPosebench("").exit_code, 2);
}

TEST(Cli, HelpAndVersionSucceed) {
  const Result version = RunPosebench("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.output.rfind("posebench ", 0), 0u) << version.output;
  EXPECT_EQ(RunPosebench("--help").exit_code, 0);
  EXPECT_EQ(RunPosebench("info --help").exit_code, 0);
}

TEST(Cli, InfoJsonIsOneObjectWithTheContractKeys) {
  const Result result = RunPosebench("info --json");
  ASSERT_EQ(result.exit_code, 0);
  const nlohmann::json info =
      nlohmann::json::parse(result.output);  // Throws unless exactly one JSON value.
  ASSERT_TRUE(info.is_object());
  ASSERT_TRUE(info.contains("version"));
  EXPECT_TRUE(info["version"].is_string());
  ASSERT_TRUE(info.contains("render_backends"));
  ASSERT_TRUE(info["render_backends"].is_array());
  for (const auto& backend : info["render_backends"]) EXPECT_TRUE(backend.is_string());
  ASSERT_TRUE(info.contains("data"));
  ASSERT_TRUE(info["data"].is_object());
  ASSERT_TRUE(info["data"].contains("makehuman"));
  EXPECT_TRUE(info["data"]["makehuman"]["found"].is_boolean());
  EXPECT_GE(info["threads"].get<int>(), 1);
}

TEST(Cli, ThreadsFlagIsReported) {
  const nlohmann::json info = nlohmann::json::parse(RunPosebench("--threads 3 info --json").output);
  EXPECT_EQ(info["threads"].get<int>(), 3);
}

}  // namespace
}  // namespace posebench::cli

namespace posebench::cli {
namespace {

core::Json ResultsWith(double map_value, double ci_half_width = 0.0) {
  const double low = map_value - ci_half_width;
  const double high = map_value + ci_half_width;
  return {{"suite", "smoke"},
          {"commit", "abc"},
          {"machine", core::Json::object()},
          {"entries",
           {{{"task", "human_joints"},
             {"method", "shotton_parts"},
             {"dataset", "human_depth_quick"},
             {"metrics",
              {{"mAP@0.10", {{"value", map_value}, {"ci_low", low}, {"ci_high", high}}}}}}}}};
}

TEST(Cli, CompareExitsOneOnAWorseMetricAndZeroOnIdenticalFiles) {
  core::ScopedTempDir dir;
  core::WriteJsonFile(dir / "base.json", ResultsWith(0.6));
  core::WriteJsonFile(dir / "worse.json", ResultsWith(0.5));
  core::WriteJsonFile(dir / "better.json", ResultsWith(0.7));
  const std::string base = (dir / "base.json").string();
  const Result same = RunPosebench("compare " + base + " " + base);
  EXPECT_EQ(same.exit_code, 0);
  EXPECT_NE(same.output.find("| mAP@0.10 |"), std::string::npos) << same.output;
  EXPECT_EQ(RunPosebench("compare " + base + " " + (dir / "worse.json").string()).exit_code, 1);
  EXPECT_EQ(RunPosebench("compare " + base + " " + (dir / "better.json").string()).exit_code, 0);
  core::WriteFileAtomically(dir / "broken.json", "{\"suite\": 1}");
  EXPECT_EQ(RunPosebench("compare " + base + " " + (dir / "broken.json").string()).exit_code, 2);
  EXPECT_EQ(RunPosebench("compare " + base).exit_code, 2);
}

TEST(Cli, CompareCiOverlapExitsOneOnlyWhenTheNewIntervalIsWhollyWorse) {
  core::ScopedTempDir dir;
  core::WriteJsonFile(dir / "base.json", ResultsWith(0.6, 0.05));         // [0.55, 0.65]
  core::WriteJsonFile(dir / "overlapping.json", ResultsWith(0.5, 0.06));  // [0.44, 0.56]
  core::WriteJsonFile(dir / "disjoint.json", ResultsWith(0.5, 0.04));     // [0.46, 0.54]
  const std::string base = (dir / "base.json").string();
  const std::string overlapping = (dir / "overlapping.json").string();
  EXPECT_EQ(RunPosebench("compare " + base + " " + overlapping).exit_code, 1);
  const Result lenient = RunPosebench("compare --ci-overlap " + base + " " + overlapping);
  EXPECT_EQ(lenient.exit_code, 0) << lenient.output;
  EXPECT_EQ(RunPosebench("compare --ci-overlap " + base + " " + (dir / "disjoint.json").string())
                .exit_code,
            1);
  EXPECT_EQ(RunPosebench("compare --ci-overlap --use-ci " + base + " " + overlapping).exit_code, 2);
}

}  // namespace
}  // namespace posebench::cli

namespace posebench::cli {
namespace {

class TinyGenerator : public scenes::FrameGenerator {
 public:
  std::string kind() const override { return "test_tiny"; }
  uint64_t seed() const override { return 1; }
  std::string ResolvedConfigYaml() const override { return "kind: test_tiny\n"; }
  std::vector<scenes::OutputFile> GenerateFrame(int64_t frame) const override {
    return {{core::StrCat("frame", frame, ".txt"), core::StrCat("frame ", frame, " contents\n")}};
  }
};

TEST(Cli, VerifyExitsZeroOnAnIntactDatasetAndOneNamingAChangedFile) {
  core::ScopedTempDir dir;
  scenes::GenerateOptions options;
  options.frames = 4;
  options.progress.mode = core::ProgressMode::kSilent;
  scenes::GenerateDataset(TinyGenerator(), dir / "d", options);
  const std::string d = (dir / "d").string();
  EXPECT_EQ(RunPosebench("verify " + d).exit_code, 0);
  std::string bytes = core::ReadFileToString(dir / "d" / "frame2.txt");
  bytes[0] = 'F';
  core::WriteFileAtomically(dir / "d" / "frame2.txt", bytes);
  const Result changed = RunPosebench("verify " + d);
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_NE(changed.output.find("corrupt: frame2.txt"), std::string::npos) << changed.output;
  EXPECT_EQ(RunPosebench("verify " + (dir / "absent").string()).exit_code, 2);
}

}  // namespace
}  // namespace posebench::cli

namespace posebench::cli {
namespace {

TEST(Cli, ForestInfoReadsAModelAndRefusesDamagedFilesWithStatusTwo) {
  core::ScopedTempDir dir;
  forest::RawModel model;
  model.leaf_size = 1;
  forest::RawTree tree;
  tree.children = {-1};  // A single leaf.
  tree.thresholds = {0.0f};
  tree.leaf_data = {0.25f};
  model.trees = {tree, tree};
  const std::string bytes = forest::EncodeModel(model);
  core::WriteFileAtomically(dir / "model.pbf", bytes);
  const Result info = RunPosebench("forest info --json " + (dir / "model.pbf").string());
  ASSERT_EQ(info.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(info.output)["trees"].size(), 2u);
  core::WriteFileAtomically(dir / "truncated.pbf", bytes.substr(0, bytes.size() - 5));
  EXPECT_EQ(RunPosebench("forest info " + (dir / "truncated.pbf").string()).exit_code, 2);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x40;
  core::WriteFileAtomically(dir / "flipped.pbf", flipped);
  EXPECT_EQ(RunPosebench("forest info " + (dir / "flipped.pbf").string()).exit_code, 2);
  EXPECT_EQ(RunPosebench("forest info " + (dir / "absent.pbf").string()).exit_code, 2);
}

}  // namespace
}  // namespace posebench::cli
