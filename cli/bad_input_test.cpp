// Every kind of input posebench reads, broken in the ways docs/reliability.md lists, run through
// the real binary: bad input exits 2 with one line naming the file (and line, key or column)
// first; nothing is written. Each row prints "RELIABILITY | kind | case | exit | message" so the
// table in docs/reliability.md can be checked against a run.
#include <functional>
#include <iostream>
#include <utility>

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

const std::string kSource = POSEBENCH_SOURCE_DIR;
const std::string kPairsConfig = kSource + "/scenes/configs/skeleton_pairs_quick.yaml";
const std::string kBvh = "/usr/share/assimp/models/BVH/01_01.bvh";  // assimp-testmodels.

// The capsule body at 64x48 (as in eval_command_test.cpp): seconds under the sanitizers.
constexpr std::string_view kTinyHumanConfig = R"(kind: human_depth
seed: 21
frames: 4
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: false}
)";

// Files (not folders: `render` creates its --out folder before reading the mesh) under `dir`.
int FilesUnder(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    n += it->is_regular_file() ? 1 : 0;
  return n;
}

struct Case {
  Case(std::string kind_, std::string bad_, std::string arguments_, std::string message_,
       int exit_code_ = 2, int max_lines_ = 1)
      : kind(std::move(kind_)),
        bad(std::move(bad_)),
        arguments(std::move(arguments_)),
        message(std::move(message_)),
        exit_code(exit_code_),
        max_lines(max_lines_) {}
  std::string kind;       // Input kind (the table's row group).
  std::string bad;        // What is wrong with it.
  std::string arguments;  // posebench arguments.
  std::string message;    // Expected in the first line of stderr (the file, line, key or column).
  int exit_code;
  int max_lines;  // 1; 2 for CLI11's parse errors, which add "Run 'posebench --help' for usage."
};

