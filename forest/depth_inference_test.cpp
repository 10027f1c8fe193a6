#include "forest/depth_inference.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/image.h"
#include "forest/leaves.h"
#include "forest/objectives.h"
#include "forest/train.h"

namespace posebench::forest {
namespace {

// A 48 x 36 image: a slanted plane of depth 2-3 m inside a disc, background (0) outside; the
// label is the quadrant of the disc.
struct Scene {
  core::Image<float> depth{48, 36, 1, 0.0f};
  DepthImageSamples samples;
  std::vector<int32_t> labels;
};

Scene MakeScene() {
  Scene s;
  s.samples.depth_m.push_back(s.depth.view());
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x) {
      const float dx = static_cast<float>(x) - 24.0f, dy = static_cast<float>(y) - 18.0f;
      if (dx * dx + dy * dy > 15.0f * 15.0f) continue;
      s.depth(x, y) = 2.0f + 0.02f * static_cast<float>(x);
      s.samples.pixels.push_back({0, static_cast<uint16_t>(x), static_cast<uint16_t>(y)});
      s.labels.push_back((dx < 0 ? 0 : 1) + (dy < 0 ? 0 : 2));
    }
  return s;
}

// Trains on the scene with the given feature options and checks the evaluator against
// PredictAverage on every pixel, and with background skipped.
void CheckEvaluatorAgainstPredictAverage(const DepthComparisonFeature::Options& feature_options,
                                         bool expect_shortcut) {
  const Scene scene = MakeScene();
  const DepthComparisonFeature feature(scene.samples, feature_options);
  const ShannonObjective objective(scene.labels, 4);
  const ClassHistogramLeaf leaf(scene.labels, 4);
  TrainOptions options;
  options.num_trees = 3;
  options.max_depth = 8;
  options.candidate_features = 20;
  const auto forest =
      Train(feature, objective, leaf, static_cast<int64_t>(scene.samples.pixels.size()), options);

  DepthImageSamples all;
  all.depth_m.push_back(scene.depth.view());
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x)
      all.pixels.push_back({0, static_cast<uint16_t>(x), static_cast<uint16_t>(y)});
  const DepthComparisonFeature all_feature(all, feature_options);
  std::vector<float> expected(all.pixels.size() * 4);
  PredictAverage(forest, all_feature, static_cast<int64_t>(all.pixels.size()), expected);

  const DepthForestEvaluator evaluator(forest, feature_options);
  EXPECT_EQ(evaluator.has_background_shortcut(), expect_shortcut);
  std::vector<float> every(expected.size()), foreground(expected.size());
  const DepthInferenceSummary every_summary =
      evaluator.PredictAverage(scene.depth.view(), every, {.skip_background = false});
  const DepthInferenceSummary fg_summary =
      evaluator.PredictAverage(scene.depth.view(), foreground, {.skip_background = true});
  const auto surface = static_cast<int64_t>(scene.samples.pixels.size());
  EXPECT_EQ(every_summary.pixels_evaluated, expect_shortcut ? surface : 48 * 36);
  EXPECT_EQ(every_summary.background_shortcut, expect_shortcut);
  EXPECT_EQ(fg_summary.pixels_evaluated, surface);
  int64_t mismatches = 0;
  for (size_t i = 0; i < expected.size(); ++i) mismatches += every[i] != expected[i];
  EXPECT_EQ(mismatches, 0);
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x)
      for (int k = 0; k < 4; ++k) {
        const size_t i = (static_cast<size_t>(y) * 48 + x) * 4 + k;
        EXPECT_EQ(foreground[i], scene.depth(x, y) > 0.0f ? expected[i] : 0.0f);
      }
}

TEST(DepthForestEvaluator, EqualsPredictAverageOnEveryPixel) {
  // Offsets up to 40 px m against a 1000 m background: background pixels take the shortcut.
  CheckEvaluatorAgainstPredictAverage({.max_offset_px_m = 40.0f}, true);
}

TEST(DepthForestEvaluator, EqualsPredictAverageWithoutTheBackgroundShortcut) {
  // A 10 m background: offsets move background probes by up to 4 px, so every pixel is traversed.
  CheckEvaluatorAgainstPredictAverage({.max_offset_px_m = 40.0f, .background_depth_m = 10.0f},
                                      false);
}

TEST(DepthForestEvaluator, RefusesAWronglySizedOutput) {
  const Forest<DepthComparisonFeature::Params> forest;
  const DepthForestEvaluator evaluator(forest, {});
  const core::Image<float> depth(8, 8, 1, 1.0f);
  std::vector<float> out(3);
  EXPECT_THROW(evaluator.PredictAverage(depth.view(), out), core::Error);
}

}  // namespace
}  // namespace posebench::forest
