#include "benchmarks/split.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <yaml-cpp/yaml.h>

#include "bodymodels/procedural_poses.h"
#include "bodymodels/retarget.h"
#include "bodymodels/shapes.h"
#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/file.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "scenes/dataset_writer.h"
#include "scenes/human_dataset.h"
#include "scenes/human_scene.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;

YAML::Node Lookup(const YAML::Node& root, std::string_view dotted) {
  YAML::Node node;
  node.reset(root);
  for (const std::string& key : core::StrSplit(std::string(dotted), '.')) {
    if (!node.IsMap()) return YAML::Node();
    const YAML::Node child = node[key];
    if (!child.IsDefined() || child.IsNull()) return YAML::Node();
    node.reset(child);  // Not operator=, which would assign through the handle.
  }
  return node;
}

template <typename T>
T Get(const YAML::Node& root, std::string_view key, T fallback, std::string_view where) {
  const YAML::Node node = Lookup(root, key);
  if (!node.IsDefined() || node.IsNull()) return fallback;
  try {
    return node.as<T>();
  } catch (const YAML::Exception& e) {
    throw core::Error::BadInput(core::StrCat(where, ": ", key), e.what());
  }
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

std::string Range(double lo, double hi, std::string_view unit) {
  return core::StrCat("[", Number(lo), ", ", Number(hi), "] ", unit);
}

// "distance identical [1.5, 4] m" / "distance overlaps: [1.5, 4] m vs [3, 5] m" / "... disjoint".
std::string CompareRange(std::string_view name, double a_lo, double a_hi, double b_lo, double b_hi,
                         std::string_view unit) {
  if (a_lo == b_lo && a_hi == b_hi)
    return core::StrCat(name, " identical ", Range(a_lo, a_hi, unit));
  const bool overlap = std::max(a_lo, b_lo) <= std::min(a_hi, b_hi);
  return core::StrCat(name, overlap ? " overlaps: " : " disjoint: ", Range(a_lo, a_hi, unit),
                      " (train) vs ", Range(b_lo, b_hi, unit), " (test)");
}

core::Json MaterialJson(const PoseMaterial& m) {
  return {{"kind", m.kind},
          {"shapes", m.shapes},
          {"clips", m.clips},
          {"frame_range", {m.frame_begin, m.frame_end}},
          {"procedural_fraction", m.procedural_fraction},
          {"camera",
           {{"distance_m", {m.distance_min_m, m.distance_max_m}},
            {"height_m", {m.height_min_m, m.height_max_m}},
            {"yaw_deg", {m.yaw_min_deg, m.yaw_max_deg}}}}};
}

fs::path WithoutTrailingSeparator(const fs::path& dir) {
  return dir.has_filename() ? dir : dir.parent_path();
}

core::Json FiniteOrNull(double v) {
  return std::isfinite(v) ? core::Json(v) : core::Json(nullptr);
}

struct FramePoses {
  std::vector<double> joints;  // 20 joints in the world frame, flattened (metrics/leakage.h).
  std::vector<std::pair<std::string, int64_t>> mocap;  // (mocap_source, mocap_frame) per frame.
  std::vector<int> shapes;
};

// The ground-truth skeletons of a skeleton_pairs dataset, in the world frame.
FramePoses ReadPairPoses(const fs::path& dir) {
  const scenes::SkeletonPairsDataset data = scenes::SkeletonPairsDataset::Open(dir);
  constexpr int kJoints = bodymodels::kNumJoints;
  FramePoses out;
  out.joints.resize(static_cast<size_t>(data.frames() * kJoints * 3));
  out.mocap.resize(static_cast<size_t>(data.frames()));
  out.shapes.resize(static_cast<size_t>(data.frames()));
  core::ParallelFor(0, data.frames(), 16, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::SkeletonPair pair = data.Read(f);
      for (int j = 0; j < kJoints; ++j) {
        const Eigen::Vector3d& p = pair.gt_world_m[static_cast<size_t>(j)];
        const auto at = static_cast<size_t>((f * kJoints + j) * 3);
        out.joints[at] = p.x();
        out.joints[at + 1] = p.y();
        out.joints[at + 2] = p.z();
      }
      out.mocap[static_cast<size_t>(f)] = {pair.mocap_clip, pair.mocap_frame};
      out.shapes[static_cast<size_t>(f)] = pair.shape_id;
    }
  });
  return out;
}

