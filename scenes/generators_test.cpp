#include "scenes/generators.h"

#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config.h"
#include "core/error.h"
#include "core/image.h"
#include "scenes/generator_config.h"
#include "scenes/pixel_sampling.h"

namespace posebench::scenes {
namespace {

using ::testing::HasSubstr;

std::string BadInputMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error thrown";
  return "";
}

TEST(GeneratorConfig, ResolvedYamlListsEveryValueReadWithDefaults) {
  GeneratorConfig config(core::ParseYamlConfig(
      "kind: test\ncamera:\n  width: 64\nnoise:\n  sigma: 0.25\n", "test.yaml"));
  EXPECT_EQ(config.Get<std::string>("kind", ""), "test");
  EXPECT_EQ(config.GetInRange<int>("camera.width", 320, 16, 4096), 64);
  EXPECT_EQ(config.GetInRange<int>("camera.height", 48, 16, 4096), 48);  // Default.
  EXPECT_EQ(config.Get<double>("noise.sigma", 0.1), 0.25);
  EXPECT_EQ(config.Get<std::vector<std::string>>("names", {"a", "b"}).size(), 2u);
  config.Record("camera.fov_deg", core::Json(0.1 + 0.2));
  config.RejectUnknownKeys();
  EXPECT_EQ(config.ResolvedYaml(),
            "kind: \"test\"\n"
            "camera:\n"
            "  width: 64\n"
            "  height: 48\n"
            "  fov_deg: 0.30000000000000004\n"
            "noise:\n"
            "  sigma: 0.25\n"
            "names: [\"a\",\"b\"]\n");
  // The resolved YAML reads back to the same values.
  GeneratorConfig again(core::ParseYamlConfig(config.ResolvedYaml(), "resolved.yaml"));
  EXPECT_EQ(again.Get<double>("camera.fov_deg", 0.0), 0.1 + 0.2);
  EXPECT_EQ(again.Get<std::vector<std::string>>("names", {}), (std::vector<std::string>{"a", "b"}));
}

TEST(GeneratorConfig, UnknownKeyIsRejectedWithItsPath) {
  GeneratorConfig config(core::ParseYamlConfig("camera:\n  widht: 64\n", "test.yaml"));
  config.GetInRange<int>("camera.width", 320, 16, 4096);
  EXPECT_THAT(BadInputMessage([&] { config.RejectUnknownKeys(); }), HasSubstr("camera.widht"));
}

TEST(LoadGenerator, RejectsMissingAndUnknownKinds) {
  EXPECT_THAT(BadInputMessage([] { LoadGeneratorFromText("seed: 1\n", "c.yaml"); }),
              HasSubstr("kind"));
  EXPECT_THAT(BadInputMessage([] { LoadGeneratorFromText("kind: teapot_party\n", "c.yaml"); }),
              HasSubstr("skeleton_pairs"));
  EXPECT_THAT(
      BadInputMessage([] { LoadGeneratorFromText("kind: skeleton_pairs\nframes: 0\n", "c.yaml"); }),
      HasSubstr("frames"));
}

TEST(DatasetKinds, EveryKindHasANameSummaryAndFactory) {
  ASSERT_FALSE(DatasetKinds().empty());
  for (const auto& kind : DatasetKinds()) {
    EXPECT_FALSE(kind.name.empty());
    EXPECT_FALSE(kind.summary.empty()) << kind.name;
    EXPECT_NE(kind.create, nullptr) << kind.name;
  }
}

TEST(SampleForegroundPixels, IsDeterministicDistinctAndOnTheMask) {
  core::Image<uint8_t> mask(40, 30, 1, 0);
  for (int y = 5; y < 25; ++y) {
    for (int x = 10; x < 30; ++x) mask(x, y) = 1;  // 400 foreground pixels.
  }
  const auto a = SampleForegroundPixels(mask.view(), 50, 7, 3);
  const auto b = SampleForegroundPixels(mask.view(), 50, 7, 3);
  const auto c = SampleForegroundPixels(mask.view(), 50, 7, 4);
  ASSERT_EQ(a.size(), 50u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(mask(a[i].x, a[i].y), 1);
    if (i > 0) {
      EXPECT_LT(a[i - 1].y * 40 + a[i - 1].x, a[i].y * 40 + a[i].x);  // Raster order, distinct.
    }
  }
  // Fewer foreground pixels than asked for: all of them.
  EXPECT_EQ(SampleForegroundPixels(mask.view(), 1000, 7, 3).size(), 400u);
  EXPECT_TRUE(SampleForegroundPixels(core::Image<uint8_t>(8, 8, 1, 0).view(), 10, 7, 3).empty());
}

TEST(SampleForegroundPixels, IsUniformOverTheForeground) {
  core::Image<uint8_t> mask(20, 10, 1, 1);  // 200 pixels, draw 20 per frame.
  std::vector<int> counts(200, 0);
  for (int frame = 0; frame < 2000; ++frame) {
    for (const auto& p : SampleForegroundPixels(mask.view(), 20, 1, frame))
      ++counts[p.y * 20 + p.x];
  }
  // Expected 200 per pixel; binomial sd ~ 13.4: every count within 6 sd.
  for (const int count : counts) {
    EXPECT_GT(count, 120);
    EXPECT_LT(count, 280);
  }
}

}  // namespace
}  // namespace posebench::scenes