// Inputs shared by the cases: a tiny human_depth dataset, a small forest model file and the
// exported ground truth, made once.
class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = new core::ScopedTempDir("posebench-bad-input");
    const fs::path config = *temp_ / "tiny.yaml";
    core::WriteFileAtomically(config, kTinyHumanConfig);
    const auto generated = RunPosebenchCommand(
        core::StrCat("--quiet generate ", Quote(config), " --out ", Quote(*temp_ / "human")));
    ASSERT_EQ(generated.exit_code, 0) << generated.error;
    core::WriteFileAtomically(
        *temp_ / "params.yaml",
        "num_trees: 1\nmax_depth: 4\ncandidate_features: 20\ncandidate_thresholds: 5\n");
    const auto trained = RunPosebenchCommand(core::StrCat(
        "--quiet train --method shotton_parts --dataset ", Quote(*temp_ / "human"), " --params ",
        Quote(*temp_ / "params.yaml"), " --out ", Quote(*temp_ / "forest.model")));
    ASSERT_EQ(trained.exit_code, 0) << trained.error;
    ASSERT_EQ(RunPosebenchCommand(core::StrCat("--quiet train --method mean_pose --dataset ",
                                               Quote(*temp_ / "human"), " --out ",
                                               Quote(*temp_ / "mean.model")))
                  .exit_code,
              0);
    ASSERT_EQ(RunPosebenchCommand(core::StrCat("--quiet export-gt --task human_joints --dataset ",
                                               Quote(*temp_ / "human"), " --out ",
                                               Quote(*temp_ / "gt.jsonl")))
                  .exit_code,
              0);
  }
  static void TearDownTestSuite() {
    delete temp_;
    temp_ = nullptr;
  }

  static fs::path Dir() { return temp_->path(); }
  // Writes `contents` to DIR/name; returns the quoted path.
  static std::string Write(const std::string& name, std::string_view contents) {
    fs::create_directories((Dir() / name).parent_path());
    core::WriteFileAtomically(Dir() / name, contents);
    return Quote(Dir() / name);
  }
  // A copy of the tiny dataset with `edit` applied to it.
  static std::string DatasetCopy(const std::string& name,
                                 const std::function<void(const fs::path&)>& edit) {
    const fs::path copy = Dir() / name;
    fs::remove_all(copy);
    fs::copy(Dir() / "human", copy, fs::copy_options::recursive);
    edit(copy);
    return Quote(copy);
  }

  // Runs every case; each must exit with its code, print at most max_lines lines on stderr, the
  // first naming what is wrong, and write nothing to `guarded` (outputs the cases name).
  static void Expect(const std::vector<Case>& cases) {
    for (const auto& c : cases) {
      const auto result = RunPosebenchCommand(c.arguments);
      const std::string first_line = result.error.substr(0, result.error.find('\n'));
      std::cout << "RELIABILITY | " << c.kind << " | " << c.bad << " | " << result.exit_code
                << " | " << first_line << '\n';
      EXPECT_EQ(result.exit_code, c.exit_code) << c.kind << " / " << c.bad << ": " << result.error;
      EXPECT_THAT(first_line, HasSubstr(c.message)) << c.kind << " / " << c.bad;
      EXPECT_LE(std::count(result.error.begin(), result.error.end(), '\n'), c.max_lines)
          << c.kind << " / " << c.bad << ":\n"
          << result.error;
      EXPECT_EQ(FilesUnder(Dir() / "out"), 0) << c.kind << " / " << c.bad << " wrote output";
      std::error_code ec;
      fs::remove_all(Dir() / "out", ec);
    }
  }

  static core::ScopedTempDir* temp_;
};
core::ScopedTempDir* BadInput::temp_ = nullptr;

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(BadInput, ConfigsExitTwoNamingTheFileAndKey) {
  const std::string good = core::ReadFileToString(kPairsConfig);
  const std::string out = " --out " + Quote(Dir() / "out");
  auto gen = [&](const std::string& name, const std::string& text) {
    return "generate " + Write(name, text) + out;
  };
  Expect({
      {"config YAML", "truncated", gen("trunc.yaml", good.substr(0, 200)), "frames: has no value"},
      {"config YAML", "empty", gen("empty.yaml", ""), "empty.yaml: kind: missing"},
      {"config YAML", "syntax error", gen("syntax.yaml", "kind: [\n"), "syntax.yaml: YAML syntax"},
      {"config YAML", "wrong type", gen("type.yaml", Replace(good, "width: 160", "width: abc")),
       "camera.width: expected an integer, got 'abc' (line 7)"},
      {"config YAML", "huge value (overflows int)",
       gen("huge.yaml", Replace(good, "width: 160", "width: 99999999999")), "camera.width"},
      {"config YAML", "huge value (out of range)",
       gen("range.yaml", Replace(good, "width: 160", "width: 1000000")),
       "camera.width: must be in [16, 4096], got 1000000"},
      {"config YAML", "NaN",
       gen("nan.yaml", Replace(good, "sigma_visible_m: 0.015", "sigma_visible_m: .nan")),
       "estimator.sigma_visible_m: expected a finite number"},
      {"config YAML", "wrong units (mm for m)",
       gen("mm.yaml", Replace(good, "min_distance_m: 2.0", "min_distance_m: 2000.0")),
       "camera.min_distance_m: must be in [0.5, 20], got 2000"},
      {"config YAML", "wrong units (rad for deg)",
       gen("rad.yaml", Replace(good, "horizontal_fov_deg: 58.5", "horizontal_fov_deg: 1.02")),
       "camera.horizontal_fov_deg: must be in [10, 150]"},
      {"config YAML", "unknown key", gen("unknown.yaml", good + "colour: 2\n"),
       "colour: unknown key"},
      {"config YAML", "duplicate key", gen("dup.yaml", good + "seed: 2\n"), "seed: duplicate key"},
      {"config YAML", "unknown kind",
       gen("kind.yaml", Replace(good, "kind: skeleton_pairs", "kind: nope")),
       "kind: must be one of"},
      {"config YAML", "negative count", gen("neg.yaml", Replace(good, "frames: 48", "frames: -5")),
       "frames: must be in [1,"},
      {"config YAML", "a list, not a mapping", gen("list.yaml", "- a\n"),
       "expected a mapping of keys at the top level"},
      {"config YAML", "missing file", "generate " + Quote(Dir() / "absent.yaml") + out,
       "absent.yaml: cannot open for reading"},
  });
}

