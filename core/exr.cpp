#include "core/exr.h"

#include <algorithm>
#include <exception>
#include <list>
#include <set>

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <openexr.h>

#include "core/error.h"
#include "core/file.h"
#include "core/internal/one_line.h"

namespace posebench::core {
namespace {

Imf::PixelType ToImf(ExrPixelType type) {
  switch (type) {
    case ExrPixelType::kHalf:
      return Imf::HALF;
    case ExrPixelType::kFloat:
      return Imf::FLOAT;
    case ExrPixelType::kUint:
      return Imf::UINT;
  }
  return Imf::FLOAT;
}

Imf::Compression ToImf(ExrCompression compression) {
  switch (compression) {
    case ExrCompression::kNone:
      return Imf::NO_COMPRESSION;
    case ExrCompression::kZip:
      return Imf::ZIP_COMPRESSION;
    case ExrCompression::kPiz:
      return Imf::PIZ_COMPRESSION;
    case ExrCompression::kZipFast:
      return Imf::ZIP_COMPRESSION;
    case ExrCompression::kRle:
      return Imf::RLE_COMPRESSION;
  }
  return Imf::ZIP_COMPRESSION;
}

// An in-memory Imf::OStream, so that EXR bytes can be hashed and bundled before writing.
class MemoryOStream final : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    const size_t end = position_ + static_cast<size_t>(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::copy(c, c + n, bytes_.begin() + static_cast<std::ptrdiff_t>(position_));
    position_ = end;
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t pos) override { position_ = static_cast<size_t>(pos); }
  std::string TakeBytes() && { return std::move(bytes_); }

 private:
  std::string bytes_;
  size_t position_ = 0;
};

}  // namespace

const ExrChannel* ExrImage::Find(std::string_view name) const {
  for (const auto& channel : channels) {
    if (channel.name == name) return &channel;
  }
  return nullptr;
}

std::string EncodeExr(int width, int height, std::span<const ExrChannelView> channels,
                      ExrCompression compression, std::string_view where) {
  const std::string path_string(where);
  if (width <= 0 || height <= 0)
    throw Error::Internal(StrCat(path_string, ": EXR size must be positive"));
  if (channels.empty())
    throw Error::Internal(StrCat(path_string, ": EXR needs at least one channel"));
  std::set<std::string> names;
  for (const auto& channel : channels) {
    const bool is_uint = channel.type == ExrPixelType::kUint;
    const int w = is_uint ? channel.uints.width() : channel.floats.width();
    const int h = is_uint ? channel.uints.height() : channel.floats.height();
    const int c = is_uint ? channel.uints.channels() : channel.floats.channels();
    if (channel.name.empty() || !names.insert(channel.name).second) {
      throw Error::Internal(
          StrCat(path_string, ": EXR channel names must be unique and non-empty"));
    }
    if (w != width || h != height || c != 1) {
      throw Error::Internal(StrCat(path_string, ": EXR channel '", channel.name, "' is ", w, "x", h,
                                   "x", c, ", expected ", width, "x", height, "x1"));
    }
  }

  MemoryOStream stream;
  try {
    Imf::Header header(width, height);
    header.compression() = ToImf(compression);
    if (compression == ExrCompression::kZipFast) header.zipCompressionLevel() = 1;
    Imf::FrameBuffer frame_buffer;
    std::list<std::vector<Imath::half>> half_buffers;  // OpenEXR writes half only from half memory.
    for (const auto& channel : channels) {
      const bool is_uint = channel.type == ExrPixelType::kUint;
      header.channels().insert(channel.name, Imf::Channel(ToImf(channel.type)));
      if (channel.type == ExrPixelType::kHalf) {
        auto& halves = half_buffers.emplace_back(static_cast<size_t>(width) * height);
        for (int y = 0; y < height; ++y) {
          const float* row = channel.floats.Row(y);
          for (int x = 0; x < width; ++x)
            halves[static_cast<size_t>(y) * width + x] = Imath::half(row[x]);
        }
        frame_buffer.insert(channel.name,
                            Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves.data()),
                                       sizeof(Imath::half), sizeof(Imath::half) * width));
      } else if (is_uint) {
        frame_buffer.insert(
            channel.name,
            Imf::Slice(Imf::UINT,
                       const_cast<char*>(reinterpret_cast<const char*>(channel.uints.data())),
                       sizeof(uint32_t), sizeof(uint32_t) * channel.uints.row_stride()));
      } else {
        frame_buffer.insert(
            channel.name,
            Imf::Slice(Imf::FLOAT,
                       const_cast<char*>(reinterpret_cast<const char*>(channel.floats.data())),
                       sizeof(float), sizeof(float) * channel.floats.row_stride()));
      }
    }
    Imf::OutputFile out(stream, header);
    out.setFrameBuffer(frame_buffer);
    out.writePixels(height);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error::Internal(StrCat(path_string, ": cannot write EXR: ", e.what()));
  }
  return std::move(stream).TakeBytes();
}

