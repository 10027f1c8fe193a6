// Disjoint train/test splits of the human datasets (a suite dataset's `test_of` key): what pose
// material each side draws from (body shapes, mocap clips and frame ranges, procedural poses) and
// its camera ranges, the check that two sides share no body shape and no mocap frame, the split
// record kept beside a test dataset, and the leakage report `posebench eval` and the suites print
// from it (docs/benchmarks.md, "Protocol").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/json.h"
#include "metrics/leakage.h"

namespace posebench::benchmarks {

// The keys of a human dataset config that decide which poses and bodies it holds, with the
// generator's defaults for absent keys (docs/datasets.md).
struct PoseMaterial {
  std::string kind;
  std::vector<int> shapes;         // body.shapes
  std::vector<std::string> clips;  // pose.clips
  double frame_begin = 0.0;        // pose.frame_range
  double frame_end = 1.0;
  double procedural_fraction = 0.0;                   // pose.procedural_fraction
  double distance_min_m = 0.0, distance_max_m = 0.0;  // camera.*
  double height_min_m = 0.0, height_max_m = 0.0;
  double yaw_min_deg = 0.0, yaw_max_deg = 0.0;
};

// From a dataset config's text (overrides applied). A kind other than human_depth, human_stereo or
// skeleton_pairs (whose keys are motion.clips and motion.frame_range),
// or a malformed key, is a bad-input Error naming `where`.
PoseMaterial ReadPoseMaterial(const std::string& config_yaml, std::string_view where);

struct SplitCheck {
  bool disjoint = true;
  std::vector<int> shared_shapes;
  std::vector<std::string> overlapping_clips;  // Clips whose frame ranges overlap.
  bool test_procedural = false;                // Procedural poses in the test set (refused).
  std::string camera_overlap;                  // Reported, allowed.
  std::string problem;                         // Empty when disjoint; one line otherwise.
};

// Frame ranges are half-open fractions of a clip's frames, so two ranges that do not overlap as
// intervals select no common frame for any clip length. Procedural poses are allowed in training
// only: they are random draws within joint limits, which no range can keep apart from a test draw.
SplitCheck CheckSplit(const PoseMaterial& train, const PoseMaterial& test);

// The record of a test dataset's training set, written by the suite runner beside the test
// dataset's folder as <folder>.split.json (the folder itself stays exactly what the generator
// wrote, so `posebench verify` passes):
//   {"format": "posebench-split/1", "train": {"name", "dir", "hash"}, "test": {"name", "hash"},
//    "disjoint", "shared_shapes", "shared_clip_frames", "overlapping_clips", "camera_overlap",
//    "train_material": {...}, "test_material": {...}}
// "dir" is relative to the record's folder.
inline constexpr std::string_view kSplitFormat = "posebench-split/1";
std::filesystem::path SplitRecordPath(const std::filesystem::path& dataset_dir);

struct SplitSide {
  std::string name;
  std::filesystem::path dir;
  std::string hash;
};
core::Json SplitJson(const SplitSide& train, const SplitSide& test, const PoseMaterial& train_m,
                     const PoseMaterial& test_m, const SplitCheck& check);
void WriteSplitRecord(const std::filesystem::path& test_dir, const core::Json& split);
// The record beside `dataset_dir`, or nothing when there is none. A malformed record is a
// bad-input Error naming it.
std::optional<core::Json> ReadSplitRecord(const std::filesystem::path& dataset_dir);
// The training dataset's folder named by a record read beside `dataset_dir`.
std::filesystem::path SplitTrainDir(const std::filesystem::path& dataset_dir,
                                    const core::Json& split);

// Leakage of a human test dataset against its training dataset: each frame's joints in the world
// frame (T_world_from_camera of the frame; the scene draws the body in its mocap orientation and
// the camera around it, so a repeated mocap pose stays near whatever the view), compared by
// metrics::NearestPoseDistances with the hip centre as root.
// The frames' metadata is audited too: test frames drawn from a mocap frame (mocap_source,
// mocap_frame: perturbed and mirrored copies included) or on a body shape (shape_id) that some
// training frame also uses.
struct DatasetLeakageReport {
  metrics::LeakageSummary poses;
  int64_t frames_sharing_mocap_frame = 0;  // Procedural poses (no mocap frame) never count.
  int64_t frames_sharing_shape = 0;
};
DatasetLeakageReport DatasetLeakage(const std::filesystem::path& train_dir,
                                    const std::filesystem::path& test_dir);
// {"train_dataset", "train_frames", "test_frames", "nearest_train_pose_m": {p5, p50, p95, min,
//  mean}, "within_m", "fraction_within_1cm", "flagged", "alignment"}; flagged: a test pose within
// within_m of a training pose.
core::Json LeakageJson(const metrics::LeakageSummary& summary, std::string_view train_dataset);
// The same plus "test_frames_sharing_mocap_frame" and "test_frames_sharing_shape"; flagged also
// when a test frame shares a mocap frame with training.
core::Json LeakageJson(const DatasetLeakageReport& report, std::string_view train_dataset);
// One line for logs and leaderboards: "nearest training pose p5/p50/p95 0.031/0.070/0.140 m; 0.0%
// within 1 cm", then "; N test frame(s) share a mocap frame with training" when some do, and
// " FLAGGED" when flagged; "no training set recorded" for null.
std::string LeakageLine(const core::Json& leakage);

// What `posebench eval` and posebench.evaluate report about a dataset's protocol: its split record
// (null when it has none) and the leakage against `train_dataset` (empty: the training set the
// record names; null when neither is known, or when the record's training set is gone, which
// `warning` then says).
struct EvalProtocol {
  core::Json split = nullptr;
  core::Json leakage = nullptr;
  std::string warning;
};
EvalProtocol EvaluateProtocol(const std::filesystem::path& dataset_dir,
                              const std::filesystem::path& train_dataset = {});

}  // namespace posebench::benchmarks