TEST_F(BadInput, BvhFilesExitTwoNamingTheFileAndLine) {
  const std::string good = core::ReadFileToString(kBvh);
  const std::string out = " --out " + Quote(Dir() / "out" / "pose.ply");
  auto pose = [&](const std::string& name, const std::string& text) {
    return "body pose --body capsule --bvh " + Write(name, text) + out;
  };
  std::string nan_motion = good;
  const size_t motion = nan_motion.find("Frame Time:");
  const size_t first_value = nan_motion.find('\n', motion) + 1;
  nan_motion.replace(first_value, nan_motion.find(' ', first_value) - first_value, "nan");
  Expect({
      {"BVH", "truncated", pose("trunc.bvh", good.substr(0, 3000)), "trunc.bvh:"},
      {"BVH", "empty", pose("empty.bvh", ""), "empty.bvh:1: expected 'HIERARCHY'"},
      {"BVH", "wrong keyword", pose("kw.bvh", Replace(good, "ROOT", "ROOTX")),
       "kw.bvh:2: expected 'ROOT'"},
      {"BVH", "more than 6 channels", pose("ch.bvh", Replace(good, "CHANNELS 6", "CHANNELS 7")),
       "ch.bvh:5: more than 6 channels"},
      {"BVH", "huge frame count",
       pose("frames.bvh", Replace(good, "Frames: 2752", "Frames: 99999999999")), "frames.bvh:"},
      {"BVH", "NaN in the motion", pose("nan.bvh", nan_motion), "nan.bvh:"},
      {"BVH", "missing file", "body pose --body capsule --bvh " + Quote(Dir() / "absent.bvh") + out,
       "absent.bvh: cannot open for reading"},
      {"BVH", "frame out of range",
       "body pose --body capsule --bvh " + kBvh + " --frame 999999" + out, "--frame: must be in"},
  });
}

