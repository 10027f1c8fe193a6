#include "scenes/pixel_sampling.h"

#include <algorithm>

#include "core/error.h"
#include "core/rng.h"

namespace posebench::scenes {

std::vector<PixelCoord> SampleForegroundPixels(core::ImageView<const uint8_t> mask, int count,
                                               uint64_t seed, int64_t frame) {
  POSEBENCH_CHECK(mask.channels() == 1 && count >= 0);
  std::vector<int64_t> foreground;
  for (int y = 0; y < mask.height(); ++y) {
    const uint8_t* row = mask.Row(y);
    for (int x = 0; x < mask.width(); ++x) {
      if (row[x] != 0) foreground.push_back(int64_t{y} * mask.width() + x);
    }
  }
  const auto n = static_cast<int64_t>(foreground.size());
  if (count < n) {
    // Partial Fisher-Yates: the first `count` entries become a uniform sample without replacement.
    core::Rng rng =
        core::Rng::ForItem(seed, core::RngStream::kPixelSampler, static_cast<uint64_t>(frame));
    for (int64_t i = 0; i < count; ++i) {
      const int64_t j = rng.UniformInt(i, n - 1);
      std::swap(foreground[static_cast<size_t>(i)], foreground[static_cast<size_t>(j)]);
    }
    foreground.resize(static_cast<size_t>(count));
    std::sort(foreground.begin(), foreground.end());
  }
  std::vector<PixelCoord> pixels;
  pixels.reserve(foreground.size());
  for (const int64_t index : foreground) {
    pixels.push_back(
        {static_cast<int>(index % mask.width()), static_cast<int>(index / mask.width())});
  }
  return pixels;
}

}  // namespace posebench::scenes
