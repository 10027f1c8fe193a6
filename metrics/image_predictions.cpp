#include "metrics/image_predictions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <unistd.h>

#include "core/error.h"
#include "core/exr.h"
#include "core/file.h"
#include "core/json.h"
#include "core/png.h"
#include "core/strings.h"

namespace posebench::metrics {
namespace {

namespace fs = std::filesystem;
constexpr int kNumParts = 31;
constexpr std::string_view kFormatFile = "format.json";

std::string FrameFile(int64_t frame, std::string_view extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06lld.", static_cast<long long>(frame));
  return core::StrCat(name, extension);
}

}  // namespace

PredictionFolderWriter::PredictionFolderWriter(fs::path out, std::string_view format, int version)
    : out_(std::move(out)) {
  if (out_.filename().empty()) out_ = out_.parent_path();
  staging_ = out_.parent_path() /
             core::StrCat(".", out_.filename().string(), ".posebench-staging.", ::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec)
    throw core::Error::BadInput(out_.string(),
                                core::StrCat("cannot create a folder: ", ec.message()));
  core::WriteJsonFile(staging_ / kFormatFile, {{"format", format}, {"version", version}});
}

PredictionFolderWriter::~PredictionFolderWriter() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void PredictionFolderWriter::WriteParts(int64_t frame, core::ImageView<const uint8_t> parts) const {
  core::PngWriteOptions options;
  options.row_filters = false;
  core::WritePng(staging_ / FrameFile(frame, "png"), parts, options);
}

void PredictionFolderWriter::WriteCorrespondences(int64_t frame,
                                                  const CorrespondenceImage& image) const {
  const int w = image.canonical_m.width(), h = image.canonical_m.height();
  std::array<core::Image<float>, 3> planes;
  for (int c = 0; c < 3; ++c) {
    planes[static_cast<size_t>(c)] = core::Image<float>(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) planes[static_cast<size_t>(c)](x, y) = image.canonical_m(x, y, c);
  }
  std::vector<core::ExrChannelView> channels;
  const char* names[3] = {"canonical.X", "canonical.Y", "canonical.Z"};
  for (int c = 0; c < 3; ++c) {
    core::ExrChannelView v;
    v.name = names[c];
    v.type = core::ExrPixelType::kFloat;
    v.floats = planes[static_cast<size_t>(c)].view();
    channels.push_back(std::move(v));
  }
  if (image.vertex_index.width() > 0) {
    core::ExrChannelView v;
    v.name = "vertex_index";
    v.type = core::ExrPixelType::kUint;
    v.uints = image.vertex_index.view();
    channels.push_back(std::move(v));
  }
  core::WriteExr(staging_ / FrameFile(frame, "exr"), w, h, channels, core::ExrCompression::kRle);
}

void PredictionFolderWriter::Commit() {
  std::error_code ec;
  const fs::path old = out_.parent_path() /
                       core::StrCat(".", out_.filename().string(), ".posebench-old.", ::getpid());
  fs::remove_all(old, ec);
  const bool had_old = fs::exists(out_, ec);
  if (had_old) {
    fs::rename(out_, old, ec);
    if (ec)
      throw core::Error::BadInput(out_.string(), core::StrCat("cannot replace: ", ec.message()));
  }
  fs::rename(staging_, out_, ec);
  if (ec) {
    if (had_old) fs::rename(old, out_);
    throw core::Error::BadInput(out_.string(), core::StrCat("cannot write: ", ec.message()));
  }
  committed_ = true;
  if (had_old) fs::remove_all(old, ec);
}

std::vector<int64_t> OpenPredictionFolder(const fs::path& dir, std::string_view format,
                                          int version) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw core::Error::BadInput(dir.string(), core::StrCat("not a folder (", format,
                                                           " predictions are a folder "
                                                           "of images, docs/formats.md)"));
  const fs::path format_file = dir / kFormatFile;
  const core::Json header = core::ReadJsonFile(format_file);
  if (!header.is_object() || !header.contains("format") || !header["format"].is_string() ||
      header["format"].get<std::string>() != format)
    throw core::Error::BadInput(format_file.string(),
                                core::StrCat("\"format\" must be \"", format, "\""));
  if (!header.contains("version") || !header["version"].is_number_integer() ||
      header["version"].get<int>() != version)
    throw core::Error::BadInput(format_file.string(),
                                core::StrCat("\"version\" must be ", version));
  const std::string extension = format == kPartsFormat ? ".png" : ".exr";
  std::vector<int64_t> frames;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name == kFormatFile) continue;
    const bool digits = name.size() == 6 + extension.size() && name.substr(6) == extension &&
                        name.find_first_not_of("0123456789") == 6;
    if (!digits)
      throw core::Error::BadInput(
          entry.path().string(),
          core::StrCat("unexpected file (frames are NNNNNN", extension, ")"));
    frames.push_back(std::stoll(name.substr(0, 6)));
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

std::optional<core::Image<uint8_t>> ReadPartsPrediction(const fs::path& dir, int64_t frame,
                                                        int width, int height) {
  const fs::path path = dir / FrameFile(frame, "png");
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  core::Image<uint8_t> parts = core::ReadPng8(path);
  if (parts.width() != width || parts.height() != height || parts.channels() != 1)
    throw core::Error::BadInput(
        path.string(), core::StrCat(parts.width(), "x", parts.height(), "x", parts.channels(),
                                    " image, expected ", width, "x", height, " grey"));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint8_t v = parts(x, y);
      if (v >= kNumParts && v != kNoPartPredicted)
        throw core::Error::BadInput(path.string(),
                                    core::StrCat("pixel (", x, ", ", y, ") has label ", int{v},
                                                 ": parts are 0..30, 255 = none"));
    }
  return parts;
}

std::optional<CorrespondenceImage> ReadCorrespondencePrediction(const fs::path& dir, int64_t frame,
                                                                int width, int height) {
  const fs::path path = dir / FrameFile(frame, "exr");
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  const core::ExrImage exr = core::ReadExr(path);
  if (exr.width != width || exr.height != height)
    throw core::Error::BadInput(
        path.string(),
        core::StrCat(exr.width, "x", exr.height, " image, expected ", width, "x", height));
  CorrespondenceImage image;
  image.canonical_m = core::Image<float>(width, height, 3);
  const char* names[3] = {"canonical.X", "canonical.Y", "canonical.Z"};
  for (int c = 0; c < 3; ++c) {
    const core::ExrChannel* channel = exr.Find(names[c]);
    if (channel == nullptr || channel->type == core::ExrPixelType::kUint)
      throw core::Error::BadInput(path.string(), core::StrCat("needs a float channel ", names[c]));
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) image.canonical_m(x, y, c) = channel->floats(x, y);
  }
  if (const core::ExrChannel* v = exr.Find("vertex_index"); v != nullptr) {
    if (v->type != core::ExrPixelType::kUint)
      throw core::Error::BadInput(path.string(), "channel vertex_index must be uint32");
    image.vertex_index = v->uints.Clone();
  }
  return image;
}

}  // namespace posebench::metrics
