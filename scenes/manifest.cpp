#include "scenes/manifest.h"

#include <cstdio>

#include "core/error.h"
#include "core/file.h"
#include "core/sha256.h"

namespace posebench::scenes {

core::Json ManifestToJson(const Manifest& m) {
  core::Json files = core::Json::object();
  for (const auto& [path, sha] : m.files) files[path] = sha;
  core::Json json = {{"format", "posebench.dataset"},
                     {"format_version", kManifestFormatVersion},
                     {"kind", m.kind},
                     {"frames", m.frames},
                     {"seed", m.seed},
                     {"posebench_version", m.posebench_version},
                     {"commit", m.commit},
                     {"complete", m.complete},
                     {"frames_done", m.frames_done},
                     {"config_sha256", m.config_sha256},
                     {"files", files}};
  if (m.shard) json["shard"] = {{"index", m.shard->index}, {"count", m.shard->count}};
  return json;
}

Manifest ManifestFromJson(const core::Json& json, std::string_view where) {
  auto need = [&](const char* key) -> const core::Json& {
    const auto it = json.find(key);
    if (it == json.end())
      throw core::Error::BadInput(where, core::StrCat("missing key '", key, "'"));
    return *it;
  };
  auto bad = [&](const char* key, const char* what) {
    return core::Error::BadInput(core::StrCat(where, ": ", key), what);
  };
  if (!json.is_object()) throw core::Error::BadInput(where, "not a JSON object");
  if (need("format") != "posebench.dataset") throw bad("format", "is not posebench.dataset");
  if (!need("format_version").is_number_integer() ||
      need("format_version").get<int>() != kManifestFormatVersion) {
    throw bad("format_version", "is not a version this posebench reads");
  }
  Manifest m;
  if (!need("kind").is_string()) throw bad("kind", "must be a string");
  m.kind = need("kind").get<std::string>();
  if (!need("frames").is_number_integer() || need("frames").get<int64_t>() < 0)
    throw bad("frames", "must be a count");
  m.frames = need("frames").get<int64_t>();
  if (!need("seed").is_number_unsigned() && !need("seed").is_number_integer())
    throw bad("seed", "must be an integer");
  m.seed = need("seed").get<uint64_t>();
  m.posebench_version = need("posebench_version").get<std::string>();
  m.commit = need("commit").get<std::string>();
  if (!need("complete").is_boolean()) throw bad("complete", "must be true or false");
  m.complete = need("complete").get<bool>();
  m.frames_done = need("frames_done").get<int64_t>();
  m.config_sha256 = need("config_sha256").get<std::string>();
  if (const auto shard = json.find("shard"); shard != json.end()) {
    m.shard = Shard{shard->at("index").get<int>(), shard->at("count").get<int>()};
  }
  const core::Json& files = need("files");
  if (!files.is_object()) throw bad("files", "must be an object of path -> SHA-256");
  for (const auto& [path, sha] : files.items()) {
    if (!sha.is_string() || sha.get<std::string>().size() != 64)
      throw bad("files", "holds an entry that is not a SHA-256");
    m.files[path] = sha.get<std::string>();
  }
  return m;
}

Manifest ReadManifest(const std::filesystem::path& dataset_dir) {
  const std::filesystem::path path = dataset_dir / kManifestFile;
  try {
    return ManifestFromJson(core::ReadJsonFile(path), path.string());
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(path.string(), e.what());
  }
}

namespace {

constexpr const char* kSelfHashKey = "manifest_sha256";

std::string JsonText(const core::Json& json) {
  return json.dump(2) + "\n";
}

}  // namespace

std::string ManifestText(const Manifest& manifest) {
  core::Json json = ManifestToJson(manifest);
  const std::string digest = core::Sha256Hex(JsonText(json));
  json[kSelfHashKey] = digest;
  return JsonText(json);
}

std::string ManifestIntegrityProblem(std::string_view text) {
  core::Json json;
  try {
    json = core::Json::parse(text);
  } catch (const core::Json::exception&) {
    return "is not valid JSON";
  }
  if (!json.is_object() || !json.contains(kSelfHashKey) || !json[kSelfHashKey].is_string())
    return core::StrCat("has no ", kSelfHashKey);
  // Re-serialising gives the same bytes only if no whitespace or formatting changed ...
  if (JsonText(json) != text) return "is not in the form posebench writes (bytes changed)";
  // ... and the digest covers every key and value.
  const std::string digest = json[kSelfHashKey].get<std::string>();
  json.erase(kSelfHashKey);
  if (core::Sha256Hex(JsonText(json)) != digest)
    return core::StrCat(kSelfHashKey, " does not match its contents");
  return "";
}

void WriteManifest(const std::filesystem::path& dataset_dir, const Manifest& manifest) {
  core::WriteFileAtomically(dataset_dir / kManifestFile, ManifestText(manifest));
}

std::filesystem::path FrameRecordPath(const std::filesystem::path& dataset_dir, int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%08lld.json", static_cast<long long>(frame));
  return dataset_dir / kBookkeepingFolder / "frames" / name;
}

}  // namespace posebench::scenes
