// Fuzz target: OpenEXR files through core::ReadExr (core/exr.h), every channel decoded. Seeds are
// small multi-channel images written by core::EncodeExr in every pixel type and compression
// (docs/fuzzing.md).
#include <cstdint>
#include <string>
#include <vector>

#include "core/exr.h"
#include "core/image.h"
#include "core/internal/fuzz_target.h"

namespace core = posebench::core;

POSEBENCH_FUZZ_TARGET(exr_fuzz, data) {
  const auto path = core::internal::WriteFuzzFile("image.exr", data);
  core::internal::ExpectSuccessOrBadInput([&] { core::ReadExr(path); });
}

POSEBENCH_FUZZ_SEEDS(exr_fuzz) {
  core::Image<float> depth(5, 3), other(5, 3);
  core::Image<uint32_t> ids(5, 3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      depth(x, y) = 0.5f + 0.25f * static_cast<float>(x + 5 * y);
      other(x, y) = x == y ? 0.0f : -1.0f;
      ids(x, y) = static_cast<uint32_t>(x * 7 + y);
    }
  }
  const core::ExrChannelView channels[] = {
      {"Y", core::ExrPixelType::kFloat, depth.view(), {}},
      {"other", core::ExrPixelType::kHalf, other.view(), {}},
      {"triangle_id", core::ExrPixelType::kUint, {}, ids.view()},
  };
  std::vector<std::string> seeds;
  for (core::ExrCompression compression :
       {core::ExrCompression::kNone, core::ExrCompression::kZip, core::ExrCompression::kPiz,
        core::ExrCompression::kZipFast, core::ExrCompression::kRle}) {
    seeds.push_back(core::EncodeExr(5, 3, channels, compression));
    seeds.push_back(core::EncodeExr(5, 3, std::span(channels, 1), compression));
  }
  return seeds;
}
