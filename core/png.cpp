#include "core/png.h"

#include <algorithm>
#include <csetjmp>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <libdeflate.h>
#include <png.h>
#include <zlib.h>

#include "core/error.h"
#include "core/file.h"

namespace posebench::core {
namespace {

// libpng reports errors by longjmp. The functions that call setjmp below hold only trivially
// destructible locals and raw pointers to buffers owned by their callers, so jumping out of libpng
// skips no destructor.
struct PngErrorState {
  char message[256] = "unknown libpng error";
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

struct MemoryWriter {
  std::string* bytes;
};

void WriteToMemory(png_structp png, png_bytep data, png_size_t length) {
  auto* writer = static_cast<MemoryWriter*>(png_get_io_ptr(png));
  writer->bytes->append(reinterpret_cast<const char*>(data), length);
}

void FlushMemory(png_structp) {}

int ColorTypeFor(int channels) {
  switch (channels) {
    case 1:
      return PNG_COLOR_TYPE_GRAY;
    case 2:
      return PNG_COLOR_TYPE_GRAY_ALPHA;
    case 3:
      return PNG_COLOR_TYPE_RGB;
    case 4:
      return PNG_COLOR_TYPE_RGB_ALPHA;
    default:
      return -1;
  }
}

// Returns false and fills state->message on failure. rows[y] points at row y of the image.
bool EncodeRows(png_bytep const* rows, int width, int height, int channels, int bit_depth,
                const PngWriteOptions& options, std::string* out, PngErrorState* state) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  MemoryWriter writer{out};
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &writer, WriteToMemory, FlushMemory);
  png_set_compression_level(png, options.compression_level);
  if (!options.row_filters) {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  } else if (options.sub_filter_only) {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  }
  if (options.run_length) png_set_compression_strategy(png, Z_RLE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, ColorTypeFor(channels), PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian.
  png_write_image(png, const_cast<png_bytepp>(rows));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// One libdeflate compressor per thread and level, kept for the thread's lifetime (allocating one
// per image costs more than compressing a mask).
libdeflate_compressor* ThreadCompressor(int level) {
  struct Compressors {
    std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> by_level[10] = {
        {nullptr, libdeflate_free_compressor}, {nullptr, libdeflate_free_compressor},
        {nullptr, libdeflate_free_compressor}, {nullptr, libdeflate_free_compressor},
        {nullptr, libdeflate_free_compressor}, {nullptr, libdeflate_free_compressor},
        {nullptr, libdeflate_free_compressor}, {nullptr, libdeflate_free_compressor},
        {nullptr, libdeflate_free_compressor}, {nullptr, libdeflate_free_compressor}};
  };
  thread_local Compressors compressors;
  auto& slot = compressors.by_level[level];
  if (slot == nullptr) slot.reset(libdeflate_alloc_compressor(level));
  if (slot == nullptr) throw Error::Internal(StrCat("libdeflate: no compressor for level ", level));
  return slot.get();
}

void AppendU32BigEndian(std::string& out, uint32_t v) {
  const char bytes[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                         static_cast<char>(v >> 8), static_cast<char>(v)};
  out.append(bytes, 4);
}

// A PNG chunk (PNG spec section 5.3): length, type, data, CRC-32 of type and data.
void AppendChunk(std::string& out, const char type[4], const uint8_t* data, size_t size) {
  AppendU32BigEndian(out, static_cast<uint32_t>(size));
  const size_t type_at = out.size();
  out.append(type, 4);
  out.append(reinterpret_cast<const char*>(data), size);
  const uint32_t crc =
      libdeflate_crc32(0, reinterpret_cast<const uint8_t*>(out.data()) + type_at, 4 + size);
  AppendU32BigEndian(out, crc);
}

// The PNG byte stream around a zlib stream of the filtered rows: signature, IHDR, IDAT chunks,
// IEND.
std::string PngFromZlibStream(int width, int height, int channels, int bit_depth,
                              const uint8_t* zlib_stream, size_t zlib_bytes) {
  std::string png;
  constexpr size_t kMaxIdatBytes = size_t{1} << 30;  // Chunks hold at most 2^31 - 1 bytes.
  png.reserve(zlib_bytes + 64 + 12 * (zlib_bytes / kMaxIdatBytes));
  png.append("\x89PNG\r\n\x1a\n", 8);
  uint8_t header[13];
  for (int i = 0; i < 4; ++i) {
    header[i] = static_cast<uint8_t>(static_cast<uint32_t>(width) >> (24 - 8 * i));
    header[4 + i] = static_cast<uint8_t>(static_cast<uint32_t>(height) >> (24 - 8 * i));
  }
  header[8] = static_cast<uint8_t>(bit_depth);
  header[9] = static_cast<uint8_t>(ColorTypeFor(channels));
  header[10] = header[11] = header[12] = 0;  // Deflate, adaptive filtering, no interlace.
  AppendChunk(png, "IHDR", header, sizeof(header));
  for (size_t at = 0; at < zlib_bytes; at += kMaxIdatBytes)
    AppendChunk(png, "IDAT", zlib_stream + at, std::min(kMaxIdatBytes, zlib_bytes - at));
  AppendChunk(png, "IEND", nullptr, 0);
  return png;
}

// The PNG byte stream written directly: signature, IHDR, the filtered rows (filter None or Sub,
// PNG spec section 9.2; 16-bit samples big-endian) deflated by libdeflate into a zlib stream in
// IDAT chunks, IEND.
template <typename T>
std::string EncodeWithLibdeflate(ImageView<const T> image, const PngWriteOptions& options) {
  if (options.run_length || (options.row_filters && !options.sub_filter_only)) {
    throw Error::Internal(
        "EncodePng: libdeflate takes no row filters or the Sub filter, without run_length");
  }
  if (options.compression_level < 1) {
    throw Error::Internal("EncodePng: libdeflate needs compression_level 1..9");
  }
  const bool sub = options.row_filters;
  const int width = image.width(), height = image.height(), channels = image.channels();
  const size_t row_bytes = static_cast<size_t>(width) * channels * sizeof(T);
  const size_t filtered_bytes = (row_bytes + 1) * static_cast<size_t>(height);
  thread_local std::vector<uint8_t> filtered;
  filtered.resize(filtered_bytes);
  for (int y = 0; y < height; ++y) {
    uint8_t* out = filtered.data() + static_cast<size_t>(y) * (row_bytes + 1);
    const T* in = image.Row(y);
    *out++ = sub ? 1 : 0;
    const int samples = width * channels;
    if constexpr (sizeof(T) == 1) {
      if (!sub) {
        std::memcpy(out, in, row_bytes);
      } else {
        for (int i = 0; i < channels; ++i) out[i] = in[i];
        for (int i = channels; i < samples; ++i)
          out[i] = static_cast<uint8_t>(in[i] - in[i - channels]);
      }
    } else {
      // Sub on the big-endian byte stream: each byte minus the byte one pixel to its left.
      for (int i = 0; i < samples; ++i) {
        const unsigned cur = in[i], left = (sub && i >= channels) ? in[i - channels] : 0u;
        out[2 * i] = static_cast<uint8_t>((cur >> 8) - (left >> 8));
        out[2 * i + 1] = static_cast<uint8_t>((cur & 0xFFu) - (left & 0xFFu));
      }
    }
  }
  libdeflate_compressor* compressor = ThreadCompressor(options.compression_level);
  thread_local std::vector<uint8_t> compressed;
  compressed.resize(libdeflate_zlib_compress_bound(compressor, filtered_bytes));
  const size_t compressed_bytes = libdeflate_zlib_compress(
      compressor, filtered.data(), filtered_bytes, compressed.data(), compressed.size());
  if (compressed_bytes == 0) throw Error::Internal("EncodePng: libdeflate failed");

  return PngFromZlibStream(width, height, channels, static_cast<int>(8 * sizeof(T)),
                           compressed.data(), compressed_bytes);
}

// Deflate's bits, least significant first (RFC 1951 section 3.1.1); Huffman codes are given
// here already bit-reversed.
class BitWriter {
 public:
  explicit BitWriter(std::string& out) : out_(out) {}
  void Put(uint64_t bits, int count) {  // count + 7 <= 64
    acc_ |= bits << filled_;
    filled_ += count;
    while (filled_ >= 8) {
      out_.push_back(static_cast<char>(acc_ & 0xFFu));
      acc_ >>= 8;
      filled_ -= 8;
    }
  }
  void Finish() {
    if (filled_ > 0) out_.push_back(static_cast<char>(acc_ & 0xFFu));
    acc_ = 0, filled_ = 0;
  }

 private:
  std::string& out_;
  uint64_t acc_ = 0;
  int filled_ = 0;
};

uint32_t ReverseBits(uint32_t code, int length) {
  uint32_t reversed = 0;
  for (int i = 0; i < length; ++i) reversed |= ((code >> i) & 1u) << (length - 1 - i);
  return reversed;
}

struct DeflateCode {
  uint32_t bits = 0;  // In stream order.
  int length = 0;
};

// The fixed Huffman codes of RFC 1951 section 3.2.6: literals (0..255), and for every match
// length 3..258 its length symbol with the extra bits followed by distance code 0 (distance 1,
// five bits, no extra bits).
struct FixedHuffmanTables {
  DeflateCode literal[256];
  DeflateCode match[259];
  FixedHuffmanTables() {
    for (uint32_t b = 0; b < 256; ++b) {
      literal[b] = b < 144 ? DeflateCode{ReverseBits(0x30u + b, 8), 8}
                           : DeflateCode{ReverseBits(0x190u + b - 144u, 9), 9};
    }
    static constexpr int kBase[29] = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                      15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
    static constexpr int kExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                       2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    for (int length = 3; length <= 258; ++length) {
      int i = 28;
      while (kBase[i] > length) --i;
      const uint32_t symbol = 257u + static_cast<uint32_t>(i);
      const DeflateCode code = symbol <= 279
                                   ? DeflateCode{ReverseBits(symbol - 256u, 7), 7}
                                   : DeflateCode{ReverseBits(0xC0u + symbol - 280u, 8), 8};
      const auto extra = static_cast<uint32_t>(length - kBase[i]);
      match[length] = {code.bits | extra << code.length, code.length + kExtra[i] + 5};
    }
  }
};

// The zlib stream (RFC 1950: header, deflate, Adler-32) of `data` as one fixed-Huffman block of
// literals and distance-1 copies, one per run of equal bytes.
std::string DeflateRuns(const uint8_t* data, size_t size) {
  static const FixedHuffmanTables tables;
  std::string out = "\x78\x01";  // Deflate, 32 KiB window, no dictionary; (0x7801 % 31 == 0).
  BitWriter bits(out);
  bits.Put(0b011, 3);  // BFINAL = 1, BTYPE = 01 (fixed Huffman codes).
  for (size_t i = 0; i < size;) {
    const uint8_t b = data[i];
    size_t end = i + 1;
    const uint64_t pattern = 0x0101010101010101ull * b;
    for (uint64_t word = 0; end + 8 <= size; end += 8) {
      std::memcpy(&word, data + end, 8);
      if (word != pattern) break;
    }
    while (end < size && data[end] == b) ++end;
    bits.Put(tables.literal[b].bits, tables.literal[b].length);
    size_t copies = end - i - 1;
    for (; copies >= 258; copies -= 258) bits.Put(tables.match[258].bits, tables.match[258].length);
    if (copies >= 3) {
      bits.Put(tables.match[copies].bits, tables.match[copies].length);
    } else {
      for (; copies > 0; --copies) bits.Put(tables.literal[b].bits, tables.literal[b].length);
    }
    i = end;
  }
  bits.Put(0, 7);  // End of block, symbol 256.
  bits.Finish();
  AppendU32BigEndian(out, libdeflate_adler32(1, data, size));
  return out;
}

std::string EncodeRuns(ImageView<const uint8_t> image) {
  const int width = image.width(), height = image.height(), channels = image.channels();
  const size_t row_bytes = static_cast<size_t>(width) * channels;
  thread_local std::vector<uint8_t> filtered;
  filtered.resize((row_bytes + 1) * static_cast<size_t>(height));
  for (int y = 0; y < height; ++y) {
    uint8_t* out = filtered.data() + static_cast<size_t>(y) * (row_bytes + 1);
    *out = 0;  // Filter type None.
    std::memcpy(out + 1, image.Row(y), row_bytes);
  }
  const std::string stream = DeflateRuns(filtered.data(), filtered.size());
  return PngFromZlibStream(width, height, channels, 8,
                           reinterpret_cast<const uint8_t*>(stream.data()), stream.size());
}

template <typename T>
std::string Encode(ImageView<const T> image, const PngWriteOptions& options) {
  static_assert(std::is_same_v<T, uint8_t> || std::is_same_v<T, uint16_t>);
  if (image.empty()) throw Error::Internal("EncodePng: empty image");
  if (ColorTypeFor(image.channels()) < 0) {
    throw Error::Internal(StrCat("EncodePng: ", image.channels(), " channels; PNG holds 1 to 4"));
  }
  if (options.compression_level < 0 || options.compression_level > 9) {
    throw Error::Internal("EncodePng: compression_level must be 0..9");
  }
  if (options.fixed_huffman_runs) {
    if constexpr (sizeof(T) == 1) {
      return EncodeRuns(image);
    } else {
      throw Error::Internal("EncodePng: fixed_huffman_runs takes 8-bit images");
    }
  }
  if (options.libdeflate) return EncodeWithLibdeflate(image, options);
  std::vector<png_bytep> rows(static_cast<size_t>(image.height()));
  for (int y = 0; y < image.height(); ++y) {
    rows[static_cast<size_t>(y)] = reinterpret_cast<png_bytep>(const_cast<T*>(image.Row(y)));
  }
  std::string bytes;
  bytes.reserve(static_cast<size_t>(image.width()) * image.height() * image.channels() * sizeof(T) /
                    2 +
                1024);
  PngErrorState state;
  if (!EncodeRows(rows.data(), image.width(), image.height(), image.channels(),
                  static_cast<int>(8 * sizeof(T)), options, &bytes, &state)) {
    throw Error::Internal(StrCat("cannot encode PNG: ", state.message));
  }
  return bytes;
}

struct MemoryReader {
  const unsigned char* data;
  size_t size;
  size_t offset;
};

void ReadFromMemory(png_structp png, png_bytep out, png_size_t length) {
  auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (length > reader->size - reader->offset) png_error(png, "file is truncated");
  std::memcpy(out, reader->data + reader->offset, length);
  reader->offset += length;
}

struct PngHeader {
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int channels = 0;
  int bit_depth = 0;
};

// Two passes over the same bytes: first the header (to allocate), then the pixels into `rows`.
// Returns false and fills state->message on failure.
bool DecodePng(const std::string& bytes, PngHeader* header, std::vector<unsigned char>* pixels,
               std::vector<png_bytep>* rows, PngErrorState* state) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, state, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return false;
  }
  MemoryReader reader{reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), 0};
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &reader, ReadFromMemory);
  png_set_user_limits(png, 1u << 16, 1u << 16);
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (depth == 16) png_set_swap(png);
  png_read_update_info(png, info);
  header->width = png_get_image_width(png, info);
  header->height = png_get_image_height(png, info);
  header->channels = png_get_channels(png, info);
  header->bit_depth = png_get_bit_depth(png, info);
  const size_t row_bytes = png_get_rowbytes(png, info);
  if (header->channels < 1 || header->channels > 4 ||
      (header->bit_depth != 8 && header->bit_depth != 16) ||
      row_bytes != size_t{header->width} * header->channels * (header->bit_depth / 8)) {
    png_error(png, "unsupported PNG layout");
  }
  // Allocation may throw std::bad_alloc: that is out of memory, and we accept terminating there.
  pixels->resize(row_bytes * header->height);
  rows->resize(header->height);
  for (png_uint_32 y = 0; y < header->height; ++y) (*rows)[y] = pixels->data() + y * row_bytes;
  png_read_image(png, rows->data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

std::string EncodePng(ImageView<const uint8_t> image, const PngWriteOptions& options) {
  return Encode(image, options);
}
std::string EncodePng(ImageView<const uint16_t> image, const PngWriteOptions& options) {
  return Encode(image, options);
}

void WritePng(const std::filesystem::path& path, ImageView<const uint8_t> image,
              const PngWriteOptions& options) {
  WriteFileAtomically(path, Encode(image, options));
}
void WritePng(const std::filesystem::path& path, ImageView<const uint16_t> image,
              const PngWriteOptions& options) {
  WriteFileAtomically(path, Encode(image, options));
}

std::variant<Image<uint8_t>, Image<uint16_t>> ReadPng(const std::filesystem::path& path) {
  const std::string bytes = ReadFileToString(path);
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    throw Error::BadInput(path.string(), "not a PNG file");
  }
  PngHeader header;
  std::vector<unsigned char> pixels;
  std::vector<png_bytep> rows;
  PngErrorState state;
  if (!DecodePng(bytes, &header, &pixels, &rows, &state)) {
    throw Error::BadInput(path.string(), StrCat("cannot read PNG: ", state.message));
  }
  const int w = static_cast<int>(header.width);
  const int h = static_cast<int>(header.height);
  if (header.bit_depth == 8) {
    Image<uint8_t> image(w, h, header.channels);
    std::memcpy(image.data(), pixels.data(), pixels.size());
    return image;
  }
  Image<uint16_t> image(w, h, header.channels);
  std::memcpy(image.data(), pixels.data(), pixels.size());
  return image;
}

Image<uint8_t> ReadPng8(const std::filesystem::path& path) {
  auto image = ReadPng(path);
  if (auto* u8 = std::get_if<Image<uint8_t>>(&image)) return std::move(*u8);
  throw Error::BadInput(path.string(), "expected an 8-bit PNG, got 16-bit");
}

Image<uint16_t> ReadPng16(const std::filesystem::path& path) {
  auto image = ReadPng(path);
  if (auto* u16 = std::get_if<Image<uint16_t>>(&image)) return std::move(*u16);
  throw Error::BadInput(path.string(), "expected a 16-bit PNG, got 8-bit");
}

}  // namespace posebench::core
