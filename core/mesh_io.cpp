#include "core/mesh_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <zlib.h>

#include "core/error.h"
#include "core/file.h"
#include "core/internal/one_line.h"
#include "core/json.h"
#include "core/log.h"
#include "core/png.h"

namespace posebench::core {
namespace {

static_assert(std::endian::native == std::endian::little,
              "PLY writer assumes a little-endian host");

using Texture = std::shared_ptr<const Image<uint8_t>>;

// Uncompressed or run-length encoded true-colour / grey TGA (types 2, 3, 10, 11), which OpenCV's
// codecs do not read but older mesh formats reference (e.g. Collada's duck). Returns an empty image
// for anything else.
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

// Compressed image bytes (PNG, JPEG, BMP, TGA, ...) to an 8-bit grey, RGB or RGBA image; empty when
// they cannot be decoded.
Image<uint8_t> DecodeImage(std::string_view bytes, std::string_view format_hint) {
  std::string hint(format_hint);
  std::transform(hint.begin(), hint.end(), hint.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (hint == "tga") return DecodeTga(bytes);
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

std::string Lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// Finds and decodes the texture a material names, caching by path so that shared textures are
// decoded once.
class TextureLoader {
 public:
  TextureLoader(const aiScene& scene, std::filesystem::path folder, std::string mesh_name)
      : scene_(scene), folder_(std::move(folder)), mesh_name_(std::move(mesh_name)) {}

  Texture Load(const std::string& reference) {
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

 private:
  Image<uint8_t> Decode(const std::string& reference) {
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
      std::string extension = Lowercase(path.extension().string());
      if (!extension.empty()) extension.erase(0, 1);
      return DecodeImage(ReadFileToString(path), extension);
    }
    return {};
  }

  const aiScene& scene_;
  std::filesystem::path folder_;
  std::string mesh_name_;
  std::map<std::string, Texture> cache_;
};

Material ConvertMaterial(const aiMaterial& source, TextureLoader* textures) {
  Material material;
  aiString name;
  if (source.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) material.name = name.C_Str();
  aiColor3D diffuse;
  if (source.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
    material.diffuse_rgb =
        Eigen::Vector3f(diffuse.r, diffuse.g, diffuse.b).cwiseMax(0.0f).cwiseMin(1.0f);
  }
  aiString texture;
  if (textures != nullptr && source.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS &&
      texture.length > 0) {
    material.diffuse_texture = textures->Load(texture.C_Str());
  }
  return material;
}

void AppendFloat(std::string& out, float value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

void AppendInt(std::string& out, int32_t value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

__attribute__((format(printf, 2, 3))) void AppendFormatted(std::string& out, const char* format,
                                                           ...) {
  char buffer[160];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  out.append(buffer, static_cast<size_t>(std::clamp(n, 0, static_cast<int>(sizeof(buffer)) - 1)));
}

// Debian's assimp 5.2.5 loops forever on PLY files with a malformed header (one that never ends,
// or an unreadable element or property line: found by fuzzing, docs/fuzzing.md). assimp picks the
// PLY importer by extension or by a leading "ply" line, so such files get their header checked
// first: printable ASCII, format / element / property lines as the PLY grammar has them, at most
// one vertex element and one face or tristrips element, and an end_header within 1 MiB.
void CheckPlyHeader(const std::filesystem::path& path, const std::string& where) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return;  // assimp reports it.
  // The first 4 bytes decide; only PLY files have their first MiB read (not allocated up front:
  // a zero-filled MiB per call was most of mesh_io_fuzz's time under AddressSanitizer).
  constexpr size_t kMaxHeader = size_t{1} << 20;
  std::string head(4, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), file));
  const std::string extension = Lowercase(path.extension().string());
  const bool ply_content =
      head.size() >= 4 && head.compare(0, 3, "ply") == 0 && (head[3] == '\n' || head[3] == '\r');
  if (extension != ".ply" && !ply_content) {
    std::fclose(file);
    return;
  }
  char chunk[4096];
  size_t n = 0;
  while (head.size() < kMaxHeader &&
         (n = std::fread(chunk, 1, std::min(sizeof(chunk), kMaxHeader - head.size()), file)) > 0)
    head.append(chunk, n);
  std::fclose(file);
  static const std::set<std::string, std::less<>> kTypes = {
      "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  auto bad = [&](size_t line, std::string_view what) {
    return Error::BadInput(StrCat(where, ":", line), StrCat("bad PLY header: ", what));
  };
  size_t pos = 0;
  int vertex_elements = 0, face_elements = 0;
  for (size_t line = 1;; ++line) {
    const size_t end = head.find('\n', pos);
    if (end == std::string::npos) throw bad(line, "no end_header line in the first MiB");
    std::string text = head.substr(pos, end - pos);
    pos = end + 1;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    for (const char c : text) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') throw bad(line, "control character");
      if (static_cast<unsigned char>(c) >= 0x7f) throw bad(line, "non-ASCII character");
    }
    std::vector<std::string> t;
    for (size_t i = 0; i < text.size();) {
      const size_t j = text.find_first_of(" \t", i);
      if (j != i) t.push_back(text.substr(i, j == std::string::npos ? std::string::npos : j - i));
      if (j == std::string::npos) break;
      i = j + 1;
    }
    if (line == 1) {
      if (t.size() != 1 || t[0] != "ply") throw bad(line, "first line must be 'ply'");
      continue;
    }
    if (t.empty()) continue;
    const std::string& word = t[0];
    const bool digits =
        t.size() == 3 && !t[2].empty() &&
        std::all_of(t[2].begin(), t[2].end(), [](unsigned char c) { return std::isdigit(c) != 0; });
    if (word == "end_header") return;
    // Other lines (comments, and free text some exporters write) are left to assimp.
    if (word != "format" && word != "element" && word != "property") continue;
    if (word == "format" && t.size() == 3 &&
        (t[1] == "ascii" || t[1] == "binary_little_endian" || t[1] == "binary_big_endian"))
      continue;
    if (word == "element" && digits && t[2].size() <= 10) {
      // assimp sizes the mesh's vertices by the first vertex element and its faces by the first
      // face or tristrips element, and stores a later element of the same kind into those arrays
      // at its own indices: past their end when it has more entries (heap corruption, found by
      // fuzzing, docs/fuzzing.md, finding 19).
      const std::string kind = Lowercase(t[1]);
      if (kind == "vertex" && ++vertex_elements > 1)
        throw bad(line, "a second vertex element (assimp reads one)");
      if ((kind == "face" || kind == "tristrips") && ++face_elements > 1)
        throw bad(line, "a second face or tristrips element (assimp reads one)");
      continue;
    }
    if (word == "property" && t.size() == 3 && kTypes.contains(t[1])) continue;
    if (word == "property" && t.size() == 5 && t[1] == "list" && kTypes.contains(t[2]) &&
        kTypes.contains(t[3]))
      continue;
    throw bad(line, StrCat("unexpected line '", internal::OneLine(text.substr(0, 60)), "'"));
  }
}

// Debian's assimp 5.2.5 reads Collada index lists (<p>, <vcount>, <v>) with a loop that stops only
// at the end of the text and does not advance on a character that is neither a digit nor a space,
// so one stray byte in a <p> grows a vector until memory runs out (found by fuzzing,
// docs/fuzzing.md, findings 11 and 12). It also sizes vectors by the file's `count`, `offset` and
// <vcount> values before reading the data they describe. CheckColladaDocument scans the XML once
// (no tree, no allocation per element beyond a few counters) and refuses, before assimp sees the
// file:
//  - an index list (<p>, <vcount>, <v>, <h>) holding anything but decimal integers below 2^31
//    separated by spaces, or any markup (comment, CDATA) inside it or inside a data array;
//  - a `count`, `offset` or `stride` attribute of an array, accessor, primitive or
//    <vertex_weights> (or an <input> `offset` in them) that is not an integer in 0..2^31-1;
//  - a data array (<float_array>, <int_array>, <Name_array>, ...) whose `count` exceeds the values
//    it holds (assimp refuses these too, but only after reserving `count` entries);
//  - a primitive whose declared indices (3 x count for <triangles>, 2 x count for <lines>, the sum
//  of
//    <vcount> for <polylist>, times the number of inputs) exceed the indices of its <p> elements
//    (twice that for <lines>, which SketchUp writes with a wrong count and assimp accepts), or
//    whose `count` exceeds the values of its <vcount>;
//  - a <vertex_weights> whose `count` exceeds its <vcount> values, or whose <vcount> sum exceeds
//    half the values of its <v> (one joint and one weight index per influence);
//  - an accessor that reads past the data array it names: offset + (count - 1) x stride + the
//    width of its params (16 for float4x4) must not exceed the array's count.
// Every valid Collada file of assimp-testmodels passes (core/mesh_io_test.cpp).
class ColladaCheck {
 public:
  ColladaCheck(std::string text, std::string where)
      : text_(std::move(text)), where_(std::move(where)) {
    // assimp removes every NUL byte before parsing (which is how it reads UTF-16 files); so do we.
    text_.erase(std::remove(text_.begin(), text_.end(), '\0'), text_.end());
  }

