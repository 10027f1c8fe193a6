// `posebench bench --suite FILE`: a tiny suite end to end through the real binary (results.json
// keys of the contract, cache reuse with identical metrics, compare), and the HTML leaderboard
// rendered by headless Chromium without console errors.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr.
};

Result Shell(const std::string& command) {
  Result result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

Result RunCli(const std::string& arguments) {
  return Shell(core::StrCat(POSEBENCH_CLI_PATH, " --quiet ", arguments));
}

constexpr std::string_view kTinyConfig = R"(kind: human_depth
seed: 1
frames: 6
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: false}
)";

constexpr std::string_view kTinySuite = R"(name: tiny
bootstrap: {resamples: 50, seed: 3}
datasets:
  tiny_train: {config: tiny.yaml, frames: 8, set: [seed=5]}
  tiny_test: {config: tiny.yaml, frames: 5, set: [seed=6, camera.width=72]}
runs:
  - method: shotton_parts
    train: tiny_train
    test: tiny_test
    params: {num_trees: 1, max_depth: 5, pixels_per_image: 50, candidate_features: 10,
             candidate_thresholds: 4, grid: {probability_thresholds: [0.1], bandwidths_m: [0.065],
             push_backs_m: [0.03]}}
  - method: mean_pose
    train: tiny_train
    test: tiny_test
    metrics: [msJE, worst_joint_acc@0.10]
)";

TEST(SuiteCommand, RunsASuiteReusesItsCacheAndWritesTheContractFiles) {
  core::ScopedTempDir temp("posebench-suite-test");
  core::WriteFileAtomically(temp.path() / "tiny.yaml", kTinyConfig);
  const fs::path suite = temp.path() / "tiny_suite.yaml";
  core::WriteFileAtomically(suite, kTinySuite);
  const std::string common = core::StrCat("bench --suite ", suite.string(), " --cache ",
                                          (temp.path() / "cache").string(), " --out ");
  const fs::path a = temp.path() / "a", b = temp.path() / "b";
  Result r = RunCli(common + a.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Shell(core::StrCat(POSEBENCH_CLI_PATH, " --threads 1 bench --suite ", suite.string(),
                         " --cache ", (temp.path() / "cache").string(), " --out ", b.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("datasets generated 0, reused 2; models trained 0, reused 2"));

  const core::Json results = core::ReadJsonFile(a / "results.json");
  EXPECT_EQ(results["suite"], "tiny");
  EXPECT_TRUE(results["commit"].is_string());
  EXPECT_TRUE(results["machine"].is_object());
  ASSERT_EQ(results["entries"].size(), 2u);
  for (const auto& entry : results["entries"]) {
    EXPECT_EQ(entry["task"], "human_joints");
    EXPECT_EQ(entry["dataset"], "tiny_test");
    for (const auto& [name, metric] : entry["metrics"].items()) {
      for (const char* key : {"value", "ci_low", "ci_high"})
        EXPECT_TRUE(metric.contains(key)) << name << " " << key;
    }
  }
  EXPECT_EQ(results["entries"][0]["method"], "shotton_parts");
  EXPECT_TRUE(results["entries"][0]["metrics"].contains("mAP@0.10"));
  EXPECT_EQ(results["entries"][1]["metrics"].size(), 2u);
  // Cached models, one thread instead of the default: the same metrics, and compare agrees.
  const core::Json again = core::ReadJsonFile(b / "results.json");
  for (size_t i = 0; i < 2; ++i)
    EXPECT_EQ(results["entries"][i]["metrics"], again["entries"][i]["metrics"]);
  r = RunCli(
      core::StrCat("compare ", (a / "results.json").string(), " ", (b / "results.json").string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(a / "leaderboard.md"));
  EXPECT_THAT(core::ReadFileToString(a / "leaderboard.html"), HasSubstr("<svg"));

  EXPECT_EQ(RunCli("bench").exit_code, 2);
  EXPECT_EQ(RunCli("bench --suite no_such_suite").exit_code, 2);
  core::WriteFileAtomically(suite, std::string(kTinySuite) + "typo: 1\n");
  r = RunCli(common + a.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("typo"));
}

TEST(SuiteCommand, LeaderboardHtmlRendersInHeadlessChromiumWithoutConsoleErrors) {
  if (Shell("command -v chromium").exit_code != 0) GTEST_SKIP() << "chromium is not installed";
  core::ScopedTempDir temp("posebench-leaderboard-test");
  // A results file with two entries and curves, through the leaderboard writer of `bench`.
  core::WriteFileAtomically(temp.path() / "tiny.yaml", kTinyConfig);
  const fs::path suite = temp.path() / "tiny_suite.yaml";
  core::WriteFileAtomically(suite, kTinySuite);
  const fs::path out = temp.path() / "out";
  Result r = RunCli(core::StrCat("bench --suite ", suite.string(), " --cache ",
                                 (temp.path() / "cache").string(), " --out ", out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path png = temp.path() / "shot.png";
  r = Shell(core::StrCat("chromium --headless --disable-gpu --no-sandbox --screenshot=",
                         png.string(), " --window-size=1200,1800 --enable-logging=stderr --v=0 ",
                         "file://", (out / "leaderboard.html").string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, Not(HasSubstr("CONSOLE"))) << r.output;
  EXPECT_THAT(r.output, Not(HasSubstr("Uncaught"))) << r.output;
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 10000u);
}

}  // namespace
}  // namespace posebench::cli
