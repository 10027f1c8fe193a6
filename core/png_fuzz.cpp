// Fuzz target: PNG files through core::ReadPng (core/png.h), any bit depth, colour type and
// interlacing. Seeds are small 8- and 16-bit images of 1 to 4 channels written by core::EncodePng
// (docs/fuzzing.md).
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/internal/fuzz_target.h"
#include "core/png.h"

namespace core = posebench::core;

POSEBENCH_FUZZ_TARGET(png_fuzz, data) {
  const auto path = core::internal::WriteFuzzFile("image.png", data);
  core::internal::ExpectSuccessOrBadInput([&] { core::ReadPng(path); });
}

POSEBENCH_FUZZ_SEEDS(png_fuzz) {
  std::vector<std::string> seeds;
  for (int channels = 1; channels <= 4; ++channels) {
    core::Image<uint8_t> u8(6, 4, channels);
    core::Image<uint16_t> u16(6, 4, channels);
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 6; ++x) {
        for (int c = 0; c < channels; ++c) {
          u8(x, y, c) = static_cast<uint8_t>(40 * x + 9 * y + c);
          u16(x, y, c) = static_cast<uint16_t>(9000 * x + 77 * y + c);
        }
      }
    }
    seeds.push_back(core::EncodePng(u8.view()));
    seeds.push_back(core::EncodePng(u16.view(), {.compression_level = 0, .row_filters = false}));
  }
  return seeds;
}