  void Run() {
    size_t pos = 0;
    while ((pos = text_.find('<', pos)) != std::string::npos) pos = Markup(pos);
    for (const Element& element : stack_) {  // Unclosed at the end (the XML parser refuses that).
      if (element.group >= 0) CheckGroup(groups_[element.group]);
    }
    for (const Accessor& accessor : accessors_) {
      CheckAccessor(accessor);
      if (!accessor.owner.empty()) source_counts_.emplace(accessor.owner, accessor.count);
    }
    for (const Group& group : groups_) CheckSkin(group);
  }

 private:
  struct Group {  // A primitive (<triangles>, <polylist>, ...) or <vertex_weights>.
    std::string name;
    size_t pos = 0;
    uint64_t count = 0;
    uint64_t max_offset = 0;
    uint64_t p_values = 0, vcount_values = 0, vcount_sum = 0, v_values = 0;
    bool has_vcount = false;
    // <vertex_weights> of a <skin>: the skinned geometry, the JOINT and WEIGHT sources, and the
    // largest joint and weight index of its <v> (assimp reads <v> as joint, weight pairs).
    std::string skin_geometry, joint_source, weight_source;
    uint64_t max_joint = 0, max_weight = 0;
    bool any_pair = false;
  };
  struct Accessor {
    size_t pos = 0;
    std::string source;
    uint64_t count = 0, offset = 0, stride = 1, width = 0;
    std::string owner;  // The <source> it is in.
  };
  struct Element {
    std::string name;
    int group = -1;     // Index into groups_ when this element is a group.
    int accessor = -1;  // Index into accessors_ when this element is an accessor.
    std::string id;     // <source> and <geometry>: its id; <skin>: its geometry.
  };

  static constexpr uint64_t kMaxValue = (uint64_t{1} << 31) - 1;

  [[noreturn]] void Fail(size_t pos, std::string_view what) const {
    const auto line =
        1 + std::count(text_.begin(), text_.begin() + static_cast<ptrdiff_t>(pos), '\n');
    throw Error::BadInput(StrCat(where_, ":", line), StrCat("bad Collada file: ", what));
  }

  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

  // `digits` as a decimal number of at most 10 digits, nothing else; false otherwise.
  static bool ParseDecimal(std::string_view digits, uint64_t* value) {
    bool ok = !digits.empty() && digits.size() <= 10;
    uint64_t result = 0;
    for (const char c : digits) {
      ok = ok && c >= '0' && c <= '9';
      if (ok) result = result * 10 + static_cast<uint64_t>(c - '0');
    }
    *value = result;
    return ok;
  }

  // Handles the markup starting at text_[lt] == '<'; returns the position after it.
  size_t Markup(size_t lt) {
    auto skip_to = [&](std::string_view end) {
      const size_t found = text_.find(end, lt);
      return found == std::string::npos ? text_.size() : found + end.size();
    };
    if (text_.compare(lt, 4, "<!--") == 0) return skip_to("-->");
    if (text_.compare(lt, 9, "<![CDATA[") == 0) return skip_to("]]>");
    if (text_.compare(lt, 2, "<?") == 0) return skip_to("?>");
    if (text_.compare(lt, 2, "<!") == 0) return skip_to(">");
    const bool closing = text_.compare(lt, 2, "</") == 0;
    size_t pos = lt + (closing ? 2 : 1);
    const size_t name_end = text_.find_first_of(" \t\r\n/>", pos);
    if (name_end == std::string::npos)
      return text_.size();  // Truncated: the XML parser refuses it.
    const std::string name = text_.substr(pos, name_end - pos);
    pos = name_end;
    if (closing) {
      const size_t gt = text_.find('>', pos);
      Close(name);
      return gt == std::string::npos ? text_.size() : gt + 1;
    }
    std::map<std::string, std::string, std::less<>> attributes;
    bool empty_element = false;
    for (;;) {
      while (pos < text_.size() && IsSpace(text_[pos])) ++pos;
      if (pos >= text_.size()) return text_.size();
      if (text_[pos] == '>') break;
      if (text_.compare(pos, 2, "/>") == 0) {
        empty_element = true;
        ++pos;
        break;
      }
      const size_t eq = text_.find('=', pos);
      if (eq == std::string::npos) return text_.size();
      std::string key = text_.substr(pos, eq - pos);
      while (!key.empty() && IsSpace(key.back())) key.pop_back();
      pos = eq + 1;
      while (pos < text_.size() && IsSpace(text_[pos])) ++pos;
      if (pos >= text_.size() || (text_[pos] != '"' && text_[pos] != '\'')) {
        Fail(lt, StrCat("malformed attribute in <", internal::OneLine(name.substr(0, 40)), ">"));
      }
      const size_t close = text_.find(text_[pos], pos + 1);
      if (close == std::string::npos) return text_.size();
      attributes[key] = text_.substr(pos + 1, close - pos - 1);
      pos = close + 1;
    }
    Open(name, lt, attributes);
    const size_t after = pos + 1;
    if (empty_element) {
      Close(name);
      return after;
    }
    if (IsIndexList(name) || IsArray(name)) return Text(name, lt, after);
    return after;
  }