TEST_F(BadInput, MeshesExitTwoNamingTheFile) {
  const std::string out = " --width 32 --height 24 --out " + Quote(Dir() / "out");
  auto render = [&](const std::string& name, const std::string& text) {
    return "render --mesh " + Write(name, text) + out;
  };
  Expect({
      {"mesh", "empty PLY", render("empty.ply", ""), "empty.ply:1: bad PLY header"},
      {"mesh", "empty OBJ", render("empty.obj", ""), "empty.obj: cannot load mesh"},
      {"mesh", "wrong type (text as PLY)", render("text.ply", "hello\n"),
       "text.ply:1: bad PLY header: first line must be 'ply'"},
      {"mesh", "NaN vertex", render("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
       "nan.obj: vertex 0 has a non-finite position"},
      {"mesh", "huge vertex (1e300, inf as float)",
       render("huge.obj", "v 1e300 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
       "huge.obj: vertex 0 has a non-finite position"},
      {"mesh", "face index out of range",
       render("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), "index.obj: cannot load mesh"},
      {"glTF", "infinite positions (BoxWithInfinites.glb)",
       "render --mesh /usr/share/assimp/models/glTF2/BoxWithInfinites-glTF-Binary/"
       "BoxWithInfinites.glb" +
           out,
       "BoxWithInfinites.glb: vertex 0 has a non-finite position"},
      {"mesh", "missing file", "render --mesh " + Quote(Dir() / "absent.ply") + out,
       "--mesh: File does not exist", 2, 2},
  });
}

TEST_F(BadInput, ForestModelFilesExitTwoNamingTheFile) {
  const std::string good = core::ReadFileToString(Dir() / "forest.model");
  std::string flipped = good;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x01);
  const std::string predict_out = " --out " + Quote(Dir() / "out" / "p.jsonl");
  Expect({
      {"forest model", "truncated", "forest info " + Write("trunc.model", good.substr(0, 1000)),
       "trunc.model: truncated file"},
      {"forest model", "empty", "forest info " + Write("empty.model", ""),
       "empty.model: not a posebench forest file"},
      {"forest model", "one flipped byte", "forest info " + Write("flip.model", flipped),
       "flip.model: checksum mismatch"},
      {"forest model", "wrong type (YAML)", "forest info " + Write("yaml.model", kTinyHumanConfig),
       "yaml.model: not a posebench forest file"},
      {"forest model", "missing file", "forest info " + Quote(Dir() / "absent.model"),
       "absent.model: cannot open for reading"},
      {"forest model", "truncated, to predict",
       "predict --method shotton_parts --model " + Quote(Dir() / "trunc.model") + " --dataset " +
           Quote(Dir() / "human") + predict_out,
       "trunc.model: truncated file"},
      {"forest model", "another method's model",
       "predict --method mean_pose --model " + Quote(Dir() / "forest.model") + " --dataset " +
           Quote(Dir() / "human") + predict_out,
       "forest.model: is a posebench forest model (e.g. shotton_parts), not a mean_pose model"},
  });
}

// Methods that read another method's predictions (--input NAME=FILE): the identity method.
TEST_F(BadInput, MethodInputsExitTwoNamingTheInputOrFile) {
  ASSERT_EQ(RunPosebenchCommand(core::StrCat("--quiet train --method identity --dataset ",
                                             Quote(Dir() / "human"), " --out ",
                                             Quote(Dir() / "identity.model")))
                .exit_code,
            0);
  // A good input: the identity method writes the estimates back unchanged.
  const fs::path copied = Dir() / "identity.jsonl";
  ASSERT_EQ(RunPosebenchCommand(core::StrCat("--quiet predict --method identity --model ",
                                             Quote(Dir() / "identity.model"), " --dataset ",
                                             Quote(Dir() / "human"), " --out ", Quote(copied),
                                             " --input estimates=", Quote(Dir() / "gt.jsonl")))
                .exit_code,
            0);
  EXPECT_EQ(core::ReadFileToString(copied), core::ReadFileToString(Dir() / "gt.jsonl"));
  const std::string gt = core::ReadFileToString(Dir() / "gt.jsonl");
  const std::string short_gt = gt.substr(0, gt.rfind('\n', gt.size() - 2) + 1);
  const std::string predict = "predict --method identity --model " +
                              Quote(Dir() / "identity.model") + " --dataset " +
                              Quote(Dir() / "human") + " --out " + Quote(Dir() / "out" / "p.jsonl");
  Expect({
      {"method input", "missing", predict, "identity needs input 'estimates' (to predict)"},
      {"method input", "not NAME=FILE", predict + " --input estimates",
       "--input: 'estimates' is not NAME=FILE"},
      {"method input", "missing file", predict + " --input estimates=" + Quote(Dir() / "absent"),
       "input estimates: no such file"},
      {"method input", "unknown name", predict + " --input other=" + Quote(Dir() / "gt.jsonl"),
       "identity reads inputs estimates to predict, not 'other'"},
      {"method input", "a frame short",
       predict + " --input estimates=" + Write("short.jsonl", short_gt), "short.jsonl: no frame"},
      {"method input", "to a method without inputs",
       "predict --method mean_pose --model " + Quote(Dir() / "mean.model") + " --dataset " +
           Quote(Dir() / "human") + " --out " + Quote(Dir() / "out" / "p.jsonl") +
           " --input estimates=" + Quote(Dir() / "gt.jsonl"),
       "mean_pose reads no input to predict, not 'estimates'"},
      {"method input", "another method's model",
       "predict --method identity --model " + Quote(Dir() / "mean.model") + " --dataset " +
           Quote(Dir() / "human") + " --out " + Quote(Dir() / "out" / "p.jsonl") +
           " --input estimates=" + Quote(Dir() / "gt.jsonl"),
       "mean.model: not an identity model (format)"},
  });
}

TEST_F(BadInput, JointPredictionFilesExitTwoNamingTheFileAndLine) {
  const std::string gt = core::ReadFileToString(Dir() / "gt.jsonl");
  std::vector<core::Json> lines;
  for (const auto& line : core::StrSplit(gt, '\n'))
    if (!line.empty()) lines.push_back(core::Json::parse(line));
  auto jsonl = [](const std::vector<core::Json>& rows, const std::string& tail = "") {
    std::string text;
    for (const auto& row : rows) text += row.dump() + "\n";
    return text + tail;
  };
  auto edited = [&](const std::function<void(core::Json&)>& edit) {
    std::vector<core::Json> copy = lines;
    edit(copy[0]);
    return jsonl(copy);
  };
  const std::string eval = "eval --task human_joints --bootstrap-resamples 10 --dataset " +
                           Quote(Dir() / "human") + " --json " + Quote(Dir() / "out" / "e.json") +
                           " --predictions ";
  std::string nan_line = lines[1].dump();
  nan_line.replace(nan_line.find("[[") + 2,
                   nan_line.find(',', nan_line.find("[[")) - (nan_line.find("[[") + 2), "NaN");
  Expect({
      {"joint predictions", "truncated line", eval + Write("trunc.jsonl", gt.substr(0, 500)),
       "trunc.jsonl:1: parse error"},
      {"joint predictions", "wrong joint count",
       eval + Write("count.jsonl", edited([](core::Json& j) { j["joints"].erase(19); })),
       "count.jsonl:1: \"joints\" has 19 rows, expected 20"},
      {"joint predictions", "2-D joints", eval + Write("2d.jsonl", edited([](core::Json& j) {
                                                         for (auto& row : j["joints"]) row.erase(2);
                                                       })),
       "2d.jsonl:1: joint 0 must be [x, y, z]"},
      {"joint predictions", "NaN",
       eval + Write("nan.jsonl", lines[0].dump() + "\n" + nan_line + "\n"), "nan.jsonl:2:"},
      {"joint predictions", "unknown key",
       eval + Write("unknown.jsonl", edited([](core::Json& j) { j["extra"] = 1; })),
       "unknown.jsonl:1: unknown key 'extra'"},
      {"joint predictions", "frame twice",
       eval + Write("twice.jsonl", jsonl(lines) + lines[0].dump() + "\n"),
       "twice.jsonl:" + std::to_string(lines.size() + 1) + ": frame 0 appears twice"},
      {"joint predictions", "wrong type (frame as string)",
       eval + Write("type.jsonl", edited([](core::Json& j) { j["frame"] = "0"; })),
       "type.jsonl:1: \"frame\" must be a non-negative integer"},
      {"joint predictions", "missing file", eval + Quote(Dir() / "absent.jsonl"),
       "absent.jsonl: cannot open for reading"},
  });
}

// skeleton_correction scores complete skeletons: a missing frame or a null joint is refused, not
// scored as missed; so is a skeleton_pairs dataset without its ground-truth skeleton (GS).
TEST_F(BadInput, SkeletonCorrectionInputsExitTwoNamingTheFileAndFrame) {
  const std::string gt = core::ReadFileToString(Dir() / "gt.jsonl");
  std::vector<core::Json> lines;
  for (const auto& line : core::StrSplit(gt, '\n'))
    if (!line.empty()) lines.push_back(core::Json::parse(line));
  auto jsonl = [](const std::vector<core::Json>& rows) {
    std::string text;
    for (const auto& row : rows) text += row.dump() + "\n";
    return text;
  };
  std::vector<core::Json> missing = lines;
  missing.erase(missing.begin() + 2);
  std::vector<core::Json> null_joint = lines;
  null_joint[1]["joints"][6] = nullptr;
  std::vector<core::Json> short_rows = lines;
  short_rows[0]["joints"].erase(19);
  std::string nan_line = lines[1].dump();
  nan_line.replace(nan_line.find("[[") + 2,
                   nan_line.find(',', nan_line.find("[[")) - (nan_line.find("[[") + 2), "NaN");

  const fs::path pairs_config = Dir() / "pairs.yaml";
  core::WriteFileAtomically(pairs_config,
                            "kind: skeleton_pairs\nseed: 5\nframes: 3\ncamera: {width: 64, "
                            "height: 48}\nmotion: {clips: [bvh_01_01], frame_stride: 20, "
                            "sequence_frames: 3}\nbody: {shapes: [0]}\noutput: {write_depth: "
                            "false}\n");
  const fs::path pairs = Dir() / "pairs_no_gs";
  ASSERT_EQ(RunPosebenchCommand(
                core::StrCat("--quiet generate ", Quote(pairs_config), " --out ", Quote(pairs)))
                .exit_code,
            0);
  core::Json frame = core::ReadJsonFile(pairs / "frames/000001.json");
  frame.erase("gt_camera_m");
  core::WriteJsonFile(pairs / "frames/000001.json", frame);

  const std::string eval = "eval --task skeleton_correction --bootstrap-resamples 10 --json " +
                           Quote(Dir() / "out" / "e.json") + " --dataset ";
  const std::string human = eval + Quote(Dir() / "human") + " --predictions ";
  Expect({
      {"skeleton corrections", "missing frame", human + Write("sc_missing.jsonl", jsonl(missing)),
       "sc_missing.jsonl: frame 2 has no prediction"},
      {"skeleton corrections", "null joint", human + Write("sc_null.jsonl", jsonl(null_joint)),
       "sc_null.jsonl:2: frame 1: joint 6 (WristLeft) is null"},
      {"skeleton corrections", "NaN",
       human + Write("sc_nan.jsonl", lines[0].dump() + "\n" + nan_line + "\n"), "sc_nan.jsonl:2:"},
      {"skeleton corrections", "wrong joint count",
       human + Write("sc_count.jsonl", jsonl(short_rows)),
       "sc_count.jsonl:1: \"joints\" has 19 rows, expected 20"},
      {"skeleton_pairs dataset", "frame without its GS",
       eval + Quote(pairs) + " --predictions " + Quote(Dir() / "gt.jsonl"),
       "frames/000001.json: [json.exception.out_of_range.403] key 'gt_camera_m' not found"},
      {"skeleton_pairs dataset", "frame without its GS (export-gt)",
       "export-gt --task skeleton_correction --dataset " + Quote(pairs) + " --out " +
           Quote(Dir() / "out" / "gt.jsonl"),
       "frames/000001.json: [json.exception.out_of_range.403] key 'gt_camera_m' not found"},
  });
}

TEST_F(BadInput, DatasetsOnDiskExitTwoNamingTheFile) {
  const std::string predict = "predict --method mean_pose --model " + Quote(Dir() / "mean.model") +
                              " --out " + Quote(Dir() / "out" / "p.jsonl") + " --dataset ";
  const std::string train = "train --method shotton_parts --params " +
                            Quote(Dir() / "params.yaml") + " --out " +
                            Quote(Dir() / "out" / "m.model") + " --dataset ";
  const std::string export_gt =
      "export-gt --task human_joints --out " + Quote(Dir() / "out" / "gt.jsonl") + " --dataset ";
  auto edit_frame_json = [](const std::string& key) {
    return [key](const fs::path& dir) {
      core::Json frame = core::ReadJsonFile(dir / "frames/000002/frame.json");
      frame[key].erase(frame[key].size() - 1);
      core::WriteJsonFile(dir / "frames/000002/frame.json", frame);
    };
  };
  Expect({
      {"EXR in a dataset", "truncated depth.exr",
       predict + DatasetCopy("exr",
                             [](const fs::path& d) {
                               const std::string bytes =
                                   core::ReadFileToString(d / "frames/000000/depth.exr");
                               core::WriteFileAtomically(d / "frames/000000/depth.exr",
                                                         bytes.substr(0, 200));
                             }),
       "frames/000000/depth.exr: not a valid EXR file"},
      {"PNG in a dataset", "text as parts.png",
       train + DatasetCopy("png",
                           [](const fs::path& d) {
                             core::WriteFileAtomically(d / "frames/000001/parts.png", "garbage\n");
                           }),
       "frames/000001/parts.png: not a PNG file"},
      {"PNG in a dataset", "empty parts.png",
       train + DatasetCopy("png0",
                           [](const fs::path& d) {
                             core::WriteFileAtomically(d / "frames/000001/parts.png", "");
                           }),
       "frames/000001/parts.png: not a PNG file"},
      {"dataset", "frame.json with 19 of 20 joints",
       export_gt + DatasetCopy("joints", edit_frame_json("joints_camera_m")),
       "frames/000002/frame.json: joints_camera_m, joints_px and joint_visible have 19, 20 and "
       "20 entries"},
      {"dataset", "frame.json with 19 joint_visible flags",
       export_gt + DatasetCopy("visible", edit_frame_json("joint_visible")),
       "frames/000002/frame.json: joints_camera_m, joints_px and joint_visible have 20, 20 and "
       "19 entries"},
      {"dataset", "missing frame file",
       predict + DatasetCopy("missing",
                             [](const fs::path& d) { fs::remove(d / "frames/000003/depth.exr"); }),
       "frames/000003/depth.exr: no such file"},
      {"dataset", "no manifest.json",
       predict +
           DatasetCopy("nomanifest", [](const fs::path& d) { fs::remove(d / "manifest.json"); }),
       "manifest.json: cannot open for reading"},
      {"dataset", "not a folder", predict + Quote(Dir() / "absent"), "absent: no such dataset"},
      {"dataset", "resumed with another config",
       "generate " + kPairsConfig + " --resume --out " + Quote(Dir() / "human"),
       "holds a dataset made with a different config"},
      {"dataset", "--out holds other files", "generate " + kPairsConfig + " --out " + Quote(Dir()),
       "exists, is not empty and holds no posebench dataset"},
  });
}

TEST_F(BadInput, CliArgumentsExitTwoNamingTheOption) {
  const std::string out = " --out " + Quote(Dir() / "out");
  Expect({
      {"CLI arguments", "unknown option", "generate " + kPairsConfig + " --bogus" + out,
       "The following argument was not expected: --bogus", 2, 2},
      {"CLI arguments", "--threads not a number", "--threads abc info", "--threads", 2, 2},
      {"CLI arguments", "--threads negative", "--threads -4 info",
       "--threads: Value -4 not in range 1 to 4096", 2, 2},
      {"CLI arguments", "--frames not a number", "generate " + kPairsConfig + " --frames abc" + out,
       "--frames: 'abc' is not a number", 2, 2},
      {"CLI arguments", "--frames zero", "generate " + kPairsConfig + " --frames 0" + out,
       "--frames: '0' is not positive", 2, 2},
      {"CLI arguments", "--shard out of range", "generate " + kPairsConfig + " --shard 3/3" + out,
       "--shard: expected I/N with 0 <= I < N, got '3/3'"},
      {"CLI arguments", "unknown subcommand", "frobnicate", "unknown subcommand 'frobnicate'", 2,
       2},
      {"CLI arguments", "unknown task",
       "eval --task no_such_task --dataset " + Quote(Dir() / "human") + " --predictions " +
           Quote(Dir() / "gt.jsonl"),
       "--task: unknown task 'no_such_task'"},
  });
}

}  // namespace
}  // namespace posebench::cli
