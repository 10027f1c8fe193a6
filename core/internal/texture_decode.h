// Texture images of mesh files: compressed bytes (PNG, JPEG, BMP, TGA, ...) to 8-bit images, and
// the lookup of the texture a material names (embedded in the scene, or a file next to the mesh).
// Used by the mesh loader (core/mesh_io.h); a texture that cannot be decoded is an empty image.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "core/image.h"

struct aiScene;

namespace posebench::core::internal {

// Uncompressed or run-length encoded true-colour / grey TGA (types 2, 3, 10, 11), which OpenCV's
// codecs do not read but older mesh formats reference (e.g. Collada's duck). Returns an empty image
// for anything else.
Image<uint8_t> DecodeTga(std::string_view bytes);

// Compressed image bytes (PNG, JPEG, BMP, TGA, ...) to an 8-bit grey, RGB or RGBA image; empty when
// they cannot be decoded. `format_hint` is a file extension without the dot, any case ("tga").
Image<uint8_t> DecodeImage(std::string_view bytes, std::string_view format_hint);

// Finds and decodes the texture a material names, caching by reference so that shared textures
// are decoded once. A texture that is not found or not decodable is logged once as a warning
// naming `mesh_name`, and loads as null.
class TextureLoader {
 public:
  using Texture = std::shared_ptr<const Image<uint8_t>>;

  TextureLoader(const aiScene& scene, std::filesystem::path folder, std::string mesh_name)
      : scene_(scene), folder_(std::move(folder)), mesh_name_(std::move(mesh_name)) {}

  Texture Load(const std::string& reference);

 private:
  Image<uint8_t> Decode(const std::string& reference);

  const aiScene& scene_;
  std::filesystem::path folder_;
  std::string mesh_name_;
  std::map<std::string, Texture> cache_;
};

}  // namespace posebench::core::internal