  static bool IsIndexList(std::string_view name) {
    return name == "p" || name == "vcount" || name == "v" || name == "h";
  }
  static bool IsArray(std::string_view name) {
    return name == "float_array" || name == "int_array" || name == "Name_array" ||
           name == "IDREF_array" || name == "SIDREF_array" || name == "bool_array" ||
           name == "token_array";
  }
  static bool IsPrimitive(std::string_view name) {
    return name == "triangles" || name == "polylist" || name == "polygons" || name == "lines" ||
           name == "linestrips" || name == "trifans" || name == "tristrips";
  }

  // The integer attribute `key` of <element> (absent: `fallback`), in 0..2^31-1.
  uint64_t Integer(const std::map<std::string, std::string, std::less<>>& attributes,
                   std::string_view key, std::string_view element, size_t pos, uint64_t fallback) {
    const auto it = attributes.find(key);
    if (it == attributes.end()) return fallback;
    std::string_view value = it->second;
    while (!value.empty() && IsSpace(value.front())) value.remove_prefix(1);
    while (!value.empty() && IsSpace(value.back())) value.remove_suffix(1);
    uint64_t result = 0;
    const bool ok = ParseDecimal(value, &result);
    if (!ok || result > kMaxValue) {
      Fail(pos, StrCat("attribute ", key, " of <", element, "> is '",
                       internal::OneLine(it->second.substr(0, 40)),
                       "', not an integer in 0..2147483647"));
    }
    return result;
  }

  void Open(const std::string& name, size_t pos,
            const std::map<std::string, std::string, std::less<>>& attributes) {
    Element element;
    element.name = name;
    Group* parent =
        !stack_.empty() && stack_.back().group >= 0 ? &groups_[stack_.back().group] : nullptr;
    auto attribute = [&](std::string_view key) {
      const auto it = attributes.find(key);
      return it == attributes.end() ? std::string() : it->second;
    };
    auto reference = [&](std::string_view key) {  // "#id" -> "id"
      const std::string value = attribute(key);
      return !value.empty() && value[0] == '#' ? value.substr(1) : std::string();
    };
    if (name == "source" || name == "geometry") element.id = attribute("id");
    if (name == "skin") element.id = reference("source");
    if (IsPrimitive(name) || name == "vertex_weights") {
      Group group;
      group.name = name;
      group.pos = pos;
      group.count = Integer(attributes, "count", name, pos, 0);
      if (name == "vertex_weights" && !stack_.empty() && stack_.back().name == "skin")
        group.skin_geometry = stack_.back().id;
      element.group = static_cast<int>(groups_.size());
      groups_.push_back(group);
    } else if (name == "vcount" && parent != nullptr) {
      parent->has_vcount = true;  // assimp reserves `count` values even for an empty <vcount>.
    } else if (name == "input" && parent != nullptr) {
      parent->max_offset =
          std::max(parent->max_offset, Integer(attributes, "offset", name, pos, 0));
      if (attribute("semantic") == "JOINT") parent->joint_source = reference("source");
      if (attribute("semantic") == "WEIGHT") parent->weight_source = reference("source");
    } else if (name == "input" && !stack_.empty() && stack_.back().name == "vertices" &&
               attribute("semantic") == "POSITION") {
      const Element* geometry = Enclosing("geometry");
      if (geometry != nullptr) geometry_positions_[geometry->id] = reference("source");
    } else if (IsArray(name)) {
      pending_array_count_ = Integer(attributes, "count", name, pos, 0);
      const auto id = attributes.find("id");
      pending_array_id_ = id == attributes.end() ? std::string() : id->second;
    } else if (name == "accessor") {
      Accessor accessor;
      accessor.pos = pos;
      const auto source = attributes.find("source");
      if (source != attributes.end() && !source->second.empty() && source->second[0] == '#')
        accessor.source = source->second.substr(1);
      accessor.count = Integer(attributes, "count", name, pos, 0);
      accessor.offset = Integer(attributes, "offset", name, pos, 0);
      accessor.stride = Integer(attributes, "stride", name, pos, 1);
      if (const Element* owner = Enclosing("source")) accessor.owner = owner->id;
      element.accessor = static_cast<int>(accessors_.size());
      accessors_.push_back(accessor);
    } else if (name == "param" && !stack_.empty() && stack_.back().accessor >= 0) {
      const auto type = attributes.find("type");
      accessors_[stack_.back().accessor].width +=
          type != attributes.end() && type->second == "float4x4" ? 16 : 1;
    }
    stack_.push_back(std::move(element));
  }

  void Close(const std::string& name) {
    // Unbalanced markup is the XML parser's to refuse; pop to the matching element if there is one.
    auto it = std::find_if(stack_.rbegin(), stack_.rend(),
                           [&](const Element& e) { return e.name == name; });
    if (it == stack_.rend()) return;
    const size_t keep = static_cast<size_t>(stack_.rend() - it) - 1;
    for (size_t i = stack_.size(); i-- > keep;) {
      if (stack_[i].group >= 0) CheckGroup(groups_[stack_[i].group]);
    }
    stack_.resize(keep);
  }

