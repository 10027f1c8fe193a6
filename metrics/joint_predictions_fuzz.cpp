// Fuzz target: joint prediction files, JSON lines (metrics/prediction_files.h), read for the
// canonical 20 joints. Seeds are files written by WriteJointPredictions, with a null joint and
// ranked proposals (docs/fuzzing.md).
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/internal/fuzz_target.h"
#include "metrics/prediction_files.h"

namespace core = posebench::core;
namespace metrics = posebench::metrics;

POSEBENCH_FUZZ_TARGET(joint_predictions_fuzz, data) {
  const auto path = core::internal::WriteFuzzFile("joints.jsonl", data);
  core::internal::ExpectSuccessOrBadInput([&] { metrics::ReadJointPredictions(path); });
}

POSEBENCH_FUZZ_SEEDS(joint_predictions_fuzz) {
  std::map<int64_t, metrics::JointPredictionFrame> frames;
  for (int64_t f = 0; f < 2; ++f) {
    metrics::JointPredictionFrame& frame = frames[f * 3];
    frame.joints = metrics::JointSet(20, 3);
    for (int j = 0; j < 20; ++j) frame.joints.row(j) << 0.01 * j, -0.02 * j, 2.0 + 0.1 * f;
    if (f == 1) {
      frame.joints.row(7).setConstant(std::numeric_limits<double>::quiet_NaN());
      frame.proposals.push_back(
          {.frame = 3, .joint = 4, .position_m = {0.1, 0.2, 2.5}, .confidence = 0.75});
      frame.proposals.push_back(
          {.frame = 3, .joint = 4, .position_m = {0.1, 0.3, 2.4}, .confidence = 0.5});
    }
  }
  const auto path = core::internal::FuzzScratchDir() / "seeds" / "joints.jsonl";
  std::filesystem::create_directories(path.parent_path());
  metrics::WriteJointPredictions(path, frames);
  return {core::internal::ReadFuzzFile(path)};
}
