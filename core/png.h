// PNG images, 8 or 16 bits per channel, 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGBA) channels.
// Values round-trip bit-exactly; no gamma or colour conversion is applied. Writes are atomic.
#pragma once

#include <cstdint>
#include <filesystem>
#include <variant>

#include "core/image.h"

namespace posebench::core {

struct PngWriteOptions {
  // zlib level 0 (none) .. 9 (smallest). Datasets favour speed; 3 is close to 6 in size here.
  int compression_level = 3;
  // Adaptive per-row filters (libpng's default). Off writes every row unfiltered: several times
  // faster for masks and label images, whose runs of equal values compress well without them.
  bool row_filters = true;
  // With row_filters on: the Sub filter on every row instead of libpng's per-row choice. For
  // smooth 16-bit depth it is as small (here 30 KB vs 33 KB at 320x240) at half the cost.
  bool sub_filter_only = false;
  // zlib's run-length strategy (Z_RLE) instead of its default: for masks and label images it is
  // both faster and smaller (a 320x240 part image: 1.6 KB vs 1.9 KB unfiltered).
  bool run_length = false;
  // Compress with libdeflate (one whole-buffer deflate at compression_level 1..9, written as one
  // IDAT chunk) instead of libpng and zlib: on object_rgbd's 640x480 RGB and depth about 2.5x
  // faster at level 1 and 10% smaller (measured, docs/datasets.md), but other bytes than zlib's.
  // Takes row_filters off (no filter) or sub_filter_only (Sub on every row); not run_length.
  bool libdeflate = false;
  // posebench's own run-length deflate for 8-bit images of few long runs (masks, labels): every
  // run of equal bytes of the unfiltered rows becomes one literal and copies of the byte before
  // (distance 1), in one block of deflate's fixed Huffman codes (RFC 1951 section 3.2.6), one
  // IDAT chunk. On object_rgbd's 640x480 masks ~5x faster than zlib's Z_RLE and ~2 KB larger per
  // file (docs/datasets.md). Ignores compression_level and the filter options; any pixels are
  // valid (a run of one byte is a literal), but noise compresses to ~9 bits per byte.
  bool fixed_huffman_runs = false;
};

void WritePng(const std::filesystem::path& path, ImageView<const uint8_t> image,
              const PngWriteOptions& options = {});
void WritePng(const std::filesystem::path& path, ImageView<const uint16_t> image,
              const PngWriteOptions& options = {});

// PNG bytes in memory, for callers that hash or bundle them before writing.
std::string EncodePng(ImageView<const uint8_t> image, const PngWriteOptions& options = {});
std::string EncodePng(ImageView<const uint16_t> image, const PngWriteOptions& options = {});

// Reads any PNG without conversion: bit depths below 8 are expanded to 8, palettes to RGB;
// 8-bit files come back as Image<uint8_t>, 16-bit ones as Image<uint16_t>.
std::variant<Image<uint8_t>, Image<uint16_t>> ReadPng(const std::filesystem::path& path);
// Reads a PNG that must be 8-bit (respectively 16-bit); throws naming the file otherwise.
Image<uint8_t> ReadPng8(const std::filesystem::path& path);
Image<uint16_t> ReadPng16(const std::filesystem::path& path);

}  // namespace posebench::core
