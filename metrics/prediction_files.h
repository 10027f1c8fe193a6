// Prediction files that any method — ours or an external one, such as a Python network — writes to
// be scored, and the ground truth exported in the same formats (docs/formats.md).
//
// Joints, format version 1: JSON lines, one frame per line,
//   {"frame": K, "joints": [[x, y, z], ..., one row per canonical joint]}
// in camera-frame metres in the canonical 20-joint order; null for a joint not predicted. An
// optional "proposals" member, [{"joint": j, "position": [x, y, z], "confidence": c}, ...], carries
// ranked joint hypotheses (Shotton-style) for average precision; without it every joint counts as
// one proposal of confidence 1. A first line {"format": "posebench.joints", "version": 1} is
// allowed.
//
// Object poses: the BOP results CSV, "scene_id,im_id,obj_id,score,R,t,time", R row-major 3x3 and t
// in millimetres, each space-separated; time in seconds (-1 when unknown). Converted to metres on
// reading.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "metrics/joint_metrics.h"
#include "metrics/object_metrics.h"

namespace posebench::metrics {

inline constexpr int kJointFormatVersion = 1;

struct JointPredictionFrame {
  JointSet joints;                       // num_joints x 3, NaN rows where the file has null.
  std::vector<JointProposal> proposals;  // Empty unless the file has "proposals".
};

// Frames by frame index. Every line must parse, have exactly num_joints rows of 3 finite numbers
// or null, and a frame index not seen before; errors name "<file>:<line>".
std::map<int64_t, JointPredictionFrame> ReadJointPredictions(const std::filesystem::path& path,
                                                             int num_joints = 20);
// Writes frames in increasing frame order, atomically; NaN rows become null.
void WriteJointPredictions(const std::filesystem::path& path,
                           const std::map<int64_t, JointPredictionFrame>& frames);

struct BopResult {
  int64_t scene_id = 0;
  int64_t im_id = 0;
  int obj_id = 0;
  double score = 0.0;
  RigidPose pose;  // Translation converted from the file's millimetres to metres.
  double time_s = -1.0;
};

// Reads a BOP results CSV (header line required); errors name "<file>:<line>" and the column.
std::vector<BopResult> ReadBopResults(const std::filesystem::path& path);
// Writes the BOP CSV with the header, translation in millimetres, atomically.
void WriteBopResults(const std::filesystem::path& path, const std::vector<BopResult>& results);

}  // namespace posebench::metrics