void WriteExr(const std::filesystem::path& path, int width, int height,
              std::span<const ExrChannelView> channels, ExrCompression compression) {
  WriteFileAtomically(path, EncodeExr(width, height, channels, compression, path.string()));
}

void WriteExr(const std::filesystem::path& path, const std::string& channel_name,
              ImageView<const float> image, ExrPixelType type, ExrCompression compression) {
  if (type == ExrPixelType::kUint) throw Error::Internal("WriteExr: float image written as uint");
  const ExrChannelView channel{channel_name, type, image, {}};
  WriteExr(path, image.width(), image.height(), std::span(&channel, 1), compression);
}

namespace {

// OpenEXR 3.1's C++ reader allocates header attributes at the sizes the file states before it
// checks them (fuzzing: a 300-byte file made it allocate 1.9 GB, docs/fuzzing.md). Its C core
// library parses headers defensively, so the header is validated with it first (a cheap header
// read; no pixel is decoded).
thread_local std::string exr_core_message;
constexpr int64_t kMaxExrSide = int64_t{1} << 16;

void CheckExrHeader(const std::filesystem::path& path, int64_t max_pixels) {
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.flags |= EXR_CONTEXT_FLAG_STRICT_HEADER | EXR_CONTEXT_FLAG_SILENT_HEADER_PARSE;
  init.error_handler_fn = [](exr_const_context_t, exr_result_t, const char* message) {
    exr_core_message = message != nullptr ? message : "";
  };
  exr_core_message.clear();
  exr_context_t context = nullptr;
  const exr_result_t result = exr_start_read(&context, path.c_str(), &init);
  // The C++ reader also sizes its line buffers by the data window before any check of ours:
  // a 337-byte file with an 8-million-pixel-wide window hung it for seconds (fuzzing).
  exr_attr_box2i_t window{};
  const exr_attr_chlist_t* channels = nullptr;
  const bool have_window = result == EXR_ERR_SUCCESS &&
                           exr_get_data_window(context, 0, &window) == EXR_ERR_SUCCESS &&
                           exr_get_channels(context, 0, &channels) == EXR_ERR_SUCCESS;
  const int64_t count = channels != nullptr ? std::max(channels->num_channels, 1) : 1;
  if (context != nullptr) exr_finish(&context);
  if (have_window) {
    const int64_t width = int64_t{window.max.x} - window.min.x + 1;
    const int64_t height = int64_t{window.max.y} - window.min.y + 1;
    if (width <= 0 || height <= 0 || width > kMaxExrSide || height > kMaxExrSide ||
        width * height * count > max_pixels) {
      throw Error::BadInput(path.string(), StrCat("EXR size ", width, "x", height, " with ", count,
                                                  " channels is out of range"));
    }
  }
  if (result != EXR_ERR_SUCCESS) {
    const std::string message =
        exr_core_message.empty() ? exr_get_default_error_message(result) : exr_core_message;
    throw Error::BadInput(path.string(),
                          StrCat("not a valid EXR file: ", internal::OneLine(message)));
  }
}

}  // namespace

