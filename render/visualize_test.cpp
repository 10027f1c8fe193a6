#include "render/visualize.h"

#include <gtest/gtest.h>

namespace posebench::render {
namespace {

TEST(ColourizeDepth, KeepsInvalidBlackAndMapsNearToRedFarToBlue) {
  core::Image<float> depth(3, 1);
  depth(0, 0) = 0.0f;
  depth(1, 0) = 1.0f;
  depth(2, 0) = 2.0f;
  const core::Image<uint8_t> rgb = ColourizeDepth(depth.view());
  ASSERT_EQ(rgb.channels(), 3);
  EXPECT_EQ(rgb(0, 0, 0) + rgb(0, 0, 1) + rgb(0, 0, 2), 0);
  EXPECT_GT(rgb(1, 0, 0), rgb(1, 0, 2));  // Nearest: red end of Turbo.
  EXPECT_GT(rgb(2, 0, 2), rgb(2, 0, 0));  // Farthest: blue end.
  // A fixed range clamps: 2 m in [0.5, 1.5] is as far as 1.5 m.
  const core::Image<uint8_t> clamped = ColourizeDepth(depth.view(), 0.5, 1.5);
  EXPECT_EQ(clamped(2, 0, 2), ColourizeDepth(depth.view(), 0.5, 2.0)(2, 0, 2));
}

}  // namespace
}  // namespace posebench::render
