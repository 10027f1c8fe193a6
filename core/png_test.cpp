#include "core/png.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/rng.h"
#include "core/temp_dir.h"

namespace posebench::core {
namespace {

template <typename T>
Image<T> RandomImage(int width, int height, int channels, uint64_t seed) {
  Image<T> image(width, height, channels);
  Rng rng(seed);
  for (T& v : image.pixels()) v = static_cast<T>(rng.NextU32());
  return image;
}

TEST(Png, EightBitImagesRoundTripBitExactlyForEveryChannelCount) {
  ScopedTempDir dir;
  for (int channels = 1; channels <= 4; ++channels) {
    const Image<uint8_t> image =
        RandomImage<uint8_t>(33, 17, channels, static_cast<uint64_t>(channels));
    WritePng(dir / "u8.png", image.view());
    const Image<uint8_t> read = ReadPng8(dir / "u8.png");
    EXPECT_EQ(read.channels(), channels);
    EXPECT_TRUE(SameContents<uint8_t>(read.view(), image.view())) << channels << " channels";
  }
}

TEST(Png, SixteenBitImagesRoundTripBitExactly) {
  ScopedTempDir dir;
  for (int channels : {1, 3}) {
    Image<uint16_t> image = RandomImage<uint16_t>(40, 30, channels, 7);
    image(0, 0) = 0;
    image(1, 0) = 65535;
    image(2, 0) = 0x0102;  // Catches a byte-order mistake.
    for (int level : {0, 3, 9}) {
      WritePng(dir / "u16.png", image.view(), {level});
      const Image<uint16_t> read = ReadPng16(dir / "u16.png");
      EXPECT_TRUE(SameContents<uint16_t>(read.view(), image.view()))
          << channels << " channels, level " << level;
    }
  }
}

TEST(Png, EveryFilterAndStrategyChoiceRoundTripsBitExactly) {
  ScopedTempDir dir;
  // A label-like image (long runs) and a noisy one, 8 and 16 bits.
  Image<uint8_t> labels(64, 48, 1, 0);
  for (int y = 10; y < 40; ++y) {
    for (int x = 5 + y / 4; x < 50; ++x) labels(x, y) = static_cast<uint8_t>(1 + x / 9);
  }
  const Image<uint16_t> noisy = RandomImage<uint16_t>(64, 48, 3, 11);
  const PngWriteOptions choices[] = {
      {.compression_level = 1},
      {.compression_level = 1, .row_filters = false},
      {.compression_level = 1, .sub_filter_only = true},
      {.compression_level = 1, .row_filters = false, .run_length = true},
      {.compression_level = 6, .sub_filter_only = true, .run_length = true},
  };
  for (size_t i = 0; i < std::size(choices); ++i) {
    WritePng(dir / "labels.png", labels.view(), choices[i]);
    EXPECT_TRUE(SameContents<uint8_t>(ReadPng8(dir / "labels.png").view(), labels.view())) << i;
    WritePng(dir / "noisy.png", noisy.view(), choices[i]);
    EXPECT_TRUE(SameContents<uint16_t>(ReadPng16(dir / "noisy.png").view(), noisy.view())) << i;
  }
  // The choices reach zlib: run-length coding changes the bytes of a label image.
  EXPECT_NE(EncodePng(labels.view(), choices[1]), EncodePng(labels.view(), choices[3]));
  EXPECT_NE(EncodePng(noisy.view(), choices[0]), EncodePng(noisy.view(), choices[2]));
}

TEST(Png, LibdeflateFilesRoundTripBitExactlyAndAreDeterministic) {
  ScopedTempDir dir;
  const PngWriteOptions choices[] = {
      {.compression_level = 1, .sub_filter_only = true, .libdeflate = true},
      {.compression_level = 1, .row_filters = false, .libdeflate = true},
      {.compression_level = 9, .sub_filter_only = true, .libdeflate = true},
  };
  for (int channels = 1; channels <= 4; ++channels) {
    const Image<uint8_t> u8 = RandomImage<uint8_t>(37, 23, channels, 20 + channels);
    const Image<uint16_t> u16 = RandomImage<uint16_t>(37, 23, channels, 30 + channels);
    for (size_t i = 0; i < std::size(choices); ++i) {
      WritePng(dir / "u8.png", u8.view(), choices[i]);
      EXPECT_TRUE(SameContents<uint8_t>(ReadPng8(dir / "u8.png").view(), u8.view()))
          << channels << " channels, choice " << i;
      WritePng(dir / "u16.png", u16.view(), choices[i]);
      EXPECT_TRUE(SameContents<uint16_t>(ReadPng16(dir / "u16.png").view(), u16.view()))
          << channels << " channels, choice " << i;
      EXPECT_EQ(EncodePng(u16.view(), choices[i]), ReadFileToString(dir / "u16.png"));
    }
    // A strided crop (rows not contiguous) encodes its own pixels only.
    const ImageView<const uint8_t> crop = u8.view().Crop(3, 2, 20, 11);
    WritePng(dir / "crop.png", crop, choices[0]);
    EXPECT_TRUE(SameContents<uint8_t>(ReadPng8(dir / "crop.png").view(), crop));
  }
  // The filter choice reaches the encoder, and libdeflate writes other bytes than zlib.
  const Image<uint16_t> noisy = RandomImage<uint16_t>(64, 48, 1, 7);
  EXPECT_NE(EncodePng(noisy.view(), choices[0]), EncodePng(noisy.view(), choices[1]));
  EXPECT_NE(EncodePng(noisy.view(), choices[0]),
            EncodePng(noisy.view(), {.compression_level = 1, .sub_filter_only = true}));
  // What it cannot do is refused.
  EXPECT_THROW(EncodePng(noisy.view(), {.compression_level = 1, .libdeflate = true}), Error);
  EXPECT_THROW(
      EncodePng(noisy.view(), {.compression_level = 0, .row_filters = false, .libdeflate = true}),
      Error);
  EXPECT_THROW(
      EncodePng(
          noisy.view(),
          {.compression_level = 1, .row_filters = false, .run_length = true, .libdeflate = true}),
      Error);
}

TEST(Png, FixedHuffmanRunsRoundTripEveryRunLengthAndAnyPixels) {
  ScopedTempDir dir;
  const PngWriteOptions runs{.row_filters = false, .fixed_huffman_runs = true};
  // Runs of every length 1..600 (each length code, its extra bits, and the split into copies of
  // 258 with 0, 1, 2 or more left over), crossing rows; a mask-like image; noise; 1 to 4 channels.
  Image<uint8_t> lengths(601, 300, 1, 0);  // 1 + 2 + ... + 600 pixels.
  size_t at = 0;
  for (int length = 1; length <= 600 && at < lengths.size(); ++length) {
    for (int i = 0; i < length && at < lengths.size(); ++i)
      lengths.data()[at++] = static_cast<uint8_t>(length % 2 == 0 ? 255 : length % 200);
  }
  Image<uint8_t> mask(640, 48, 1, 0);
  for (int y = 10; y < 30; ++y)
    for (int x = 100 + y; x < 400 - y; ++x) mask(x, y) = 255;
  for (const Image<uint8_t>* image : {&lengths, &mask}) {
    WritePng(dir / "runs.png", image->view(), runs);
    EXPECT_TRUE(SameContents<uint8_t>(ReadPng8(dir / "runs.png").view(), image->view()));
  }
  for (int channels = 1; channels <= 4; ++channels) {
    const Image<uint8_t> noise = RandomImage<uint8_t>(31, 9, channels, 40 + channels);
    WritePng(dir / "noise.png", noise.view(), runs);
    EXPECT_TRUE(SameContents<uint8_t>(ReadPng8(dir / "noise.png").view(), noise.view()))
        << channels << " channels";
    const ImageView<const uint8_t> crop = noise.view().Crop(3, 2, 20, 5);
    WritePng(dir / "crop.png", crop, runs);
    EXPECT_TRUE(SameContents<uint8_t>(ReadPng8(dir / "crop.png").view(), crop));
  }
  // An all-zero 640x480 mask: 1,193 copies of 258 bytes at 13 bits each, ~2 KB.
  const Image<uint8_t> empty(640, 480, 1, 0);
  const std::string bytes = EncodePng(empty.view(), runs);
  EXPECT_LT(bytes.size(), 2100u);
  WriteFileAtomically(dir / "empty.png", bytes);
  EXPECT_TRUE(SameContents<uint8_t>(ReadPng8(dir / "empty.png").view(), empty.view()));
  EXPECT_THROW(EncodePng(Image<uint16_t>(4, 4, 1, 0).view(), runs), Error);  // 8-bit only.
}

TEST(Png, EncodesStridedViews) {
  const Image<uint8_t> image = RandomImage<uint8_t>(10, 10, 3, 9);
  ScopedTempDir dir;
  WritePng(dir / "crop.png", image.view().Crop(2, 3, 5, 4));
  const Image<uint8_t> read = ReadPng8(dir / "crop.png");
  EXPECT_TRUE(SameContents<uint8_t>(read.view(), image.view().Crop(2, 3, 5, 4)));
}

TEST(Png, BadFilesAreRefusedNamingTheFile) {
  ScopedTempDir dir;
  const Image<uint16_t> image = RandomImage<uint16_t>(64, 64, 1, 11);
  WritePng(dir / "good.png", image.view(), {0});
  const std::string bytes = ReadFileToString(dir / "good.png");
  WriteFileAtomically(dir / "truncated.png", std::string_view(bytes).substr(0, bytes.size() / 2));
  WriteFileAtomically(dir / "text.png", "definitely not a png file");
  std::string corrupt = bytes;
  corrupt[bytes.size() / 2] ^= 0x5a;  // Breaks the zlib stream or its CRC.
  WriteFileAtomically(dir / "corrupt.png", corrupt);
  for (const char* name : {"truncated.png", "text.png", "corrupt.png", "missing.png"}) {
    try {
      ReadPng(dir / name);
      FAIL() << name << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadPng8(dir / "good.png"), Error);  // 16-bit, not 8-bit.
}

}  // namespace
}  // namespace posebench::core
