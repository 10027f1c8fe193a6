// `posebench bench --suite FILE`: a tiny suite end to end through the real binary (results.json
// keys of the contract, cache reuse with identical metrics, compare), and the HTML leaderboard
// rendered by headless Chromium without console errors. `posebench bench --index DIR`: the
// results index, its bad input, and its regeneration after a suite run beside it.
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

// The tiny config split by shape and by frame range: the test set declared test_of the training
// set.
constexpr std::string_view kSplitSuite = R"(name: tiny_split
bootstrap: {resamples: 20, seed: 3}
datasets:
  tiny_train: {config: tiny.yaml, frames: 6, set: ["body.shapes=[3, 7]", "pose.frame_range=[0, 0.7]"]}
  tiny_test:
    config: tiny.yaml
    frames: 4
    set: ["body.shapes=[12]", "pose.frame_range=[0.7, 1]", seed=2]
    test_of: tiny_train
runs:
  - {method: mean_pose, train: tiny_train, test: tiny_test}
)";

TEST(SuiteCommand, ResultsOfADisjointSplitCarryTheSplitLeakageAndParams) {
  core::ScopedTempDir temp("posebench-suite-test");
  core::WriteFileAtomically(temp.path() / "tiny.yaml", kTinyConfig);
  const fs::path suite = temp.path() / "split_suite.yaml";
  core::WriteFileAtomically(suite, kSplitSuite);
  const fs::path cache = temp.path() / "cache", out = temp.path() / "out";
  Result r = RunCli(core::StrCat("bench --suite ", suite.string(), " --cache ", cache.string(),
                                 " --out ", out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const core::Json results = core::ReadJsonFile(out / "results.json");
  ASSERT_EQ(results["entries"].size(), 1u);
  const core::Json& entry = results["entries"][0];
  EXPECT_EQ(entry["split"]["train"], "tiny_train");
  EXPECT_EQ(entry["split"]["test"], "tiny_test");
  EXPECT_EQ(entry["split"]["disjoint"], true);
  EXPECT_EQ(entry["split"]["declared"], true);
  EXPECT_EQ(entry["split"]["shared_shapes"], core::Json::array());
  EXPECT_EQ(entry["split"]["shared_clip_frames"], 0);
  EXPECT_THAT(entry["split"]["camera_overlap"].get<std::string>(), HasSubstr("distance"));
  for (const char* key : {"p5", "p50", "p95"})
    EXPECT_TRUE(entry["leakage"]["nearest_train_pose_m"][key].is_number()) << key;
  EXPECT_EQ(entry["leakage"]["train_frames"], 6);
  EXPECT_EQ(entry["leakage"]["test_frames"], 4);
  EXPECT_EQ(entry["leakage"]["test_frames_sharing_mocap_frame"], 0);
  EXPECT_EQ(entry["leakage"]["test_frames_sharing_shape"], 0);
  EXPECT_EQ(entry["leakage"]["flagged"], false);
  EXPECT_TRUE(entry["params"].is_object());
  EXPECT_THAT(core::ReadFileToString(out / "leaderboard.md"), HasSubstr("## Protocol"));

  // The cached test set has its split record, so eval alone reports the same leakage.
  fs::path test_dir;
  for (const auto& e : fs::directory_iterator(cache / "datasets"))
    if (e.is_directory() && e.path().filename().string().starts_with("tiny_test-"))
      test_dir = e.path();
  ASSERT_FALSE(test_dir.empty());
  EXPECT_TRUE(fs::exists(test_dir.string() + ".split.json"));
  const fs::path gt = temp.path() / "gt.jsonl", eval = temp.path() / "eval.json";
  ASSERT_EQ(RunCli(core::StrCat("export-gt --task human_joints --dataset ", test_dir.string(),
                                " --out ", gt.string()))
                .exit_code,
            0);
  r = RunCli(core::StrCat("eval --task human_joints --dataset ", test_dir.string(),
                          " --predictions ", gt.string(), " --json ", eval.string(),
                          " --bootstrap-resamples 20"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const core::Json json = core::ReadJsonFile(eval);
  EXPECT_EQ(json["leakage"]["nearest_train_pose_m"], entry["leakage"]["nearest_train_pose_m"]);
  EXPECT_EQ(json["split"]["train"]["name"], "tiny_train");
  // Without the training set the record names, eval still scores, with no leakage report.
  for (const auto& e : fs::directory_iterator(cache / "datasets"))
    if (e.is_directory() && e.path().filename().string().starts_with("tiny_train-"))
      fs::remove_all(e.path());
  r = RunCli(core::StrCat("eval --task human_joints --dataset ", test_dir.string(),
                          " --predictions ", gt.string(), " --json ", eval.string(),
                          " --bootstrap-resamples 20"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(core::ReadJsonFile(eval)["leakage"].is_null());

  // A split sharing a body shape is refused before anything is generated, naming the key.
  std::string shared(kSplitSuite);
  shared.replace(shared.find("body.shapes=[12]"), 16, "body.shapes=[7]");
  core::WriteFileAtomically(suite, shared);
  r = RunCli(core::StrCat("bench --suite ", suite.string(), " --cache ", cache.string(), " --out ",
                          out.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("datasets.tiny_test.test_of"));
  EXPECT_THAT(r.output, HasSubstr("body.shapes share 7"));
}

TEST(SuiteCommand, IndexWritesBothPagesAndRefusesWhatIsNotAFolder) {
  core::ScopedTempDir temp("posebench-index-test");
  const fs::path dir = temp.path() / "results";
  fs::create_directories(dir / "tiny");
  core::WriteFileAtomically(dir / "tiny" / "results.json",
                            R"({"suite": "tiny", "commit": "abc", "machine": {}, "entries": []})");
  Result r = RunCli(core::StrCat("bench --index ", dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr((dir / "index.md").string()));
  EXPECT_THAT(r.output, HasSubstr((dir / "index.html").string()));
  EXPECT_THAT(core::ReadFileToString(dir / "index.md"), HasSubstr("[tiny](tiny/leaderboard.md)"));
  EXPECT_THAT(core::ReadFileToString(dir / "index.html"), HasSubstr("tiny/leaderboard.html"));

  const fs::path file = dir / "tiny" / "results.json";
  r = RunCli(core::StrCat("bench --index ", file.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(core::StrCat("posebench: error: ", file.string())));
  EXPECT_THAT(r.output, HasSubstr("not a folder"));
  EXPECT_EQ(RunCli(core::StrCat("bench --index ", (dir / "missing").string())).exit_code, 2);
  EXPECT_EQ(RunCli(core::StrCat("bench --index ", dir.string(), " --suite smoke")).exit_code, 2);

  // A malformed results file: exit 2 naming it, and the index stays as it was.
  const std::string before = core::ReadFileToString(dir / "index.md");
  core::WriteFileAtomically(file, "{\"suite\": 1}");
  r = RunCli(core::StrCat("bench --index ", dir.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(file.string()));
  EXPECT_EQ(core::ReadFileToString(dir / "index.md"), before);
}

TEST(SuiteCommand, ASuiteRunBesideAnIndexRegeneratesIt) {
  core::ScopedTempDir temp("posebench-index-test");
  core::WriteFileAtomically(temp.path() / "tiny.yaml", kTinyConfig);
  const fs::path suite = temp.path() / "split_suite.yaml";
  core::WriteFileAtomically(suite, kSplitSuite);
  const fs::path dir = temp.path() / "results";
  fs::create_directories(dir);
  ASSERT_EQ(RunCli(core::StrCat("bench --index ", dir.string())).exit_code, 0);
  EXPECT_THAT(core::ReadFileToString(dir / "index.md"), Not(HasSubstr("tiny_split")));
  const Result r = RunCli(core::StrCat("bench --suite ", suite.string(), " --cache ",
                                       (temp.path() / "cache").string(), " --out ",
                                       (dir / "tiny_split").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr((dir / "index.md").string()));
  const std::string md = core::ReadFileToString(dir / "index.md");
  EXPECT_THAT(md, HasSubstr("[tiny_split](tiny_split/leaderboard.md)"));
  EXPECT_THAT(md, HasSubstr("| disjoint |"));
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