  // The text of an index list or data array, up to its end tag; returns the position after it.
  size_t Text(const std::string& name, size_t lt, size_t begin) {
    const size_t end = text_.find('<', begin);
    if (end == std::string::npos) return text_.size();
    if (text_.compare(end, 2 + name.size(), "</" + name) != 0)
      Fail(lt, StrCat("markup inside <", name, ">"));
    const std::string_view body(text_.data() + begin, end - begin);
    // first_max: largest of the 1st, 3rd, ... values; second_max: of the 2nd, 4th, ...
    uint64_t values = 0, sum = 0, first_max = 0, second_max = 0;
    const bool index_list = IsIndexList(name);
    for (size_t i = 0; i < body.size();) {
      if (IsSpace(body[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < body.size() && !IsSpace(body[j])) ++j;
      const std::string_view token = body.substr(i, j - i);
      ++values;
      if (index_list) {
        const std::string_view digits =
            token[0] == '-' || token[0] == '+' ? token.substr(1) : token;
        uint64_t value = 0;
        const bool ok = ParseDecimal(digits, &value);
        if (!ok || value > kMaxValue) {
          Fail(begin + i, StrCat("<", name, "> holds '", internal::OneLine(token.substr(0, 40)),
                                 "', not an index"));
        }
        if (token[0] != '-') {
          sum += value;
          uint64_t& max = values % 2 == 1 ? first_max : second_max;
          max = std::max(max, value);
        }
      }
      i = j;
    }
    Group* parent = stack_.size() >= 2 && stack_[stack_.size() - 2].group >= 0
                        ? &groups_[stack_[stack_.size() - 2].group]
                        : nullptr;
    if (parent != nullptr && name == "p") parent->p_values += values;
    if (parent != nullptr && name == "vcount") {
      parent->vcount_values += values;
      parent->vcount_sum += sum;
    }
    if (parent != nullptr && name == "v") {
      parent->v_values += values;
      parent->max_joint = std::max(parent->max_joint, first_max);
      parent->max_weight = std::max(parent->max_weight, second_max);
      parent->any_pair = parent->any_pair || values >= 2;
    }
    if (IsArray(name)) {
      if (pending_array_count_ > values) {
        Fail(lt,
             StrCat("<", name, " count=\"", pending_array_count_, "\"> holds ", values, " values"));
      }
      if (!pending_array_id_.empty()) arrays_[pending_array_id_] = pending_array_count_;
    }
    Close(name);
    return text_.find('>', end) == std::string::npos ? text_.size() : text_.find('>', end) + 1;
  }

  void CheckGroup(const Group& group) {
    const std::string element = StrCat("<", group.name, " count=\"", group.count, "\">");
    if (group.name == "vertex_weights") {
      if (group.count > group.vcount_values)
        Fail(group.pos, StrCat(element, " has ", group.vcount_values, " <vcount> values"));
      if (group.vcount_sum > group.v_values / 2) {
        Fail(group.pos, StrCat(element, ": its <vcount> adds up to ", group.vcount_sum,
                               " influences but <v> holds ", group.v_values, " indices"));
      }
      return;
    }
    if (group.has_vcount && group.count > group.vcount_values)
      Fail(group.pos, StrCat(element, " has ", group.vcount_values, " <vcount> values"));
    uint64_t corners = 0;
    if (group.name == "triangles") corners = 3 * group.count;
    if (group.name == "lines") corners = 2 * group.count;
    if (group.name == "polylist") corners = group.vcount_sum;
    const uint64_t inputs = group.max_offset + 1;
    const uint64_t limit = group.name == "lines" ? 2 * group.p_values : group.p_values;
    // corners <= 2^35 and inputs <= 2^31: no overflow in uint64.
    if (corners > 0 && corners * inputs > limit) {
      Fail(group.pos, StrCat(element, " with ", inputs, " inputs declares ", corners * inputs,
                             " indices but its <p> elements hold ", group.p_values));
    }
  }

  const Element* Enclosing(std::string_view name) const {
    for (auto it = stack_.rbegin(); it != stack_.rend(); ++it) {
      if (it->name == name) return &*it;
    }
    return nullptr;
  }

  // assimp indexes a skin's per-vertex weight counts by the skinned mesh's position index, and
  // the joints and weights by the pairs of <v>, unchecked: a <vertex_weights count> below the
  // mesh's positions read past the counts (SEGV, found by fuzzing). Checked when the sources
  // resolve in this document.
  void CheckSkin(const Group& group) const {
    if (group.name != "vertex_weights") return;
    const std::string element = StrCat("<vertex_weights count=\"", group.count, "\">");
    auto count_of = [&](const std::string& source) -> std::optional<uint64_t> {
      const auto it = source_counts_.find(source);
      if (it == source_counts_.end()) return std::nullopt;
      return it->second;
    };
    if (const auto positions = geometry_positions_.find(group.skin_geometry);
        positions != geometry_positions_.end()) {
      if (const auto vertices = count_of(positions->second); vertices && group.count < *vertices) {
        Fail(group.pos,
             StrCat(element, " has fewer entries than the ", *vertices, " positions of geometry '",
                    internal::OneLine(group.skin_geometry.substr(0, 60)), "'"));
      }
    }
    if (!group.any_pair) return;
    if (const auto joints = count_of(group.joint_source); joints && group.max_joint >= *joints)
      Fail(group.pos, StrCat(element, ": <v> names joint ", group.max_joint, " of ", *joints));
    if (const auto weights = count_of(group.weight_source); weights && group.max_weight >= *weights)
      Fail(group.pos, StrCat(element, ": <v> names weight ", group.max_weight, " of ", *weights));
  }

  void CheckAccessor(const Accessor& accessor) const {
    const auto it = arrays_.find(accessor.source);
    if (it == arrays_.end() || accessor.count == 0) return;  // Unresolved: assimp refuses it.
    const uint64_t needed = accessor.offset + (accessor.count - 1) * accessor.stride +
                            std::max<uint64_t>(accessor.width, 1);
    if (needed > it->second) {
      Fail(accessor.pos,
           StrCat("<accessor count=\"", accessor.count, "\" offset=\"", accessor.offset,
                  "\" stride=\"", accessor.stride, "\"> reads ", needed, " values of '",
                  internal::OneLine(accessor.source.substr(0, 60)), "', which holds ", it->second));
    }
  }

  std::string text_;
  std::string where_;
  std::vector<Element> stack_;
  std::vector<Group> groups_;
  std::vector<Accessor> accessors_;
  std::map<std::string, uint64_t, std::less<>> arrays_;
  std::map<std::string, std::string, std::less<>> geometry_positions_;  // Geometry -> source.
  std::map<std::string, uint64_t, std::less<>> source_counts_;          // Source -> accessor count.
  uint64_t pending_array_count_ = 0;
  std::string pending_array_id_;
};

uint32_t ReadLe(std::string_view bytes, size_t pos, int size) {
  uint32_t value = 0;
  for (int i = size; i-- > 0;) value = (value << 8) | static_cast<uint8_t>(bytes[pos + i]);
  return value;
}

// The uncompressed entries of a zip archive, for the Collada check of a .zae (assimp reads the
// .dae named by its manifest, or the first .dae, through minizip). Returns false when `bytes` is
// no zip archive we can read (no end-of-central-directory record, zip64, or an inconsistent
// directory). assimp's minizip reader allocates each entry at the size the directory states
// before inflating it, so an entry that states more than 256 MiB is refused here. The entries
// are inflated with zlib, at most to their stated size.
bool ForEachZipEntry(std::string_view bytes, const std::string& where,
                     const std::function<void(const std::string&, const std::string&)>& visit) {
  constexpr uint64_t kMaxEntryBytes = uint64_t{256} << 20;
  if (bytes.size() < 22) return false;
  // The end-of-central-directory record, searched from the end like minizip (comment <= 64 KiB).
  size_t eocd = std::string_view::npos;
  for (size_t i = bytes.size() - 22 + 1; i-- > 0 && bytes.size() - i <= 22 + 0xffff;) {
    if (bytes.compare(i, 4, "PK\5\6") == 0) {
      eocd = i;
      break;
    }
  }
  if (eocd == std::string_view::npos) return false;
  const uint32_t entries = ReadLe(bytes, eocd + 10, 2);
  const uint64_t directory_size = ReadLe(bytes, eocd + 12, 4);
  const uint64_t directory_offset = ReadLe(bytes, eocd + 16, 4);
  if (directory_offset + directory_size > eocd) return false;  // Also zip64's 0xffffffff.
  // Bytes prepended to the archive shift every offset (minizip allows them too).
  const uint64_t shift = eocd - (directory_offset + directory_size);
  size_t pos = directory_offset + shift;
  for (uint32_t e = 0; e < entries; ++e) {
    if (pos + 46 > eocd || bytes.compare(pos, 4, "PK\1\2") != 0) return false;
    const uint32_t flags = ReadLe(bytes, pos + 8, 2);
    const uint32_t method = ReadLe(bytes, pos + 10, 2);
    const uint64_t compressed = ReadLe(bytes, pos + 20, 4);
    const uint64_t size = ReadLe(bytes, pos + 24, 4);
    const size_t name_length = ReadLe(bytes, pos + 28, 2);
    const size_t extra_length = ReadLe(bytes, pos + 30, 2);
    const size_t comment_length = ReadLe(bytes, pos + 32, 2);
    const uint64_t local = ReadLe(bytes, pos + 42, 4) + shift;
    if (pos + 46 + name_length > eocd) return false;
    const std::string name(bytes.substr(pos + 46, name_length));
    pos += 46 + name_length + extra_length + comment_length;
    if (size > kMaxEntryBytes) {
      throw Error::BadInput(
          where, StrCat("bad Collada archive: entry '", internal::OneLine(name.substr(0, 60)),
                        "' states ", size, " bytes (at most ", kMaxEntryBytes, ")"));
    }
    if ((flags & 1) != 0 || (method != 0 && method != 8)) continue;  // minizip cannot read it.
    if (local + 30 > bytes.size() || bytes.compare(local, 4, "PK\3\4") != 0) continue;
    const uint64_t data = local + 30 + ReadLe(bytes, local + 26, 2) + ReadLe(bytes, local + 28, 2);
    if (data > bytes.size()) continue;
    const std::string_view input =
        bytes.substr(data, std::min<uint64_t>(compressed, bytes.size() - data));
    std::string output;
    if (method == 0) {
      output.assign(input.substr(0, std::min<uint64_t>(size, input.size())));
    } else {
      z_stream stream{};
      if (inflateInit2(&stream, -MAX_WBITS) != Z_OK) continue;
      stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(input.data()));
      stream.avail_in = static_cast<uInt>(input.size());
      char chunk[1 << 16];
      int status = Z_OK;
      while (status == Z_OK && output.size() < size) {
        stream.next_out = reinterpret_cast<Bytef*>(chunk);
        stream.avail_out =
            static_cast<uInt>(std::min<uint64_t>(sizeof(chunk), size - output.size()));
        status = inflate(&stream, Z_NO_FLUSH);
        output.append(chunk, sizeof(chunk) - stream.avail_out);
        if (status == Z_OK && stream.avail_out != 0 && stream.avail_in == 0) break;
      }
      inflateEnd(&stream);
    }
    visit(name, output);
  }
  return true;
}

bool ContainsColladaRoot(std::string_view text) {
  // assimp's Collada reader looks for a <COLLADA> element; its format sniffing for files of other
  // extensions looks for "<collada" in any case among the first bytes, NUL bytes removed.
  std::string head(text.substr(0, 4096));
  head.erase(std::remove(head.begin(), head.end(), '\0'), head.end());
  std::transform(head.begin(), head.end(), head.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return head.find("<collada") != std::string::npos;
}

// Runs ColladaCheck on the Collada documents assimp may read from `path`: the file itself when it
// is a .dae or looks like Collada, each Collada document inside it when it is a zip archive (a
// .zae, or any zip: assimp's Collada reader takes zips with a .dae inside).
void CheckCollada(const std::filesystem::path& path, const std::string& where) {
  const std::string extension = Lowercase(path.extension().string());
  std::string bytes;
  {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) return;  // assimp reports it.
    bytes.resize(4096);
    bytes.resize(std::fread(bytes.data(), 1, bytes.size(), file));
    const bool zip = bytes.compare(0, 4, "PK\3\4") == 0;
    if (extension == ".dae" || extension == ".zae" || zip || ContainsColladaRoot(bytes)) {
      char chunk[1 << 16];
      size_t n = 0;
      while ((n = std::fread(chunk, 1, sizeof(chunk), file)) > 0) bytes.append(chunk, n);
    } else {
      bytes.clear();
    }
    std::fclose(file);
  }
  if (bytes.empty()) return;
  if (extension == ".zae" || bytes.compare(0, 4, "PK\3\4") == 0) {
    const bool read =
        ForEachZipEntry(bytes, where, [&](const std::string& name, const std::string& document) {
          if (document.find("<COLLADA") == std::string::npos) return;
          ColladaCheck(document, StrCat(where, ":", internal::OneLine(name.substr(0, 60)))).Run();
        });
    if (read) return;
    if (extension != ".zae" && !ContainsColladaRoot(bytes)) return;
  }
  ColladaCheck(std::move(bytes), where).Run();
}

// Debian's assimp 5.2.5 reserves a 3DS keyframe track's keys at the 32-bit count the file states
// (55 GB from a 4 KB file: found by fuzzing, docs/fuzzing.md). Check3dsTracks walks the chunk tree
// (2-byte id, 4-byte length including the 6-byte header) down to the keyframer's tracks (0xB020 to
// 0xB029: 2 flag bytes, 8 unused bytes, a 4-byte key count, then keys of at least 6 bytes each:
// 4-byte frame, 2-byte spline flags) and refuses a track whose count exceeds what its chunk can
// hold. Chunks that are too small or overrun their parent are left to assimp, which refuses them.
void Check3dsTracks(const std::filesystem::path& path, const std::string& where) {
  const std::string extension = Lowercase(path.extension().string());
  std::string bytes;
  {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) return;  // assimp reports it.
    char chunk[1 << 16];
    size_t n = std::fread(chunk, 1, 2, file);
    bytes.assign(chunk, n);
    // assimp takes a file as 3DS by its extension, or by a leading 0x4d4d or 0xc23d chunk id.
    const bool magic = bytes == "MM" || bytes == "\xc2\x3d" || bytes == "\x3d\xc2";
    if (extension != ".3ds" && extension != ".prj" && !magic) {
      std::fclose(file);
      return;
    }
    while ((n = std::fread(chunk, 1, sizeof(chunk), file)) > 0) bytes.append(chunk, n);
    std::fclose(file);
  }
  struct Range {
    size_t begin, end;
  };
  std::vector<Range> pending = {{0, bytes.size()}};
  while (!pending.empty()) {
    const Range range = pending.back();
    pending.pop_back();
    for (size_t pos = range.begin; pos + 6 <= range.end;) {
      const uint32_t id = ReadLe(bytes, pos, 2);
      const uint64_t length = ReadLe(bytes, pos + 2, 4);
      if (length < 6 || pos + length > range.end) break;
      const size_t body = pos + 6, end = pos + length;
      if (id == 0x4d4d || id == 0xc23d || id == 0x3dc2 || (id >= 0xb000 && id <= 0xb007)) {
        pending.push_back({body, end});
      } else if (id >= 0xb020 && id <= 0xb029 && end - body >= 14) {
        const uint64_t keys = ReadLe(bytes, body + 10, 4);
        if (keys * 6 > end - body - 14) {
          char name[8];
          std::snprintf(name, sizeof(name), "0x%04x", static_cast<unsigned>(id));
          throw Error::BadInput(
              where, StrCat("bad 3DS file: keyframe track chunk ", name, " at byte ", pos,
                            " states ", keys, " keys in ", length, " bytes"));
        }
      }
      pos = end;
    }
  }
}

// assimp's post-processing walks the node tree and indexes the scene's meshes from it without
// checks: a 3DS file whose importer left the root node empty aborted in PretransformVertices
// (found by fuzzing, docs/fuzzing.md: a camera named differently in the 3DS keyframer than in the
// editor has no node, and PretransformVertices asserts that every camera and light has one). The
// tree is checked first: no missing node, mesh indices in range, at most 1000 levels (the steps
// recurse) and 10^6 nodes, and a node named like every camera and light.
void CheckNodeTree(const aiScene& scene, const std::string& where) {
  auto bad = [&](std::string_view what) {
    return Error::BadInput(where, StrCat("cannot load mesh: ", what));
  };
  if (scene.mRootNode == nullptr) throw bad("the scene has no root node");
  std::vector<std::pair<const aiNode*, int>> pending = {{scene.mRootNode, 0}};
  size_t visited = 0;
  std::set<std::string, std::less<>> names;
  while (!pending.empty()) {
    const auto [node, depth] = pending.back();
    pending.pop_back();
    if (++visited > 1000000) throw bad("more than 10^6 scene nodes");
    if (depth > 1000) throw bad("scene nodes nest deeper than 1000 levels");
    if (scene.mNumCameras > 0 || scene.mNumLights > 0) names.insert(node->mName.C_Str());
    if (node->mNumMeshes > 0 && node->mMeshes == nullptr)
      throw bad("a node's mesh list is missing");
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      if (node->mMeshes[i] >= scene.mNumMeshes)
        throw bad(StrCat("a node refers to mesh ", node->mMeshes[i], " of ", scene.mNumMeshes));
    }
    if (node->mNumChildren > 0 && node->mChildren == nullptr)
      throw bad("a node's children are missing");
    for (unsigned i = 0; i < node->mNumChildren; ++i) {
      if (node->mChildren[i] == nullptr) throw bad("a scene node is missing");
      pending.emplace_back(node->mChildren[i], depth + 1);
    }
  }
  for (unsigned i = 0; i < scene.mNumCameras; ++i) {
    if (scene.mCameras == nullptr || scene.mCameras[i] == nullptr) throw bad("a camera is missing");
    if (!names.contains(scene.mCameras[i]->mName.C_Str())) {
      throw bad(StrCat("camera '", internal::OneLine(scene.mCameras[i]->mName.C_Str()),
                       "' has no scene node"));
    }
  }
  for (unsigned i = 0; i < scene.mNumLights; ++i) {
    if (scene.mLights == nullptr || scene.mLights[i] == nullptr) throw bad("a light is missing");
    if (!names.contains(scene.mLights[i]->mName.C_Str())) {
      throw bad(StrCat("light '", internal::OneLine(scene.mLights[i]->mName.C_Str()),
                       "' has no scene node"));
    }
  }
}

// assimp's glTF importers allocate a binary glTF's JSON chunk at the length its header states
// (4 GB from a 1 KB .glb: found by fuzzing, docs/fuzzing.md). CheckGlbHeader refuses a file that
// starts with the GLB magic "glTF" whose first (JSON) chunk is longer than the file. The stated
// total length is not checked: assimp-testmodels' glTF 1 BoxTextured.glb states 33 bytes more
// than it has, and loads.
void CheckGlbHeader(const std::filesystem::path& path, const std::string& where) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return;  // assimp reports it.
  std::string head(20, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), file));
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  std::fclose(file);
  if (ec || head.size() < 20 || head.compare(0, 4, "glTF") != 0) return;
  const uint64_t json_length = ReadLe(head, 12, 4);
  if (20 + json_length > size) {
    throw Error::BadInput(where, StrCat("bad binary glTF: JSON chunk of ", json_length,
                                        " bytes in a file of ", size));
  }
}

