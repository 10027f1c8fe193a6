// `posebench eval`, `export-gt`, `train`, `predict` on a tiny generated human_depth dataset, run
// through the real binary: exit codes, the joint prediction format and the metric names are the
// contract.
#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "cli/cli_testing.h"
#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr.
};

Result RunCli(const std::string& arguments) {
  const testing::CliResult r = testing::RunPosebenchCommand("--quiet " + arguments);
  return {r.exit_code, r.output + r.error};
}

// The capsule body at 64x48: seconds even under the sanitizers.
constexpr std::string_view kTinyConfig = R"(kind: human_depth
seed: 21
frames: 6
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: false}
)";

fs::path GenerateTinyDataset(const fs::path& dir, const std::string& name, int seed,
                             bool correspondences = false) {
  const fs::path config = dir / (name + ".yaml");
  std::string text(kTinyConfig);
  text.replace(text.find("seed: 21"), 8, core::StrCat("seed: ", seed));
  if (correspondences)
    text.replace(text.find("correspondences: false"), 22, "correspondences: true");
  core::WriteFileAtomically(config, text);
  const Result r =
      RunCli(core::StrCat("generate ", config.string(), " --out ", (dir / name).string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / name;
}

TEST(EvalCommand, ExportedGroundTruthScoresPerfectlyAndBadFilesExitTwoNamingTheLine) {
  core::ScopedTempDir temp("posebench-eval-test");
  const fs::path data = GenerateTinyDataset(temp.path(), "d", 21);
  const fs::path gt = temp.path() / "gt.jsonl";
  ASSERT_EQ(RunCli(core::StrCat("export-gt --task human_joints --dataset ", data.string(),
                                " --out ", gt.string()))
                .exit_code,
            0);
  // The contract's format: one line per frame, "frame" and 20 rows of 3 numbers.
  std::ifstream in(gt);
  int lines = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    const core::Json json = core::Json::parse(line);
    EXPECT_EQ(json["frame"].get<int>(), lines);
    ASSERT_EQ(json["joints"].size(), 20u);
    for (const auto& row : json["joints"]) ASSERT_EQ(row.size(), 3u);
  }
  EXPECT_EQ(lines, 6);

  const fs::path out = temp.path() / "eval.json";
  const Result r =
      RunCli(core::StrCat("eval --task human_joints --dataset ", data.string(), " --predictions ",
                          gt.string(), " --json ", out.string(), " --bootstrap-resamples 50"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const core::Json eval = core::ReadJsonFile(out);
  for (const char* name : {"worst_joint_acc@0.10", "joint_acc@0.10", "mAP@0.10"}) {
    ASSERT_TRUE(eval["metrics"].contains(name)) << name;
    EXPECT_DOUBLE_EQ(eval["metrics"][name]["value"].get<double>(), 1.0) << name;
    EXPECT_DOUBLE_EQ(eval["metrics"][name]["ci_low"].get<double>(), 1.0) << name;
  }
  EXPECT_DOUBLE_EQ(eval["metrics"]["msJE"]["value"].get<double>(), 0.0);

  // A prediction 0.2 m off on one joint of every frame: that joint is never within 0.1 m.
  std::string shifted;
  std::ifstream again(gt);
  for (std::string line; std::getline(again, line);) {
    core::Json json = core::Json::parse(line);
    json["joints"][3][2] = json["joints"][3][2].get<double>() + 0.2;
    shifted += json.dump() + "\n";
  }
  const fs::path shifted_file = temp.path() / "shifted.jsonl";
  core::WriteFileAtomically(shifted_file, shifted);
  ASSERT_EQ(RunCli(core::StrCat("eval --task human_joints --dataset ", data.string(),
                                " --predictions ", shifted_file.string(), " --json ", out.string()))
                .exit_code,
            0);
  const core::Json worse = core::ReadJsonFile(out);
  EXPECT_DOUBLE_EQ(worse["metrics"]["worst_joint_acc@0.10"]["value"].get<double>(), 0.0);
  EXPECT_NEAR(worse["metrics"]["joint_acc@0.10"]["value"].get<double>(), 19.0 / 20.0, 1e-12);
  EXPECT_NEAR(worse["metrics"]["msJE"]["value"].get<double>(), 0.2, 1e-9);

  // Bad files: one line naming the file and line, exit 2, and --json untouched.
  const std::string before = core::ReadFileToString(out);
  const fs::path bad = temp.path() / "bad.jsonl";
  core::WriteFileAtomically(bad, "{\"frame\": 0, \"joints\": []}\n");
  Result b = RunCli(core::StrCat("eval --task human_joints --dataset ", data.string(),
                                 " --predictions ", bad.string(), " --json ", out.string()));
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_THAT(b.output, HasSubstr(bad.string() + ":1"));
  core::WriteFileAtomically(
      bad, core::StrCat(shifted.substr(0, shifted.find('\n') + 1), "{\"frame\": 99, \"joints\": ",
                        core::Json::parse(shifted.substr(0, shifted.find('\n')))["joints"].dump(),
                        "}\n"));
  b = RunCli(core::StrCat("eval --task human_joints --dataset ", data.string(), " --predictions ",
                          bad.string(), " --json ", out.string()));
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_THAT(b.output, HasSubstr(bad.string() + ":2"));
  EXPECT_EQ(core::ReadFileToString(out), before);
  EXPECT_EQ(RunCli(core::StrCat("eval --task no_such_task --dataset ", data.string(),
                                " --predictions ", gt.string()))
                .exit_code,
            2);
}

TEST(EvalCommand, JsonHasLeakageNullWithoutATrainingSetAndPercentilesWithOne) {
  core::ScopedTempDir temp("posebench-eval-test");
  const fs::path data = GenerateTinyDataset(temp.path(), "d", 21);
  const fs::path gt = temp.path() / "gt.jsonl";
  ASSERT_EQ(RunCli(core::StrCat("export-gt --task human_joints --dataset ", data.string(),
                                " --out ", gt.string()))
                .exit_code,
            0);
  const fs::path out = temp.path() / "eval.json";
  const std::string eval =
      core::StrCat("eval --task human_joints --dataset ", data.string(), " --predictions ",
                   gt.string(), " --json ", out.string(), " --bootstrap-resamples 20");
  Result r = RunCli(eval);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("leakage: no training set recorded"));
  const core::Json without = core::ReadJsonFile(out);
  ASSERT_TRUE(without.contains("leakage"));
  EXPECT_TRUE(without["leakage"].is_null());

  // Scored against itself as the training set: every test pose is a training pose.
  r = RunCli(core::StrCat(eval, " --train-dataset ", data.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("FLAGGED"));
  const core::Json with = core::ReadJsonFile(out);
  ASSERT_TRUE(with["leakage"].is_object());
  for (const char* key : {"p5", "p50", "p95"})
    EXPECT_NEAR(with["leakage"]["nearest_train_pose_m"][key].get<double>(), 0.0, 1e-9) << key;
  EXPECT_EQ(with["leakage"]["flagged"], true);
  EXPECT_EQ(with["leakage"]["fraction_within_1cm"], 1.0);
  EXPECT_EQ(with["leakage"]["test_frames"], 6);
  EXPECT_EQ(with["leakage"]["test_frames_sharing_mocap_frame"], 6);
  EXPECT_EQ(with["leakage"]["test_frames_sharing_shape"], 6);

  // Another seed of the same config is not flagged unless its poses repeat (the tiny config's
  // single clip holds few poses, so they do): the report, not the flag, is what is checked here.
  const fs::path other = GenerateTinyDataset(temp.path(), "other", 22);
  r = RunCli(core::StrCat(eval, " --train-dataset ", other.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(core::ReadJsonFile(out)["leakage"]["train_frames"], 6);
}

TEST(EvalCommand, PartsAndCorrespondenceFoldersRoundTripAndBadFoldersExitTwo) {
  core::ScopedTempDir temp("posebench-eval-image-test");
  const fs::path data = GenerateTinyDataset(temp.path(), "d", 23, /*correspondences=*/true);
  const fs::path out = temp.path() / "eval.json";
  for (const char* task : {"human_parts", "human_correspondences"}) {
    SCOPED_TRACE(task);
    const fs::path gt = temp.path() / core::StrCat(task, "_gt");
    ASSERT_EQ(RunCli(core::StrCat("export-gt --task ", task, " --dataset ", data.string(),
                                  " --out ", gt.string()))
                  .exit_code,
              0);
    EXPECT_TRUE(fs::is_regular_file(gt / "format.json"));
    EXPECT_TRUE(fs::is_regular_file(
        gt / (std::string(task) == "human_parts" ? "000005.png" : "000005.exr")));
    const Result r =
        RunCli(core::StrCat("eval --task ", task, " --dataset ", data.string(), " --predictions ",
                            gt.string(), " --json ", out.string(), " --bootstrap-resamples 20"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const core::Json eval = core::ReadJsonFile(out);
    if (std::string(task) == "human_parts") {
      EXPECT_DOUBLE_EQ(eval["metrics"]["part_acc"]["value"].get<double>(), 1.0);
      EXPECT_DOUBLE_EQ(eval["metrics"]["part_mean_class_acc"]["value"].get<double>(), 1.0);
      EXPECT_EQ(eval["details"]["confusion"]["counts_truth_by_predicted"].size(), 32u);
    } else {
      for (const char* name : {"corr_acc@0.05", "corr_acc@0.15", "corr_acc_mean"})
        EXPECT_DOUBLE_EQ(eval["metrics"][name]["value"].get<double>(), 1.0) << name;
      EXPECT_DOUBLE_EQ(eval["metrics"]["corr_mean_error_m"]["value"].get<double>(), 0.0);
      EXPECT_EQ(eval["curves"]["correspondence"]["x"].size(), 51u);
    }
    // A missing frame counts as not predicted: accuracy drops by about a sixth.
    fs::remove(gt / (std::string(task) == "human_parts" ? "000000.png" : "000000.exr"));
    ASSERT_EQ(
        RunCli(core::StrCat("eval --task ", task, " --dataset ", data.string(), " --predictions ",
                            gt.string(), " --json ", out.string(), " --bootstrap-resamples 20"))
            .exit_code,
        0);
    const core::Json missing = core::ReadJsonFile(out);
    EXPECT_EQ(missing["missing_frames"].get<int>(), 1);
    const char* metric = std::string(task) == "human_parts" ? "part_acc" : "corr_acc@0.15";
    EXPECT_LT(missing["metrics"][metric]["value"].get<double>(), 0.95);
    EXPECT_GT(missing["metrics"][metric]["value"].get<double>(), 0.5);
    // A stray file, then a wrong format header: exit 2 naming the file; --json untouched.
    const std::string before = core::ReadFileToString(out);
    core::WriteFileAtomically(gt / "notes.txt", "x");
    Result b = RunCli(core::StrCat("eval --task ", task, " --dataset ", data.string(),
                                   " --predictions ", gt.string(), " --json ", out.string()));
    EXPECT_EQ(b.exit_code, 2);
    EXPECT_THAT(b.output, HasSubstr("notes.txt"));
    fs::remove(gt / "notes.txt");
    core::WriteFileAtomically(gt / "format.json",
                              "{\"format\": \"posebench.joints\", \"version\": 1}");
    b = RunCli(core::StrCat("eval --task ", task, " --dataset ", data.string(), " --predictions ",
                            gt.string(), " --json ", out.string()));
    EXPECT_EQ(b.exit_code, 2);
    EXPECT_THAT(b.output, HasSubstr("format.json"));
    EXPECT_EQ(core::ReadFileToString(out), before);
  }
  // A label image with a label that is no part.
  const fs::path parts = temp.path() / "human_parts_gt";
  core::WriteFileAtomically(parts / "format.json",
                            "{\"format\": \"posebench.parts\", \"version\": 1}");
  core::WriteFileAtomically(parts / "000001.png", "not a png");
  const Result b = RunCli(core::StrCat("eval --task human_parts --dataset ", data.string(),
                                       " --predictions ", parts.string()));
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_THAT(b.output, HasSubstr("000001.png"));
}

// skeleton_correction and human_joints on a skeleton_pairs dataset: both score the ground-truth
// skeletons (GS) that export-gt writes, in the joint prediction format.
TEST(EvalCommand, SkeletonCorrectionScoresSkeletonPairsThroughTheBinary) {
  core::ScopedTempDir temp("posebench-eval-test");
  const fs::path config = temp.path() / "pairs.yaml";
  core::WriteFileAtomically(config,
                            "kind: skeleton_pairs\nseed: 5\nframes: 4\ncamera: {width: 64, "
                            "height: 48}\nmotion: {clips: [bvh_01_01], frame_stride: 20, "
                            "sequence_frames: 2}\nbody: {shapes: [0, 7]}\noutput: {write_depth: "
                            "false}\n");
  const fs::path data = temp.path() / "pairs";
  ASSERT_EQ(RunCli(core::StrCat("generate ", config.string(), " --out ", data.string())).exit_code,
            0);
  const fs::path gt = temp.path() / "gt.jsonl";
  const fs::path gt_joints = temp.path() / "gt_joints.jsonl";
  ASSERT_EQ(RunCli(core::StrCat("export-gt --task skeleton_correction --dataset ", data.string(),
                                " --out ", gt.string()))
                .exit_code,
            0);
  ASSERT_EQ(RunCli(core::StrCat("export-gt --task human_joints --dataset ", data.string(),
                                " --out ", gt_joints.string()))
                .exit_code,
            0);
  EXPECT_EQ(core::ReadFileToString(gt), core::ReadFileToString(gt_joints));

  const fs::path out = temp.path() / "eval.json";
  const Result r = RunCli(core::StrCat("eval --task skeleton_correction --dataset ", data.string(),
                                       " --predictions ", gt.string(), " --json ", out.string(),
                                       " --bootstrap-resamples 20"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const core::Json eval = core::ReadJsonFile(out);
  EXPECT_EQ(eval["task"], "skeleton_correction");
  EXPECT_EQ(eval["frames"], 4);
  for (const char* key : {"value", "ci_low", "ci_high"}) {
    EXPECT_EQ(eval["metrics"]["msJE"][key].get<double>(), 0.0) << key;
    EXPECT_EQ(eval["metrics"]["regularity"][key].get<double>(), 1.0) << key;
  }
  for (const char* name : {"joint_acc@0.10", "worst_joint_acc@0.10"})
    EXPECT_EQ(eval["metrics"][name]["value"].get<double>(), 1.0) << name;
  for (const char* name : {"bone_length_error", "angle_violation_fraction"})
    EXPECT_EQ(eval["metrics"][name]["value"].get<double>(), 0.0) << name;
  EXPECT_EQ(eval["curves"]["per_joint_error_m"]["y"].size(), 20u);
  EXPECT_TRUE(eval["curves"].contains("worst_joint"));

  const Result joints =
      RunCli(core::StrCat("eval --task human_joints --dataset ", data.string(), " --predictions ",
                          gt.string(), " --json ", out.string(), " --bootstrap-resamples 20"));
  ASSERT_EQ(joints.exit_code, 0) << joints.output;
  const core::Json scored = core::ReadJsonFile(out);
  for (const char* name : {"worst_joint_acc@0.10", "worst_joint_acc19@0.10", "mAP@0.10"})
    EXPECT_EQ(scored["metrics"][name]["value"].get<double>(), 1.0) << name;
  EXPECT_TRUE(scored["curves"].contains("worst_joint19"));
}

TEST(MethodsCommand, ShottonPartsPredictsPartsAndCorrespondencesDeterministically) {
  core::ScopedTempDir temp("posebench-methods-image-test");
  const fs::path train = GenerateTinyDataset(temp.path(), "train", 33);
  const fs::path test = GenerateTinyDataset(temp.path(), "test", 34, /*correspondences=*/true);
  const fs::path params = temp.path() / "params.yaml";
  core::WriteFileAtomically(params,
                            "num_trees: 1\nmax_depth: 6\npixels_per_image: 100\n"
                            "candidate_features: 20\ncandidate_thresholds: 8\n"
                            "grid: {probability_thresholds: [0.1], bandwidths_m: [0.065], "
                            "push_backs_m: [0.0]}\n");
  const fs::path model = temp.path() / "parts.model";
  ASSERT_EQ(RunCli(core::StrCat("train --method shotton_parts --dataset ", train.string(),
                                " --out ", model.string(), " --params ", params.string()))
                .exit_code,
            0);
  for (const char* task : {"human_parts", "human_correspondences"}) {
    SCOPED_TRACE(task);
    std::string first_frame[2];
    for (int threads : {1, 2}) {
      const fs::path out = temp.path() / core::StrCat(task, threads);
      const Result p = RunCli(core::StrCat(
          "--threads ", threads, " predict --method shotton_parts --task ", task, " --model ",
          model.string(), " --dataset ", test.string(), " --out ", out.string()));
      ASSERT_EQ(p.exit_code, 0) << p.output;
      first_frame[threads - 1] = core::ReadFileToString(
          out / (std::string(task) == "human_parts" ? "000002.png" : "000002.exr"));
    }
    EXPECT_EQ(first_frame[0], first_frame[1]);
    const fs::path json = temp.path() / "e.json";
    const Result e =
        RunCli(core::StrCat("eval --task ", task, " --dataset ", test.string(), " --predictions ",
                            (temp.path() / core::StrCat(task, 1)).string(), " --json ",
                            json.string(), " --bootstrap-resamples 20"));
    ASSERT_EQ(e.exit_code, 0) << e.output;
    const core::Json eval = core::ReadJsonFile(json);
    const char* metric = std::string(task) == "human_parts" ? "part_acc" : "corr_acc@0.15";
    EXPECT_GT(eval["metrics"][metric]["value"].get<double>(), 0.0);
    EXPECT_LT(eval["metrics"][metric]["value"].get<double>(), 1.0);
  }
  // The joints of shotton_parts are all present (the missing-joint fallback): msJE is finite.
  const fs::path joints = temp.path() / "joints.jsonl";
  ASSERT_EQ(RunCli(core::StrCat("predict --method shotton_parts --model ", model.string(),
                                " --dataset ", test.string(), " --out ", joints.string()))
                .exit_code,
            0);
  EXPECT_THAT(core::ReadFileToString(joints), ::testing::Not(HasSubstr("null")));
  // mean_pose predicts joints only.
  const Result wrong =
      RunCli(core::StrCat("predict --method mean_pose --task human_parts --model ", model.string(),
                          " --dataset ", test.string(), " --out ", (temp.path() / "x").string()));
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_THAT(wrong.output, HasSubstr("human_parts"));
}

TEST(MethodsCommand, TrainAndPredictWriteScorableFilesDeterministically) {
  core::ScopedTempDir temp("posebench-methods-test");
  const fs::path train = GenerateTinyDataset(temp.path(), "train", 31);
  const fs::path test = GenerateTinyDataset(temp.path(), "test", 32);
  const fs::path params = temp.path() / "params.yaml";
  core::WriteFileAtomically(params,
                            "num_trees: 1\nmax_depth: 6\npixels_per_image: 100\n"
                            "candidate_features: 20\ncandidate_thresholds: 8\n"
                            "grid: {probability_thresholds: [0.1], bandwidths_m: [0.065], "
                            "push_backs_m: [0.0, 0.04]}\n");
  for (const char* method : {"shotton_parts", "mean_pose"}) {
    SCOPED_TRACE(method);
    std::string predictions[2];
    for (int threads : {1, 2}) {
      const fs::path model = temp.path() / core::StrCat(method, threads, ".model");
      const fs::path out = temp.path() / core::StrCat(method, threads, ".jsonl");
      const Result t = RunCli(core::StrCat(
          "--threads ", threads, " train --method ", method, " --dataset ", train.string(),
          " --out ", model.string(),
          std::string(method) == "shotton_parts" ? " --params " + params.string() : std::string()));
      ASSERT_EQ(t.exit_code, 0) << t.output;
      const Result p = RunCli(core::StrCat("--threads ", threads, " predict --method ", method,
                                           " --model ", model.string(), " --dataset ",
                                           test.string(), " --out ", out.string()));
      ASSERT_EQ(p.exit_code, 0) << p.output;
      predictions[threads - 1] = core::ReadFileToString(out);
    }
    EXPECT_EQ(predictions[0], predictions[1]);
    const fs::path out = temp.path() / core::StrCat(method, "1.jsonl");
    const Result e = RunCli(core::StrCat("eval --task human_joints --dataset ", test.string(),
                                         " --predictions ", out.string()));
    EXPECT_EQ(e.exit_code, 0) << e.output;
    EXPECT_THAT(e.output, HasSubstr("mAP@0.10"));
  }
  // Wrong model type, unknown method, unknown parameter: exit 2.
  EXPECT_EQ(RunCli(core::StrCat("predict --method shotton_parts --model ",
                                (temp.path() / "mean_pose1.model").string(), " --dataset ",
                                test.string(), " --out ", (temp.path() / "x.jsonl").string()))
                .exit_code,
            2);
  EXPECT_EQ(RunCli(core::StrCat("train --method nope --dataset ", train.string(), " --out ",
                                (temp.path() / "x.model").string()))
                .exit_code,
            2);
  core::WriteFileAtomically(params, "num_tress: 1\n");
  const Result bad =
      RunCli(core::StrCat("train --method shotton_parts --dataset ", train.string(), " --out ",
                          (temp.path() / "x.model").string(), " --params ", params.string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("num_tress"));
}

}  // namespace
}  // namespace posebench::cli