ExrImage ReadExr(const std::filesystem::path& path, int64_t max_pixels) {
  if (!std::filesystem::is_regular_file(path)) throw Error::BadInput(path.string(), "no such file");
  CheckExrHeader(path, max_pixels);
  try {
    Imf::InputFile in(path.c_str());
    const Imath::Box2i window = in.header().dataWindow();
    const int64_t width = int64_t{window.max.x} - window.min.x + 1;
    const int64_t height = int64_t{window.max.y} - window.min.y + 1;
    if (width <= 0 || height <= 0 || width > kMaxExrSide || height > kMaxExrSide ||
        width * height > max_pixels) {
      throw Error::BadInput(path.string(),
                            StrCat("EXR size ", width, "x", height, " is out of range"));
    }
    ExrImage image;
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    Imf::FrameBuffer frame_buffer;
    const Imf::ChannelList& list = in.header().channels();
    for (auto it = list.begin(); it != list.end(); ++it) {
      ExrChannel channel;
      channel.name = it.name();
      if (it.channel().xSampling != 1 || it.channel().ySampling != 1) {
        throw Error::BadInput(
            path.string(),
            StrCat("EXR channel '", internal::OneLine(channel.name), "' is subsampled"));
      }
      switch (it.channel().type) {
        case Imf::HALF:
          channel.type = ExrPixelType::kHalf;
          break;
        case Imf::FLOAT:
          channel.type = ExrPixelType::kFloat;
          break;
        case Imf::UINT:
          channel.type = ExrPixelType::kUint;
          break;
        default:
          throw Error::BadInput(
              path.string(),
              StrCat("EXR channel '", internal::OneLine(channel.name), "' has an unknown type"));
      }
      image.channels.push_back(std::move(channel));
    }
    // max_pixels bounds all channels together, so that a small file cannot make us allocate
    // max_pixels samples per channel.
    if (static_cast<int64_t>(image.channels.size()) * width * height > max_pixels) {
      throw Error::BadInput(path.string(), StrCat("EXR size ", width, "x", height, " with ",
                                                  image.channels.size(), " channels is too large"));
    }
    // Allocate after collecting, so that the pointers given to OpenEXR stay valid.
    for (auto& channel : image.channels) {
      if (channel.type == ExrPixelType::kUint) {
        channel.uints = Image<uint32_t>(image.width, image.height);
        frame_buffer.insert(channel.name,
                            Imf::Slice::Make(Imf::UINT, channel.uints.data(), window,
                                             sizeof(uint32_t), sizeof(uint32_t) * width));
      } else {
        channel.floats = Image<float>(image.width, image.height);
        frame_buffer.insert(
            channel.name, Imf::Slice::Make(Imf::FLOAT, channel.floats.data(), window, sizeof(float),
                                           sizeof(float) * width));
      }
    }
    in.setFrameBuffer(frame_buffer);
    in.readPixels(window.min.y, window.max.y);
    return image;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error::BadInput(path.string(), StrCat("cannot read EXR: ", internal::OneLine(e.what())));
  }
}

Image<float> ReadExrFloatChannel(const std::filesystem::path& path, std::string_view channel_name) {
  ExrImage image = ReadExr(path);
  for (auto& channel : image.channels) {
    if (channel.name != channel_name) continue;
    if (channel.type == ExrPixelType::kUint) {
      throw Error::BadInput(path.string(),
                            StrCat("EXR channel '", channel_name, "' is uint, expected float"));
    }
    return std::move(channel.floats);
  }
  throw Error::BadInput(path.string(), StrCat("EXR has no channel '", channel_name, "'"));
}

}  // namespace posebench::core
