#include "core/image.h"

#include <gtest/gtest.h>

namespace posebench::core {
namespace {

TEST(Image, StoresRowMajorInterleavedPixels) {
  Image<float> image(4, 3, 2);
  image(1, 2, 1) = 7.0f;
  EXPECT_EQ(image.data()[(2 * 4 + 1) * 2 + 1], 7.0f);
  EXPECT_EQ(image.size(), 24u);
}

TEST(Image, CropViewSharesPixelsWithItsImage) {
  Image<uint16_t> image(5, 4, 1, 0);
  ImageView<uint16_t> crop = image.view().Crop(1, 2, 3, 2);
  crop(0, 0) = 11;
  crop(2, 1) = 22;
  EXPECT_EQ(image(1, 2), 11);
  EXPECT_EQ(image(3, 3), 22);
  EXPECT_FALSE(crop.IsContiguous());
  EXPECT_EQ(crop.row_stride(), 5);
}

TEST(Image, CloneIsDeepAndMoveLeavesSourceEmpty) {
  Image<int32_t> image(2, 2, 1, 5);
  Image<int32_t> copy = image.Clone();
  copy(0, 0) = 9;
  EXPECT_EQ(image(0, 0), 5);
  Image<int32_t> moved = std::move(image);
  EXPECT_TRUE(image.empty());  // NOLINT(bugprone-use-after-move): moved-from state is specified.
  EXPECT_EQ(moved(1, 1), 5);
}

TEST(Image, CopyOfStridedViewIsContiguous) {
  Image<uint8_t> image(4, 4, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) image(x, y, c) = static_cast<uint8_t>(16 * y + 4 * x + c);
  const Image<uint8_t> crop = Image<uint8_t>::CopyOf(image.view().Crop(1, 1, 2, 2));
  EXPECT_EQ(crop.width(), 2);
  EXPECT_EQ(crop(1, 1, 2), image(2, 2, 2));
  EXPECT_TRUE(SameContents<uint8_t>(crop.view(), image.view().Crop(1, 1, 2, 2)));
}

}  // namespace
}  // namespace posebench::core