// assimp 5.2.5's glTF importers (glTF 1 and 2) take the file extension of an embedded image
// (one in a bufferView, a binary glTF's KHR_binary_glTF extension or a data URI) as
// `strchr(mimeType, '/') + 1` without checking for null, so a mimeType or data-URI media type
// without a '/' made them strcmp address 0x1 (SEGV, found by fuzzing, docs/fuzzing.md, finding
// 18). Their data-URI parser also stores the header's offsets in a (signed) char, so a header of
// 128 or more characters makes it read before the string. CheckGltfJson parses the JSON that
// assimp will parse (the file itself for a .gltf or a file starting with '{' that is not a .glb;
// a .glb's JSON chunk; up to the first NUL byte, where assimp's in-place parse stops), keeping the
// first of duplicate keys as assimp's JSON reader does, and refuses, naming the key:
//  - JSON that does not parse (glTF is UTF-8 JSON; assimp's reader does not check the UTF-8, so
//    without this a file could hide a key from this check);
//  - an image's `mimeType` (glTF 1: `extensions.KHR_binary_glTF.mimeType`) that is not empty and
//    has no '/' before its first NUL;
//  - an image's data URI whose media type is not empty and has no '/';
//  - a data URI (images and buffers) whose header, up to and with its ',', is 128 or more
//    characters long.
// Images and buffers are arrays in glTF 2 and objects keyed by id in glTF 1. Every glTF model of
// assimp-testmodels passes (core/mesh_io_test.cpp).
void CheckGltfJson(const std::filesystem::path& path, const std::string& where) {
  const std::string extension = Lowercase(path.extension().string());
  std::string text;
  {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) return;  // assimp reports it.
    char chunk[1 << 16];
    if (extension == ".glb") {
      // Magic, version, total length, JSON length, chunk type (glTF 2) or format (glTF 1), JSON.
      std::string head(20, '\0');
      head.resize(std::fread(head.data(), 1, head.size(), file));
      if (head.size() < 20 || head.compare(0, 4, "glTF") != 0) {
        std::fclose(file);
        return;  // assimp refuses it.
      }
      const uint64_t json_length = ReadLe(head, 12, 4);  // At most the file: CheckGlbHeader.
      size_t n = 0;
      while (text.size() < json_length &&
             (n = std::fread(chunk, 1, std::min<uint64_t>(sizeof(chunk), json_length - text.size()),
                             file)) > 0)
        text.append(chunk, n);
    } else {
      size_t n = std::fread(chunk, 1, sizeof(chunk), file);
      text.assign(chunk, n);
      const size_t first = text.find_first_not_of(" \t\r\n");
      if (extension != ".gltf" && (first == std::string::npos || text[first] != '{')) {
        std::fclose(file);
        return;
      }
      while ((n = std::fread(chunk, 1, sizeof(chunk), file)) > 0) text.append(chunk, n);
    }
    std::fclose(file);
  }
  text.resize(std::min(text.size(), text.find('\0')));
  // The keys seen so far of the object open at each depth (the parser reports an object's start
  // at the depth of its parent and its keys one deeper); a repeated key's value is dropped.
  std::vector<std::set<std::string, std::less<>>> keys;
  Json document;
  try {
    document = Json::parse(text, [&](int depth, Json::parse_event_t event, Json& parsed) {
      const auto level = static_cast<size_t>(depth);
      if (event == Json::parse_event_t::object_start) {
        if (keys.size() < level + 2) keys.resize(level + 2);
        keys[level + 1].clear();
      } else if (event == Json::parse_event_t::key) {
        if (keys.size() < level + 1) keys.resize(level + 1);
        return keys[level].insert(parsed.get<std::string>()).second;
      }
      return true;
    });
  } catch (const Json::exception& e) {
    std::string message = internal::OneLine(e.what());
    const size_t bracket = message.find("] ");
    if (bracket != std::string::npos) message.erase(0, bracket + 2);
    throw Error::BadInput(where, StrCat("bad glTF: ", message));
  }
  if (!document.is_object()) return;  // assimp refuses it.
  auto bad = [&](const std::string& key, std::string_view what) {
    return Error::BadInput(where, StrCat("bad glTF: ", key, ": ", what));
  };
  auto quoted = [](std::string_view value) {
    return StrCat("'", internal::OneLine(std::string(value.substr(0, 60))), "'");
  };
  auto check_mime_type = [&](const Json& object, const std::string& key) {
    const auto it = object.find("mimeType");
    if (it == object.end() || !it->is_string()) return;
    const std::string& value = it->get_ref<const std::string&>();
    const std::string_view type(value.c_str());  // assimp reads it up to the first NUL.
    if (!type.empty() && type.find('/') == std::string_view::npos)
      throw bad(key + ".mimeType", StrCat(quoted(type), " is no MIME type (no '/')"));
  };
  auto check_uri = [&](const Json& object, const std::string& key, bool image) {
    const auto it = object.find("uri");
    if (it == object.end() || !it->is_string()) return;
    const std::string_view uri(it->get_ref<const std::string&>().c_str());
    if (uri.substr(0, 5) != "data:") return;
    const size_t comma = uri.find(',', 5);
    if (comma == std::string_view::npos) return;  // assimp takes it as text/plain without data.
    if (comma + 1 > 127)
      throw bad(key + ".uri",
                StrCat("data URI header of ", comma + 1, " characters (at most 127)"));
    const std::string_view type = uri.substr(5, std::min(uri.find(';', 5), comma) - 5);
    if (image && !type.empty() && type.find('/') == std::string_view::npos)
      throw bad(key + ".uri", StrCat("data URI media type ", quoted(type), " has no '/'"));
  };
  auto for_each = [&](const char* name, auto&& check) {
    const auto it = document.find(name);
    if (it == document.end()) return;
    if (it->is_array()) {
      for (size_t i = 0; i < it->size(); ++i) {
        if ((*it)[i].is_object()) check((*it)[i], StrCat(name, "[", i, "]"));
      }
    } else if (it->is_object()) {
      for (const auto& [id, value] : it->items()) {
        if (value.is_object()) check(value, StrCat(name, ".", internal::OneLine(id)));
      }
    }
  };
  for_each("images", [&](const Json& image, const std::string& key) {
    check_mime_type(image, key);
    check_uri(image, key, true);
    const auto extensions = image.find("extensions");
    if (extensions == image.end() || !extensions->is_object()) return;
    const auto binary = extensions->find("KHR_binary_glTF");
    if (binary != extensions->end() && binary->is_object())
      check_mime_type(*binary, key + ".extensions.KHR_binary_glTF");
  });
  for_each("buffers",
           [&](const Json& buffer, const std::string& key) { check_uri(buffer, key, false); });
}

}  // namespace