FramePoses ReadFramePoses(const fs::path& dir) {
  if (fs::exists(dir / "skeleton_pairs.json")) return ReadPairPoses(dir);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dir);
  constexpr int kJoints = bodymodels::kNumJoints;
  FramePoses out;
  out.joints.resize(static_cast<size_t>(data.frames() * kJoints * 3));
  out.mocap.resize(static_cast<size_t>(data.frames()));
  out.shapes.resize(static_cast<size_t>(data.frames()));
  std::vector<double>& poses = out.joints;
  core::ParallelFor(0, data.frames(), 16, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame =
          data.Read(f, {.depth = false, .parts = false, .mask = false});
      if (frame.joints_camera_m.size() != static_cast<size_t>(kJoints))
        throw core::Error::BadInput(dir.string(),
                                    core::StrCat("frame ", f, " has ", frame.joints_camera_m.size(),
                                                 " joints, expected ", kJoints));
      for (int j = 0; j < kJoints; ++j) {
        const Eigen::Vector3d p =
            frame.camera.T_world_from_camera * frame.joints_camera_m[static_cast<size_t>(j)];
        const auto at = static_cast<size_t>((f * kJoints + j) * 3);
        poses[at] = p.x();
        poses[at + 1] = p.y();
        poses[at + 2] = p.z();
      }
      out.mocap[static_cast<size_t>(f)] = {frame.mocap_source, frame.mocap_frame};
      out.shapes[static_cast<size_t>(f)] = frame.shape_id;
    }
  });
  return out;
}

}  // namespace

PoseMaterial ReadPoseMaterial(const std::string& config_yaml, std::string_view where) {
  YAML::Node root;
  try {
    root = YAML::Load(config_yaml);
  } catch (const YAML::Exception& e) {
    throw core::Error::BadInput(where, core::StrCat("config: ", e.what()));
  }
  PoseMaterial m;
  m.kind = Get<std::string>(root, "kind", "", where);
  const bool pairs = m.kind == "skeleton_pairs";
  if (m.kind != "human_depth" && m.kind != "human_stereo" && !pairs)
    throw core::Error::BadInput(
        where, core::StrCat("test_of needs human_depth, human_stereo or skeleton_pairs datasets, "
                            "not kind '",
                            m.kind, "'"));
  std::vector<int> all_shapes;
  for (int i = 0; i < static_cast<int>(bodymodels::StandardBodyShapes().size()); ++i)
    all_shapes.push_back(i);
  m.shapes = Get<std::vector<int>>(root, "body.shapes", all_shapes, where);
  // skeleton_pairs names its pose keys motion.* (docs/datasets_human.md).
  const std::string clips_key = pairs ? "motion.clips" : "pose.clips";
  const std::string range_key = pairs ? "motion.frame_range" : "pose.frame_range";
  m.clips = Get<std::vector<std::string>>(root, clips_key, bodymodels::MocapClipIds(), where);
  const std::vector<double> range = Get<std::vector<double>>(root, range_key, {0.0, 1.0}, where);
  if (range.size() != 2)
    throw core::Error::BadInput(core::StrCat(where, ": ", range_key), "must be [begin, end]");
  m.frame_begin = range[0];
  m.frame_end = range[1];
  if (pairs) {
    // Its camera keys differ too: a distance range, a height range and a yaw of ±max_yaw_deg
    // about the sequence's first facing direction.
    m.distance_min_m = Get<double>(root, "camera.min_distance_m", 2.0, where);
    m.distance_max_m = Get<double>(root, "camera.max_distance_m", 4.0, where);
    m.height_min_m = Get<double>(root, "camera.min_height_m", 0.8, where);
    m.height_max_m = Get<double>(root, "camera.max_height_m", 1.6, where);
    const double yaw = Get<double>(root, "camera.max_yaw_deg", 180.0, where);
    m.yaw_min_deg = -yaw;
    m.yaw_max_deg = yaw;
    return m;
  }
  m.procedural_fraction = Get<double>(root, "pose.procedural_fraction", 0.0, where);
  const scenes::HumanSceneOptions d;
  m.distance_min_m = Get<double>(root, "camera.distance_min_m", d.distance_min_m, where);
  m.distance_max_m = Get<double>(root, "camera.distance_max_m", d.distance_max_m, where);
  m.height_min_m = Get<double>(root, "camera.height_min_m", d.height_min_m, where);
  m.height_max_m = Get<double>(root, "camera.height_max_m", d.height_max_m, where);
  m.yaw_min_deg = Get<double>(root, "camera.yaw_min_deg", d.yaw_min_deg, where);
  m.yaw_max_deg = Get<double>(root, "camera.yaw_max_deg", d.yaw_max_deg, where);
  return m;
}

