#include "core/internal/texture_decode.h"

#include <algorithm>
#include <system_error>

#include <assimp/scene.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/file.h"
#include "core/internal/ascii_lowercase.h"
#include "core/log.h"

namespace posebench::core::internal {

Image<uint8_t> DecodeTga(std::string_view bytes) {
  const auto* p = reinterpret_cast<const uint8_t*>(bytes.data());
  if (bytes.size() < 18) return {};
  const int id_length = p[0];
  const int colour_map_type = p[1];
  const int type = p[2];
  const int width = p[12] | (p[13] << 8);
  const int height = p[14] | (p[15] << 8);
  const int bits = p[16];
  const bool top_down = (p[17] & 0x20) != 0;
  const bool rle = type == 10 || type == 11;
  const bool grey = type == 3 || type == 11;
  if (colour_map_type != 0 || !(type == 2 || type == 3 || type == 10 || type == 11)) return {};
  const int bytes_per_pixel = bits / 8;
  if (grey ? bits != 8 : (bits != 24 && bits != 32)) return {};
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) return {};
  const int channels = grey ? 1 : bytes_per_pixel;
  Image<uint8_t> image(width, height, channels);
  size_t pos = 18 + static_cast<size_t>(id_length);
  const size_t num_pixels = static_cast<size_t>(width) * height;
  size_t pixel = 0;
  auto put = [&](const uint8_t* src) {
    const int x = static_cast<int>(pixel % width);
    const int row = static_cast<int>(pixel / width);
    const int y = top_down ? row : height - 1 - row;
    uint8_t* dst = &image(x, y);
    if (grey) {
      dst[0] = src[0];
    } else {
      dst[0] = src[2];  // TGA stores BGR(A).
      dst[1] = src[1];
      dst[2] = src[0];
      if (channels == 4) dst[3] = src[3];
    }
    ++pixel;
  };
  while (pixel < num_pixels) {
    if (!rle) {
      if (pos + bytes_per_pixel > bytes.size()) return {};
      put(p + pos);
      pos += bytes_per_pixel;
      continue;
    }
    if (pos >= bytes.size()) return {};
    const int header = p[pos++];
    const size_t count = static_cast<size_t>(header & 0x7f) + 1;
    if (pixel + count > num_pixels) return {};
    if (header & 0x80) {
      if (pos + bytes_per_pixel > bytes.size()) return {};
      for (size_t i = 0; i < count; ++i) put(p + pos);
      pos += bytes_per_pixel;
    } else {
      if (pos + count * bytes_per_pixel > bytes.size()) return {};
      for (size_t i = 0; i < count; ++i, pos += bytes_per_pixel) put(p + pos);
    }
  }
  return image;
}

Image<uint8_t> DecodeImage(std::string_view bytes, std::string_view format_hint) {
  if (AsciiLowercase(std::string(format_hint)) == "tga") return DecodeTga(bytes);
  const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8UC1,
                        const_cast<char*>(bytes.data()));
  cv::Mat decoded = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  if (decoded.empty()) return DecodeTga(bytes);
  if (decoded.depth() == CV_16U) decoded.convertTo(decoded, CV_8U, 1.0 / 257.0);
  if (decoded.depth() != CV_8U) return {};
  const int channels = decoded.channels();
  if (channels != 1 && channels != 3 && channels != 4) return {};
  Image<uint8_t> image(decoded.cols, decoded.rows, channels);
  for (int y = 0; y < decoded.rows; ++y) {
    const uint8_t* src = decoded.ptr<uint8_t>(y);
    uint8_t* dst = image.view().Row(y);
    for (int x = 0; x < decoded.cols; ++x, src += channels, dst += channels) {
      if (channels == 1) {
        dst[0] = src[0];
      } else {  // OpenCV decodes to BGR(A).
        dst[0] = src[2];
        dst[1] = src[1];
        dst[2] = src[0];
        if (channels == 4) dst[3] = src[3];
      }
    }
  }
  return image;
}

TextureLoader::Texture TextureLoader::Load(const std::string& reference) {
  if (auto it = cache_.find(reference); it != cache_.end()) return it->second;
  Image<uint8_t> image = Decode(reference);
  Texture texture;
  if (image.empty()) {
    LogWarning(mesh_name_, ": texture '", reference,
               "' not found or not decodable; using the diffuse colour");
  } else {
    texture = std::make_shared<const Image<uint8_t>>(std::move(image));
  }
  cache_.emplace(reference, texture);
  return texture;
}

Image<uint8_t> TextureLoader::Decode(const std::string& reference) {
  if (const aiTexture* embedded = scene_.GetEmbeddedTexture(reference.c_str())) {
    if (embedded->mHeight == 0) {  // Compressed file bytes; mWidth is their size.
      return DecodeImage(
          std::string_view(reinterpret_cast<const char*>(embedded->pcData), embedded->mWidth),
          embedded->achFormatHint);
    }
    Image<uint8_t> image(static_cast<int>(embedded->mWidth), static_cast<int>(embedded->mHeight),
                         4);
    for (unsigned y = 0; y < embedded->mHeight; ++y) {
      for (unsigned x = 0; x < embedded->mWidth; ++x) {
        const aiTexel& t = embedded->pcData[y * embedded->mWidth + x];
        uint8_t* dst = &image(static_cast<int>(x), static_cast<int>(y));
        dst[0] = t.r;
        dst[1] = t.g;
        dst[2] = t.b;
        dst[3] = t.a;
      }
    }
    return image;
  }
  std::string relative = reference;
  std::replace(relative.begin(), relative.end(), '\\', '/');
  const std::filesystem::path candidate(relative);
  for (const std::filesystem::path& path :
       {candidate.is_absolute() ? candidate : folder_ / candidate,
        folder_ / candidate.filename()}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) continue;
    std::string extension = AsciiLowercase(path.extension().string());
    if (!extension.empty()) extension.erase(0, 1);
    return DecodeImage(ReadFileToString(path), extension);
  }
  return {};
}

}  // namespace posebench::core::internal
