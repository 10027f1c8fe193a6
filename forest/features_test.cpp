#include "forest/features.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"

namespace posebench::forest {
namespace {

TEST(DepthComparisonFeature, ProbesScaleWithDepthAndReadBackgroundOffImage) {
  // A 20x10 image: left half at 2 m, right half at 4 m, one background pixel.
  core::Image<float> depth(20, 10, 1, 2.0f);
  for (int y = 0; y < 10; ++y)
    for (int x = 10; x < 20; ++x) depth(x, y) = 4.0f;
  depth(3, 5) = 0.0f;
  DepthImageSamples samples;
  samples.depth_m.push_back(depth.view());
  samples.pixels = {{0, 5, 5}, {0, 15, 5}};
  DepthComparisonFeature::Options options;
  options.background_depth_m = 100.0f;
  const DepthComparisonFeature feature(samples, options);
  // u = (10 px m, 0): at 2 m it probes 5 px right (x = 10, depth 4); v = 0 probes the pixel itself.
  EXPECT_FLOAT_EQ(feature.Response({10.0f, 0.0f, 0.0f, 0.0f}, 0), 4.0f - 2.0f);
  // At 4 m the same offset moves 2.5 px (x = 17.5 -> 18): depth 4 - 4.
  EXPECT_FLOAT_EQ(feature.Response({10.0f, 0.0f, 0.0f, 0.0f}, 1), 0.0f);
  // Off the image and onto background both read the large constant.
  EXPECT_FLOAT_EQ(feature.Response({0.0f, -100.0f, 0.0f, 0.0f}, 0), 100.0f - 2.0f);
  EXPECT_FLOAT_EQ(feature.Response({-4.0f, 0.0f, 0.0f, 0.0f}, 0), 100.0f - 2.0f);
  EXPECT_FLOAT_EQ(feature.Response({1e30f, 1e30f, -1e30f, -1e30f}, 0), 0.0f);
}

// The trainer's passes (Responses, ResponsesBlock: surface boxes, no data-dependent branches)
// give exactly Response's values, at image edges, on holes, NaN and far-away depths, for offsets
// that leave the image or overflow, and on an image without any surface.
TEST(DepthComparisonFeature, BatchResponsesEqualResponseBitForBit) {
  core::Rng rng = core::Rng::ForItem(3, core::RngStream::kTest, 0);
  std::vector<core::Image<float>> images;
  images.emplace_back(40, 30, 1, 0.0f);
  for (int y = 5; y < 25; ++y)
    for (int x = 8; x < 33; ++x)
      images[0](x, y) = rng.Bernoulli(0.2) ? 0.0f : static_cast<float>(rng.Uniform(0.5, 5.0));
  images[0](8, 5) = std::nanf("");
  images[0](9, 5) = -1.0f;
  images[0](10, 5) = 5000.0f;            // Beyond background_depth_m: background.
  images.emplace_back(40, 30, 1, 0.0f);  // No surface at all.
  images.emplace_back(17, 9, 1, 2.0f);   // Surface up to every edge.
  DepthImageSamples samples;
  for (const auto& image : images) samples.depth_m.push_back(image.view());
  for (uint32_t i = 0; i < images.size(); ++i)
    for (int k = 0; k < 60; ++k)
      samples.pixels.push_back(
          {i, static_cast<uint16_t>(rng.UniformInt(static_cast<uint32_t>(images[i].width()))),
           static_cast<uint16_t>(rng.UniformInt(static_cast<uint32_t>(images[i].height())))});
  DepthComparisonFeature::Options options;
  options.max_offset_px_m = 60.0f;
  const DepthComparisonFeature feature(samples, options);
  std::vector<DepthComparisonFeature::Params> params;
  for (int k = 0; k < 40; ++k) params.push_back(feature.Draw(rng));
  params.push_back({1e30f, -1e30f, 3e38f, 3e38f});
  params.push_back({0.0f, 0.0f, 0.0f, 0.0f});
  std::vector<uint32_t> order;
  for (uint32_t s = 0; s < samples.pixels.size(); s += 1 + s % 3) order.push_back(s);
  std::vector<float> one(order.size()), block(order.size() * params.size());
  feature.ResponsesBlock(params, order, block.data());
  for (size_t q = 0; q < params.size(); ++q) {
    feature.Responses(params[q], order, one.data());
    for (size_t i = 0; i < order.size(); ++i) {
      const float want = feature.Response(params[q], order[i]);
      ASSERT_EQ(std::bit_cast<uint32_t>(one[i]), std::bit_cast<uint32_t>(want)) << q << " " << i;
      ASSERT_EQ(std::bit_cast<uint32_t>(block[q * order.size() + i]), std::bit_cast<uint32_t>(want))
          << q << " " << i;
    }
  }
}

TEST(IntegralChannels, RectMeanMatchesBruteForce) {
  core::Image<float> image(13, 9, 2);
  core::Rng rng = core::Rng::ForItem(1, core::RngStream::kTest, 0);
  for (float& v : image.pixels()) v = static_cast<float>(rng.Uniform());
  const IntegralChannels integral(image.view());
  for (int c = 0; c < 2; ++c) {
    double sum = 0;
    for (int y = 2; y < 7; ++y)
      for (int x = 3; x < 11; ++x) sum += image(x, y, c);
    EXPECT_NEAR(integral.RectMean(c, 3, 2, 11, 7), sum / 40.0, 1e-9);
  }
  // Clipped to the image; empty rectangles give 0.
  EXPECT_NEAR(integral.RectMean(0, -5, -5, 1, 1), image(0, 0, 0), 1e-9);
  EXPECT_EQ(integral.RectMean(0, 20, 20, 30, 30), 0.0);
}

TEST(RectangleFeature, IsTheDifferenceOfRectangleMeans) {
  core::Image<float> image(16, 16, 1, 0.0f);
  for (int y = 0; y < 16; ++y)
    for (int x = 8; x < 16; ++x) image(x, y) = 1.0f;
  const IntegralChannels integral(image.view());
  PatchSamples samples;
  samples.images = {&integral};
  samples.pixels = {{0, 8, 8}};
  const RectangleFeature feature(samples, 1, {});
  RectangleFeature::Params p;
  p.r1[0] = 1;  // [9, 12) x [8, 10): all ones.
  p.r1[2] = 3;
  p.r1[3] = 2;
  p.r2[0] = -4;  // [4, 6) x [8, 10): all zeros.
  p.r2[2] = 2;
  p.r2[3] = 2;
  EXPECT_FLOAT_EQ(feature.Response(p, 0), 1.0f);
  core::Rng rng = core::Rng::ForItem(2, core::RngStream::kTest, 0);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(feature.Validate(feature.Draw(rng)));
  p.channel = 1;
  EXPECT_FALSE(feature.Validate(p));
}

TEST(RgbdChannels, HasAllChannelsAndSaneValues) {
  core::Image<float> rgb(8, 8, 3, 0.5f), depth(8, 8, 1, 1.5f);
  for (int y = 0; y < 8; ++y)
    for (int x = 4; x < 8; ++x)
      for (int c = 0; c < 3; ++c) rgb(x, y, c) = 1.0f;
  const auto ch = ComputeRgbdChannels(rgb.view(), depth.view());
  ASSERT_EQ(ch.channels(), kRgbdChannels);
  EXPECT_FLOAT_EQ(ch(0, 0, 0), 1.5f);
  EXPECT_NEAR(ch(6, 3, 1), 100.0f, 0.01f);  // White has L = 100.
  EXPECT_NEAR(ch(6, 3, 2), 0.0f, 0.01f);
  EXPECT_GT(ch(3, 3, 4), 0.0f);          // Rising edge: positive x derivative.
  EXPECT_FLOAT_EQ(ch(1, 1, 8), 255.0f);  // Flat region: every neighbour >= centre.
  EXPECT_GT(ch(3, 3, 9), 0.0f);          // Horizontal gradient goes to orientation bin 0.
}

TEST(GridFeature, IsPixelMinusCellMedians) {
  // Points = (x, y, 1) on a 4x4 foreground square at [2, 6) x [2, 6) of an 8x8 image, 2x2 cells.
  core::Image<float> points(8, 8, 3, 0.0f);
  core::Image<uint8_t> mask(8, 8, 1, 0);
  for (int y = 2; y < 6; ++y)
    for (int x = 2; x < 6; ++x) {
      mask(x, y) = 1;
      points(x, y, 0) = static_cast<float>(x);
      points(x, y, 1) = static_cast<float>(y);
      points(x, y, 2) = 1.0f;
    }
  const std::vector<PixelSample> pixels = {{0, 2, 2}};
  const auto f = ComputeGridFeatures(points.view(), mask.view(), pixels, 2, 2);
  ASSERT_EQ(f.size(), 12u);
  // Cell (0,0) holds x, y in {2, 3}: the upper median is 3, so the pixel at 2 reads -1.
  EXPECT_FLOAT_EQ(f[0], -1.0f);
  EXPECT_FLOAT_EQ(f[1], -1.0f);
  EXPECT_FLOAT_EQ(f[2], 0.0f);
  // Cell (1,1) holds x, y in {4, 5}: median 5.
  EXPECT_FLOAT_EQ(f[9], -3.0f);
  EXPECT_FLOAT_EQ(f[10], -3.0f);
}

}  // namespace
}  // namespace posebench::forest
