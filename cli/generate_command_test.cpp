// `posebench generate` and `merge` through the real binary: exit codes, the manifest contract,
// determinism across threads and shards, bad configs. Kill-and-resume and full-disk tests are in
// cli/chaos_test.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::Quote;
using testing::RunPosebenchCommand;

const std::string kQuickConfig =
    std::string(POSEBENCH_SOURCE_DIR) + "/scenes/configs/skeleton_pairs_quick.yaml";

TEST(Generate, WritesAManifestWithTheContractKeys) {
  const core::ScopedTempDir temp;
  const fs::path out = temp.path() / "pairs";
  const auto result = RunPosebenchCommand(
      core::StrCat("--quiet generate ", Quote(kQuickConfig), " --out ", Quote(out), " --frames 4"));
  ASSERT_EQ(result.exit_code, 0) << result.error;
  const core::Json manifest = core::ReadJsonFile(out / "manifest.json");
  EXPECT_EQ(manifest.at("kind"), "skeleton_pairs");
  EXPECT_EQ(manifest.at("frames"), 4);
  EXPECT_EQ(manifest.at("seed"), 1);
  EXPECT_EQ(manifest.at("complete"), true);
  ASSERT_TRUE(manifest.at("files").is_object());
  EXPECT_TRUE(manifest.at("files").contains("frames/000003.json"));
  for (const auto& [path, sha] : manifest.at("files").items()) {
    EXPECT_EQ(sha.get<std::string>().size(), 64u) << path;
  }
  // The resolved config records the override and every default.
  const std::string config = core::ReadFileToString(out / "config.yaml");
  EXPECT_THAT(config, HasSubstr("frames: 4"));
  EXPECT_THAT(config, HasSubstr("sigma_visible_m: 0.015"));
  EXPECT_EQ(RunPosebenchCommand("verify " + Quote(out)).exit_code, 0);
}

TEST(Generate, ThreadsAndShardsGiveTheSameManifest) {
  const core::ScopedTempDir temp;
  const std::string base = core::StrCat("--quiet generate ", Quote(kQuickConfig), " --frames 6 ");
  ASSERT_EQ(
      RunPosebenchCommand("--threads 1 " + base + "--out " + Quote(temp.path() / "t1")).exit_code,
      0);
  ASSERT_EQ(
      RunPosebenchCommand("--threads 2 " + base + "--out " + Quote(temp.path() / "t2")).exit_code,
      0);
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const fs::path shard = temp.path() / core::StrCat("s", i);
    ASSERT_EQ(
        RunPosebenchCommand(core::StrCat(base, "--shard ", i, "/3 --out ", Quote(shard))).exit_code,
        0);
    shards += core::StrCat(" ", Quote(shard));
  }
  const auto merged = RunPosebenchCommand("merge" + shards + " --out " + Quote(temp.path() / "m"));
  ASSERT_EQ(merged.exit_code, 0) << merged.error;
  const std::string manifest = core::ReadFileToString(temp.path() / "t1" / "manifest.json");
  EXPECT_EQ(manifest, core::ReadFileToString(temp.path() / "t2" / "manifest.json"));
  EXPECT_EQ(manifest, core::ReadFileToString(temp.path() / "m" / "manifest.json"));
}

TEST(Generate, BadConfigsExitTwoNamingTheKeyAndLeaveOutputAlone) {
  const core::ScopedTempDir temp;
  const fs::path config = temp.path() / "bad.yaml";
  core::WriteFileAtomically(config, core::ReadFileToString(kQuickConfig) + "camera_typo: 1\n");
  const fs::path out = temp.path() / "existing";
  fs::create_directories(out);
  core::WriteFileAtomically(out / "keep.txt", "precious");
  const auto result =
      RunPosebenchCommand(core::StrCat("generate ", Quote(config), " --out ", Quote(out)));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.error, HasSubstr("camera_typo"));
  EXPECT_EQ(std::count(result.error.begin(), result.error.end(), '\n'), 1) << result.error;
  EXPECT_EQ(core::ReadFileToString(out / "keep.txt"), "precious");
  EXPECT_FALSE(fs::exists(out / "manifest.json"));

  EXPECT_EQ(RunPosebenchCommand(core::StrCat("generate ", Quote(temp.path() / "absent.yaml"),
                                             " --out ", Quote(temp.path() / "x")))
                .exit_code,
            2);
  EXPECT_EQ(RunPosebenchCommand(core::StrCat("generate ", Quote(kQuickConfig),
                                             " --shard 3/3 --out ", Quote(temp.path() / "y")))
                .exit_code,
            2);
  // A complete dataset in --out is never overwritten by a fresh run.
  const fs::path done = temp.path() / "done";
  ASSERT_EQ(RunPosebenchCommand(core::StrCat("--quiet generate ", Quote(kQuickConfig),
                                             " --frames 2 --out ", Quote(done)))
                .exit_code,
            0);
  const std::string manifest = core::ReadFileToString(done / "manifest.json");
  EXPECT_EQ(RunPosebenchCommand(core::StrCat("--quiet generate ", Quote(kQuickConfig),
                                             " --frames 3 --out ", Quote(done)))
                .exit_code,
            2);
  EXPECT_EQ(core::ReadFileToString(done / "manifest.json"), manifest);
}

TEST(BenchGenerate, WritesFramesPerSecondPerKindWithTheMachine) {
  const core::ScopedTempDir temp;
  const fs::path json = temp.path() / "bench.json";
  const auto result = RunPosebenchCommand(
      core::StrCat("--quiet bench generate --quick --kinds skeleton_pairs --json ", Quote(json)));
  ASSERT_EQ(result.exit_code, 0) << result.error;
  const core::Json bench = core::ReadJsonFile(json);
  ASSERT_TRUE(bench.contains("machine"));
  const core::Json& kind = bench.at("kinds").at("skeleton_pairs");
  EXPECT_EQ(kind.at("frames"), 8);
  EXPECT_GT(kind.at("frames_per_s").get<double>(), 0.0);
  EXPECT_GT(kind.at("bytes_per_frame").get<double>(), 0.0);
  EXPECT_EQ(RunPosebenchCommand(
                core::StrCat("--quiet bench generate --kinds no_such_kind --json ", Quote(json)))
                .exit_code,
            2);
}

}  // namespace
}  // namespace posebench::cli