SplitCheck CheckSplit(const PoseMaterial& train, const PoseMaterial& test) {
  SplitCheck check;
  for (int s : test.shapes)
    if (std::find(train.shapes.begin(), train.shapes.end(), s) != train.shapes.end() &&
        std::find(check.shared_shapes.begin(), check.shared_shapes.end(), s) ==
            check.shared_shapes.end())
      check.shared_shapes.push_back(s);
  std::sort(check.shared_shapes.begin(), check.shared_shapes.end());
  const bool ranges_overlap =
      std::max(train.frame_begin, test.frame_begin) < std::min(train.frame_end, test.frame_end);
  // With no mocap in a side (procedural only), its clips contribute no frame.
  const bool train_mocap = train.procedural_fraction < 1.0;
  const bool test_mocap = test.procedural_fraction < 1.0;
  if (ranges_overlap && train_mocap && test_mocap) {
    for (const std::string& c : test.clips)
      if (std::find(train.clips.begin(), train.clips.end(), c) != train.clips.end())
        check.overlapping_clips.push_back(c);
  }
  check.test_procedural = test.procedural_fraction > 0.0;
  std::vector<std::string> problems;
  if (!check.shared_shapes.empty()) {
    std::vector<std::string> ids;
    for (int s : check.shared_shapes) ids.push_back(std::to_string(s));
    problems.push_back(core::StrCat("body.shapes share ", core::StrJoin(ids, ", ")));
  }
  if (!check.overlapping_clips.empty())
    problems.push_back(
        core::StrCat("pose.frame_range ", Range(test.frame_begin, test.frame_end, ""),
                     "overlaps the training ", Range(train.frame_begin, train.frame_end, ""),
                     "in clip(s) ", core::StrJoin(check.overlapping_clips, ", ")));
  if (check.test_procedural)
    problems.push_back(
        "pose.procedural_fraction must be 0 in a test set (procedural poses are "
        "allowed in training only)");
  check.disjoint = problems.empty();
  check.problem = core::StrJoin(problems, "; ");
  check.camera_overlap =
      core::StrCat(CompareRange("distance", train.distance_min_m, train.distance_max_m,
                                test.distance_min_m, test.distance_max_m, "m"),
                   "; ",
                   CompareRange("height", train.height_min_m, train.height_max_m, test.height_min_m,
                                test.height_max_m, "m"),
                   "; ",
                   CompareRange("yaw", train.yaw_min_deg, train.yaw_max_deg, test.yaw_min_deg,
                                test.yaw_max_deg, "deg"),
                   " (allowed: every frame draws its view independently)");
  return check;
}

fs::path SplitRecordPath(const fs::path& dataset_dir) {
  const fs::path dir = WithoutTrailingSeparator(dataset_dir);
  return dir.parent_path() / (dir.filename().string() + ".split.json");
}

core::Json SplitJson(const SplitSide& train, const SplitSide& test, const PoseMaterial& train_m,
                     const PoseMaterial& test_m, const SplitCheck& check) {
  const fs::path record_dir = SplitRecordPath(test.dir).parent_path();
  const fs::path train_dir = WithoutTrailingSeparator(train.dir);
  const fs::path relative = train_dir.lexically_relative(record_dir.empty() ? "." : record_dir);
  return {{"format", kSplitFormat},
          {"train",
           {{"name", train.name},
            {"dir", relative.empty() ? train_dir.generic_string() : relative.generic_string()},
            {"hash", train.hash}}},
          {"test", {{"name", test.name}, {"hash", test.hash}}},
          {"disjoint", check.disjoint},
          {"shared_shapes", check.shared_shapes},
          {"shared_clip_frames", 0},
          {"overlapping_clips", check.overlapping_clips},
          {"camera_overlap", check.camera_overlap},
          {"train_material", MaterialJson(train_m)},
          {"test_material", MaterialJson(test_m)}};
}

void WriteSplitRecord(const fs::path& test_dir, const core::Json& split) {
  core::WriteJsonFile(SplitRecordPath(test_dir), split);
}

std::optional<core::Json> ReadSplitRecord(const fs::path& dataset_dir) {
  const fs::path path = SplitRecordPath(dataset_dir);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  core::Json json = core::ReadJsonFile(path);
  if (!json.is_object() || json.value("format", "") != kSplitFormat || !json.contains("train") ||
      !json["train"].is_object() || !json["train"].contains("dir") ||
      !json["train"]["dir"].is_string())
    throw core::Error::BadInput(path.string(),
                                core::StrCat("not a ", kSplitFormat, " record with train.dir"));
  return json;
}

