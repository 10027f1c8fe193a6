// Deterministic sampling of foreground pixels, as forest training uses it (Shotton et al. draw
// 2,000 pixels per image): the pixels chosen for a frame depend only on (seed, frame) and the
// mask, never on threads or on which other frames are read.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"

namespace posebench::scenes {

struct PixelCoord {
  int x = 0;
  int y = 0;
  bool operator==(const PixelCoord&) const = default;
};

// Up to `count` distinct pixels where mask(x, y) != 0 (all of them when there are fewer), drawn
// uniformly without replacement with Rng::ForItem(seed, kPixelSampler, frame), in raster order.
std::vector<PixelCoord> SampleForegroundPixels(core::ImageView<const uint8_t> mask, int count,
                                               uint64_t seed, int64_t frame);

}  // namespace posebench::scenes