TriangleMesh LoadMesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const std::string where = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error::BadInput(where, "no such file");
  if (!(options.scale > 0.0 && std::isfinite(options.scale)))
    throw Error::BadInput(where, StrCat("mesh scale must be positive, got ", options.scale));

  CheckPlyHeader(path, where);
  CheckCollada(path, where);
  Check3dsTracks(path, where);
  CheckGlbHeader(path, where);
  CheckGltfJson(path, where);
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Import first, check what the importer built, then post-process: assimp's importers do not
  // check faces, and its own post-processing crashed on a binary PLY whose faces index past its
  // vertices, and aborted on one with an empty face (found by fuzzing, docs/fuzzing.md).
  const aiScene* scene = importer.ReadFile(where, 0);
  auto refuse = [&] {
    return Error::BadInput(
        where, StrCat("cannot load mesh: ", internal::OneLine(importer.GetErrorString())));
  };
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) throw refuse();
  CheckNodeTree(*scene, where);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    if (part == nullptr) throw Error::BadInput(where, "cannot load mesh: a mesh is missing");
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      // A face without vertices trips an assertion (abort) in assimp's triangulation.
      if (face.mNumIndices == 0)
        throw Error::BadInput(where, StrCat("mesh ", m, " face ", f, " has no vertices"));
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices == nullptr || face.mIndices[k] >= part->mNumVertices)
          throw Error::BadInput(where, StrCat("mesh ", m, " face ", f, " refers to vertex ",
                                              face.mIndices == nullptr ? -1 : face.mIndices[k],
                                              " of ", part->mNumVertices));
      }
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_SortByPType | aiProcess_PreTransformVertices |
                                       aiProcess_GenSmoothNormals);
  if (scene == nullptr) throw refuse();

  TriangleMesh mesh;
  TextureLoader textures(*scene, path.parent_path(), where);
  // Materials used by some triangle mesh, renumbered densely in order of first use.
  std::map<unsigned, uint32_t> material_index;
  bool any_uvs = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    if ((part.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0 && part.HasTextureCoords(0))
      any_uvs = true;
  }
  const float scale = static_cast<float>(options.scale);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    if ((part.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0 || part.mNumFaces == 0) continue;
    const auto [it, added] =
        material_index.emplace(part.mMaterialIndex, static_cast<uint32_t>(material_index.size()));
    if (added) {
      mesh.materials.push_back(part.mMaterialIndex < scene->mNumMaterials
                                   ? ConvertMaterial(*scene->mMaterials[part.mMaterialIndex],
                                                     options.load_textures ? &textures : nullptr)
                                   : Material{});
    }
    const auto base = static_cast<uint32_t>(mesh.positions.size());
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D& p = part.mVertices[v];
      mesh.positions.emplace_back(p.x * scale, p.y * scale, p.z * scale);
      Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
      if (part.HasNormals()) {
        const aiVector3D& source = part.mNormals[v];
        const Eigen::Vector3f candidate(source.x, source.y, source.z);
        if (candidate.allFinite() && candidate.norm() > 0.0f) n = candidate.normalized();
      }
      mesh.normals.push_back(n);
      if (any_uvs) {
        mesh.uvs.push_back(part.HasTextureCoords(0) ? Eigen::Vector2f(part.mTextureCoords[0][v].x,
                                                                      part.mTextureCoords[0][v].y)
                                                    : Eigen::Vector2f::Zero());
      }
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      mesh.triangle_materials.push_back(it->second);
    }
  }
  if (mesh.triangles.empty()) throw Error::BadInput(where, "the file holds no triangles");
  if (mesh.materials.size() <= 1) mesh.triangle_materials.clear();
  mesh.Validate(where);
  return mesh;
}