fs::path SplitTrainDir(const fs::path& dataset_dir, const core::Json& split) {
  const fs::path dir = split["train"]["dir"].get<std::string>();
  return dir.is_absolute() ? dir : SplitRecordPath(dataset_dir).parent_path() / dir;
}

DatasetLeakageReport DatasetLeakage(const fs::path& train_dir, const fs::path& test_dir) {
  const FramePoses train = ReadFramePoses(train_dir);
  const FramePoses test = ReadFramePoses(test_dir);
  metrics::PoseDistanceOptions options;
  options.num_joints = bodymodels::kNumJoints;
  options.root_joint = bodymodels::Index(bodymodels::Joint::kHipCenter);
  const std::vector<double> nearest =
      metrics::NearestPoseDistances(train.joints, test.joints, options);
  DatasetLeakageReport report;
  report.poses =
      metrics::SummariseLeakage(nearest, static_cast<int64_t>(train.shapes.size()), 0.01);
  const std::set<std::pair<std::string, int64_t>> train_mocap(train.mocap.begin(),
                                                              train.mocap.end());
  const std::set<int> train_shapes(train.shapes.begin(), train.shapes.end());
  for (size_t f = 0; f < test.shapes.size(); ++f) {
    if (test.mocap[f].first != bodymodels::kProceduralClip && train_mocap.contains(test.mocap[f]))
      ++report.frames_sharing_mocap_frame;
    if (train_shapes.contains(test.shapes[f])) ++report.frames_sharing_shape;
  }
  return report;
}

core::Json LeakageJson(const metrics::LeakageSummary& s, std::string_view train_dataset) {
  return {{"train_dataset", train_dataset},
          {"train_frames", s.train_poses},
          {"test_frames", s.test_poses},
          {"nearest_train_pose_m",
           {{"p5", FiniteOrNull(s.p5_m)},
            {"p50", FiniteOrNull(s.p50_m)},
            {"p95", FiniteOrNull(s.p95_m)},
            {"min", FiniteOrNull(s.min_m)},
            {"mean", FiniteOrNull(s.mean_m)}}},
          {"within_m", s.within_m},
          {"fraction_within_1cm", s.fraction_within},
          {"flagged", s.flagged},
          {"alignment",
           "mean joint distance in the world frame after subtracting the hip centre (translation "
           "only, no rotation)"}};
}

core::Json LeakageJson(const DatasetLeakageReport& report, std::string_view train_dataset) {
  core::Json json = LeakageJson(report.poses, train_dataset);
  json["test_frames_sharing_mocap_frame"] = report.frames_sharing_mocap_frame;
  json["test_frames_sharing_shape"] = report.frames_sharing_shape;
  if (report.frames_sharing_mocap_frame > 0) json["flagged"] = true;
  return json;
}

std::string LeakageLine(const core::Json& leakage) {
  if (!leakage.is_object()) return "no training set recorded";
  const core::Json& d = leakage["nearest_train_pose_m"];
  const auto cell = [&](const char* key) {
    if (!d.contains(key) || !d[key].is_number()) return std::string("n/a");
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.3f", d[key].get<double>());
    return std::string(buffer);
  };
  char percent[32];
  std::snprintf(percent, sizeof(percent), "%.1f%%",
                100.0 * leakage.value("fraction_within_1cm", 0.0));
  const int64_t shared = leakage.value("test_frames_sharing_mocap_frame", int64_t{0});
  return core::StrCat(
      "nearest training pose p5/p50/p95 ", cell("p5"), "/", cell("p50"), "/", cell("p95"), " m; ",
      percent, " within 1 cm",
      shared > 0 ? core::StrCat("; ", shared, " test frame(s) share a mocap frame with training")
                 : "",
      leakage.value("flagged", false) ? " FLAGGED" : "");
}

EvalProtocol EvaluateProtocol(const std::filesystem::path& dataset_dir,
                              const std::filesystem::path& train_dataset) {
  EvalProtocol protocol;
  std::filesystem::path train_dir = train_dataset;
  if (train_dir.empty()) {
    if (const auto record = ReadSplitRecord(dataset_dir)) {
      protocol.split = *record;
      train_dir = SplitTrainDir(dataset_dir, *record);
      if (!std::filesystem::exists(train_dir / scenes::kManifestFile)) {
        // A record whose training set was removed from the cache: score anyway, say why.
        protocol.warning = core::StrCat("the split record names training set ", train_dir.string(),
                                        ", which is not there; no leakage report");
        return protocol;
      }
    }
  }
  if (!train_dir.empty())
    protocol.leakage = LeakageJson(DatasetLeakage(train_dir, dataset_dir), train_dir.string());
  return protocol;
}

}  // namespace posebench::benchmarks
