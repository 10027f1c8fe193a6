#include "core/exr.h"

#include <cstring>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/rng.h"
#include "core/temp_dir.h"

namespace posebench::core {
namespace {

bool BitIdentical(const Image<float>& a, const Image<float>& b) {
  return a.width() == b.width() && a.height() == b.height() && a.channels() == b.channels() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

Image<float> RandomFloats(int width, int height, uint64_t seed) {
  Image<float> image(width, height);
  Rng rng(seed);
  for (float& v : image.pixels()) v = static_cast<float>(rng.Normal(0.0, 100.0));
  // Corner cases must survive too.
  image(0, 0) = 0.0f;
  image(1, 0) = -0.0f;
  image(2, 0) = std::numeric_limits<float>::denorm_min();
  image(3, 0) = std::numeric_limits<float>::max();
  image(4, 0) = std::numeric_limits<float>::infinity();
  return image;
}

TEST(Exr, Float32ChannelsRoundTripBitExactly) {
  ScopedTempDir dir;
  const Image<float> depth = RandomFloats(37, 23, 1);
  const Image<float> other = RandomFloats(37, 23, 2);
  Image<uint32_t> ids(37, 23);
  Rng rng(3);
  for (uint32_t& v : ids.pixels()) v = rng.NextU32();
  ids(0, 0) = std::numeric_limits<uint32_t>::max();
  const ExrChannelView channels[] = {
      {"Y", ExrPixelType::kFloat, depth.view(), {}},
      {"other", ExrPixelType::kFloat, other.view(), {}},
      {"triangle_id", ExrPixelType::kUint, {}, ids.view()},
  };
  for (ExrCompression compression :
       {ExrCompression::kNone, ExrCompression::kZip, ExrCompression::kPiz}) {
    WriteExr(dir / "multi.exr", 37, 23, channels, compression);
    const ExrImage read = ReadExr(dir / "multi.exr");
    ASSERT_EQ(read.width, 37);
    ASSERT_EQ(read.height, 23);
    ASSERT_EQ(read.channels.size(), 3u);
    ASSERT_NE(read.Find("Y"), nullptr);
    EXPECT_EQ(read.Find("Y")->type, ExrPixelType::kFloat);
    EXPECT_TRUE(BitIdentical(read.Find("Y")->floats, depth));
    EXPECT_TRUE(BitIdentical(read.Find("other")->floats, other));
    ASSERT_EQ(read.Find("triangle_id")->type, ExrPixelType::kUint);
    EXPECT_TRUE(SameContents<uint32_t>(read.Find("triangle_id")->uints.view(), ids.view()));
  }
}

TEST(Exr, HalfChannelsRoundTripRepresentableValuesExactly) {
  ScopedTempDir dir;
  Image<float> image(16, 8);
  // Values exactly representable in half: small integers and binary fractions.
  for (int i = 0; i < 128; ++i) image.data()[i] = static_cast<float>(i - 64) * 0.125f;
  WriteExr(dir / "half.exr", "Y", image.view(), ExrPixelType::kHalf);
  const ExrImage read = ReadExr(dir / "half.exr");
  ASSERT_EQ(read.channels.size(), 1u);
  EXPECT_EQ(read.channels[0].type, ExrPixelType::kHalf);
  EXPECT_TRUE(BitIdentical(read.channels[0].floats, image));
}

TEST(Exr, WritesFromStridedViews) {
  ScopedTempDir dir;
  const Image<float> big = RandomFloats(20, 10, 4);
  const ImageView<const float> crop = big.view().Crop(3, 2, 7, 5);
  WriteExr(dir / "crop.exr", "Y", crop);
  const Image<float> read = ReadExrFloatChannel(dir / "crop.exr", "Y");
  EXPECT_TRUE(BitIdentical(read, Image<float>::CopyOf(crop)));
}

TEST(Exr, BadFilesAreRefusedNamingTheFile) {
  ScopedTempDir dir;
  const Image<float> image = RandomFloats(64, 64, 5);
  WriteExr(dir / "good.exr", "Y", image.view(), ExrPixelType::kFloat, ExrCompression::kNone);
  const std::string bytes = ReadFileToString(dir / "good.exr");
  WriteFileAtomically(dir / "truncated.exr", std::string_view(bytes).substr(0, bytes.size() / 2));
  WriteFileAtomically(dir / "text.exr", "not an image");
  for (const char* name : {"truncated.exr", "text.exr", "missing.exr"}) {
    try {
      ReadExr(dir / name);
      FAIL() << name << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadExrFloatChannel(dir / "good.exr", "Z"), Error);
}

}  // namespace
}  // namespace posebench::core