void WriteMeshPly(const std::filesystem::path& path, const TriangleMesh& mesh) {
  mesh.Validate(path.string());
  const size_t n = mesh.num_vertices();
  std::string header =
      StrCat("ply\nformat binary_little_endian 1.0\ncomment written by posebench\n",
             "element vertex ", n, "\nproperty float x\nproperty float y\n", "property float z\n");
  if (!mesh.normals.empty()) header += "property float nx\nproperty float ny\nproperty float nz\n";
  if (!mesh.uvs.empty()) header += "property float s\nproperty float t\n";
  for (const auto& [name, values] : mesh.vertex_int_attributes)
    header += StrCat("property int ", name, "\n");
  for (const auto& [name, attribute] : mesh.vertex_float_attributes) {
    for (int k = 0; k < attribute.dimension; ++k) {
      header += attribute.dimension == 1 ? StrCat("property float ", name, "\n")
                                         : StrCat("property float ", name, "_", k, "\n");
    }
  }
  header += StrCat("element face ", mesh.num_triangles(),
                   "\nproperty list uchar int vertex_indices\nend_header\n");

  std::string body;
  body.reserve(n * 40 + mesh.num_triangles() * 13);
  for (size_t v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) AppendFloat(body, mesh.positions[v][k]);
    if (!mesh.normals.empty())
      for (int k = 0; k < 3; ++k) AppendFloat(body, mesh.normals[v][k]);
    if (!mesh.uvs.empty())
      for (int k = 0; k < 2; ++k) AppendFloat(body, mesh.uvs[v][k]);
    for (const auto& [name, values] : mesh.vertex_int_attributes) AppendInt(body, values[v]);
    for (const auto& [name, attribute] : mesh.vertex_float_attributes) {
      for (int k = 0; k < attribute.dimension; ++k)
        AppendFloat(body, attribute.values[v * attribute.dimension + k]);
    }
  }
  for (const auto& t : mesh.triangles) {
    body.push_back(3);
    for (uint32_t index : t) AppendInt(body, static_cast<int32_t>(index));
  }
  WriteFileAtomically(path, header + body);
}

