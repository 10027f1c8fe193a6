#include "core/internal/assimp_guards.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <set>
#include <system_error>
#include <utility>
#include <vector>

#include <assimp/scene.h>

#include "core/error.h"
#include "core/internal/ascii_lowercase.h"
#include "core/internal/collada_guard.h"
#include "core/internal/one_line.h"
#include "core/json.h"

namespace posebench::core::internal {

GuardedFile::GuardedFile(const std::filesystem::path& path)
    : path_(path), extension_(AsciiLowercase(path.extension().string())) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec) size_ = size;
  file_ = std::fopen(path.c_str(), "rb");
  Head();
}

GuardedFile::~GuardedFile() {
  if (file_ != nullptr) std::fclose(file_);
}

std::string_view GuardedFile::Prefix(size_t n) {
  char chunk[1 << 16];
  while (bytes_.size() < n && !at_end_ && file_ != nullptr) {
    const size_t got = std::fread(chunk, 1, std::min(sizeof(chunk), n - bytes_.size()), file_);
    bytes_.append(chunk, got);
    at_end_ = got == 0;
  }
  return std::string_view(bytes_).substr(0, n);
}

namespace {

// Debian's assimp 5.2.5 loops forever on PLY files with a malformed header (one that never ends,
// or an unreadable element or property line: found by fuzzing, docs/fuzzing.md). assimp picks the
// PLY importer by extension or by a leading "ply" line, so such files get their header checked
// first: printable ASCII, format / element / property lines as the PLY grammar has them, at most
// one vertex element and one face or tristrips element, and an end_header within 1 MiB.
void CheckPlyHeader(GuardedFile& file, const std::string& where) {
  // The first 4 bytes decide; only PLY files have their first MiB read (not allocated up front:
  // a zero-filled MiB per call was most of mesh_io_fuzz's time under AddressSanitizer).
  constexpr size_t kMaxHeader = size_t{1} << 20;
  const std::string_view magic = file.Head().substr(0, 4);
  const bool ply_content =
      magic.size() >= 4 && magic.substr(0, 3) == "ply" && (magic[3] == '\n' || magic[3] == '\r');
  if (file.extension() != ".ply" && !ply_content) return;
  const std::string_view head = file.Prefix(kMaxHeader);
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
    std::string text(head.substr(pos, end - pos));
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
      const std::string kind = AsciiLowercase(t[1]);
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
    throw bad(line, StrCat("unexpected line '", OneLine(text.substr(0, 60)), "'"));
  }
}

// Debian's assimp 5.2.5 reserves a 3DS keyframe track's keys at the 32-bit count the file states
// (55 GB from a 4 KB file: found by fuzzing, docs/fuzzing.md). Check3dsTracks walks the chunk tree
// (2-byte id, 4-byte length including the 6-byte header) down to the keyframer's tracks (0xB020 to
// 0xB029: 2 flag bytes, 8 unused bytes, a 4-byte key count, then keys of at least 6 bytes each:
// 4-byte frame, 2-byte spline flags) and refuses a track whose count exceeds what its chunk can
// hold. Chunks that are too small or overrun their parent are left to assimp, which refuses them.
void Check3dsTracks(GuardedFile& file, const std::string& where) {
  const std::string& extension = file.extension();
  // assimp takes a file as 3DS by its extension, or by a leading 0x4d4d or 0xc23d chunk id.
  const std::string_view first_id = file.Head().substr(0, 2);
  const bool magic = first_id == "MM" || first_id == "\xc2\x3d" || first_id == "\x3d\xc2";
  if (extension != ".3ds" && extension != ".prj" && !magic) return;
  const std::string_view bytes = file.All();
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

// assimp's glTF importers allocate a binary glTF's JSON chunk at the length its header states
// (4 GB from a 1 KB .glb: found by fuzzing, docs/fuzzing.md). CheckGlbHeader refuses a file that
// starts with the GLB magic "glTF" whose first (JSON) chunk is longer than the file. The stated
// total length is not checked: assimp-testmodels' glTF 1 BoxTextured.glb states 33 bytes more
// than it has, and loads.
void CheckGlbHeader(GuardedFile& file, const std::string& where) {
  const std::string_view head = file.Head().substr(0, 20);
  if (!file.size() || head.size() < 20 || head.substr(0, 4) != "glTF") return;
  const uintmax_t size = *file.size();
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
void CheckGltfJson(GuardedFile& file, const std::string& where) {
  const std::string& extension = file.extension();
  std::string_view text;
  if (extension == ".glb") {
    // Magic, version, total length, JSON length, chunk type (glTF 2) or format (glTF 1), JSON.
    const std::string_view head = file.Head().substr(0, 20);
    if (head.size() < 20 || head.substr(0, 4) != "glTF") return;  // assimp refuses it.
    const uint64_t json_length = ReadLe(head, 12, 4);  // At most the file: CheckGlbHeader.
    text = file.Prefix(20 + json_length).substr(20);
  } else {
    const std::string_view start = file.Prefix(size_t{1} << 16);
    const size_t first = start.find_first_not_of(" \t\r\n");
    if (extension != ".gltf" && (first == std::string_view::npos || start[first] != '{')) return;
    text = file.All();
  }
  text = text.substr(0, text.find('\0'));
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
    std::string message = OneLine(e.what());
    const size_t bracket = message.find("] ");
    if (bracket != std::string::npos) message.erase(0, bracket + 2);
    throw Error::BadInput(where, StrCat("bad glTF: ", message));
  }
  if (!document.is_object()) return;  // assimp refuses it.
  auto bad = [&](const std::string& key, std::string_view what) {
    return Error::BadInput(where, StrCat("bad glTF: ", key, ": ", what));
  };
  auto quoted = [](std::string_view value) {
    return StrCat("'", OneLine(std::string(value.substr(0, 60))), "'");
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
        if (value.is_object()) check(value, StrCat(name, ".", OneLine(id)));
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
      throw bad(
          StrCat("camera '", OneLine(scene.mCameras[i]->mName.C_Str()), "' has no scene node"));
    }
  }
  for (unsigned i = 0; i < scene.mNumLights; ++i) {
    if (scene.mLights == nullptr || scene.mLights[i] == nullptr) throw bad("a light is missing");
    if (!names.contains(scene.mLights[i]->mName.C_Str())) {
      throw bad(StrCat("light '", OneLine(scene.mLights[i]->mName.C_Str()), "' has no scene node"));
    }
  }
}

// assimp's importers do not check faces, and its own post-processing crashed on a binary PLY whose
// faces index past its vertices, and aborted on one with an empty face (found by fuzzing,
// docs/fuzzing.md).
void CheckFaces(const aiScene& scene, const std::string& where) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* part = scene.mMeshes[m];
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
}

}  // namespace

void CheckAssimpInput(GuardedFile& file, const std::string& where) {
  if (!file.is_open()) return;  // assimp reports it.
  CheckPlyHeader(file, where);
  CheckCollada(file, where);
  Check3dsTracks(file, where);
  CheckGlbHeader(file, where);
  CheckGltfJson(file, where);
}

void CheckImportedScene(const aiScene& scene, const std::string& where) {
  CheckNodeTree(scene, where);
  CheckFaces(scene, where);
}

}  // namespace posebench::core::internal
