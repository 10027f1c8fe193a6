// OpenEXR images with several named channels in one file, stored as float32, half or uint32.
// Reading returns every channel with its stored type; half channels come back as float.
// Writes are atomic (core/file.h). OpenEXR keeps channels sorted by name within a file.
//
// For depth maps read by other tools, name a single channel "Y": OpenCV's imread returns a lone
// "Y" channel as a float image but silently returns zeros for a lone "Z".
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/image.h"

namespace posebench::core {

enum class ExrPixelType { kHalf, kFloat, kUint };

// kZip is OpenEXR's ZIP (16 scanlines, zlib at OpenEXR's default level); kZipFast the same at zlib
// level 1 (readers see plain ZIP); kRle run-length, fastest, good on flat regions.
enum class ExrCompression { kNone, kZip, kPiz, kZipFast, kRle };

// One channel to write: float data (for kHalf and kFloat) or uint32 data (for kUint).
struct ExrChannelView {
  std::string name;
  ExrPixelType type = ExrPixelType::kFloat;
  ImageView<const float> floats;    // One channel; used for kHalf and kFloat.
  ImageView<const uint32_t> uints;  // One channel; used for kUint.
};

struct ExrChannel {
  std::string name;
  ExrPixelType type = ExrPixelType::kFloat;  // As stored in the file.
  Image<float> floats;                       // kHalf and kFloat channels.
  Image<uint32_t> uints;                     // kUint channels.
};

struct ExrImage {
  int width = 0;
  int height = 0;
  std::vector<ExrChannel> channels;  // In file order (sorted by name).

  // nullptr if there is no channel of that name.
  const ExrChannel* Find(std::string_view name) const;
};

// Writes the channels (all of size width x height, names unique and non-empty) to `path`.
void WriteExr(const std::filesystem::path& path, int width, int height,
              std::span<const ExrChannelView> channels,
              ExrCompression compression = ExrCompression::kZip);
// The bytes of the EXR file WriteExr would write (for callers that hash or bundle them before
// writing); errors name `where`.
std::string EncodeExr(int width, int height, std::span<const ExrChannelView> channels,
                      ExrCompression compression = ExrCompression::kZip,
                      std::string_view where = "EXR");
// Writes one float32 (or half) channel.
void WriteExr(const std::filesystem::path& path, const std::string& channel_name,
              ImageView<const float> image, ExrPixelType type = ExrPixelType::kFloat,
              ExrCompression compression = ExrCompression::kZip);

// Reads every channel. Throws a bad-input Error naming the file if it is missing, not an EXR file,
// truncated, wider or taller than 65,536 pixels, or holding more than max_pixels samples over all
// its channels together (width x height x channels), checked from the header before OpenEXR
// allocates anything.
ExrImage ReadExr(const std::filesystem::path& path, int64_t max_pixels = int64_t{1} << 28);
// Reads one float or half channel; throws naming the file and channel if it is absent or uint.
Image<float> ReadExrFloatChannel(const std::filesystem::path& path, std::string_view channel_name);

}  // namespace posebench::core