void WriteMeshObj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  mesh.Validate(path.string());
  const std::string stem = path.stem().string();
  const bool has_materials = !mesh.materials.empty();
  std::string obj = "# written by posebench\n";
  if (has_materials) {
    std::string mtl = "# written by posebench\n";
    for (size_t i = 0; i < mesh.materials.size(); ++i) {
      const Material& material = mesh.materials[i];
      AppendFormatted(mtl, "newmtl m%zu\nKd %.6g %.6g %.6g\n", i, material.diffuse_rgb.x(),
                      material.diffuse_rgb.y(), material.diffuse_rgb.z());
      if (material.diffuse_texture != nullptr) {
        const std::string texture_name = StrCat(stem, "_", i, ".png");
        WritePng(path.parent_path() / texture_name, material.diffuse_texture->view());
        mtl += StrCat("map_Kd ", texture_name, "\n");
      }
    }
    WriteFileAtomically(path.parent_path() / (stem + ".mtl"), mtl);
    obj += StrCat("mtllib ", stem, ".mtl\n");
  }
  for (const auto& p : mesh.positions)
    AppendFormatted(obj, "v %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
  for (const auto& n : mesh.normals)
    AppendFormatted(obj, "vn %.9g %.9g %.9g\n", n.x(), n.y(), n.z());
  for (const auto& uv : mesh.uvs) AppendFormatted(obj, "vt %.9g %.9g\n", uv.x(), uv.y());
  const bool has_normals = !mesh.normals.empty();
  const bool has_uvs = !mesh.uvs.empty();
  uint32_t current_material = UINT32_MAX;
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (has_materials) {
      const uint32_t material = mesh.triangle_materials.empty() ? 0 : mesh.triangle_materials[f];
      if (material != current_material) {
        AppendFormatted(obj, "usemtl m%u\n", material);
        current_material = material;
      }
    }
    obj += 'f';
    for (uint32_t index : mesh.triangles[f]) {
      const uint32_t i = index + 1;  // OBJ indices start at 1.
      if (has_uvs && has_normals) {
        AppendFormatted(obj, " %u/%u/%u", i, i, i);
      } else if (has_uvs) {
        AppendFormatted(obj, " %u/%u", i, i);
      } else if (has_normals) {
        AppendFormatted(obj, " %u//%u", i, i);
      } else {
        AppendFormatted(obj, " %u", i);
      }
    }
    obj += '\n';
  }
  WriteFileAtomically(path, obj);
}

}  // namespace posebench::core
