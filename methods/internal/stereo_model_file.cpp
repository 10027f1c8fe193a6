#include "methods/internal/stereo_model_file.h"

#include <cstring>

#include "core/error.h"
#include "core/file.h"
#include "core/sha256.h"
#include "core/strings.h"

namespace posebench::methods::internal {
namespace {

constexpr std::string_view kMagic = "PBBUNDLE";
constexpr size_t kChecksumSize = 64;  // SHA-256, hex.

template <typename T>
void Put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// Reads little-endian-as-written values from a byte range, refusing to run past its end.
class Reader {
 public:
  Reader(std::string_view bytes, std::string_view where) : bytes_(bytes), where_(where) {}
  template <typename T>
  T Get() {
    T value;
    std::memcpy(&value, Take(sizeof(T)).data(), sizeof(T));
    return value;
  }
  std::string_view Take(uint64_t size) {
    if (size > bytes_.size() - pos_) throw core::Error::BadInput(where_, "truncated model bundle");
    const std::string_view out = bytes_.substr(pos_, size);
    pos_ += size;
    return out;
  }
  bool done() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  std::string_view where_;
  size_t pos_ = 0;
};

}  // namespace

void WriteModelBundle(const std::filesystem::path& path, const ModelBundle& bundle) {
  std::string out(kMagic);
  Put<uint32_t>(out, kModelBundleVersion);
  const std::string header = bundle.header.dump();
  Put<uint64_t>(out, header.size());
  out += header;
  Put<uint32_t>(out, static_cast<uint32_t>(bundle.forests.size()));
  for (const forest::RawModel& model : bundle.forests) {
    const std::string bytes = forest::EncodeModel(model);
    Put<uint64_t>(out, bytes.size());
    out += bytes;
  }
  out += core::Sha256Hex(out);
  core::WriteFileAtomically(path, out);
}

ModelBundle ReadModelBundle(const std::filesystem::path& path, std::string_view format,
                            std::string_view method, int version) {
  const std::string where = path.string();
  const std::string bytes = core::ReadFileToString(path);
  if (bytes.size() < kMagic.size() + kChecksumSize ||
      std::string_view(bytes).substr(0, kMagic.size()) != kMagic)
    throw core::Error::BadInput(where, core::StrCat("not a ", method, " model (no model bundle)"));
  const std::string_view body = std::string_view(bytes).substr(0, bytes.size() - kChecksumSize);
  if (core::Sha256Hex(body) != std::string_view(bytes).substr(body.size()))
    throw core::Error::BadInput(where, "model bundle checksum mismatch (damaged file)");
  Reader reader(body.substr(kMagic.size()), where);
  if (reader.Get<uint32_t>() != kModelBundleVersion)
    throw core::Error::BadInput(where, "unsupported model bundle version");
  ModelBundle bundle;
  bundle.header = core::ParseJson(reader.Take(reader.Get<uint64_t>()), where);
  if (!bundle.header.is_object() || bundle.header.value("format", "") != format)
    throw core::Error::BadInput(
        where, core::StrCat("not a ", method, " model (format ",
                            bundle.header.is_object() ? bundle.header.value("format", "?") : "?",
                            ", expected ", format, ")"));
  if (bundle.header.value("version", 0) != version)
    throw core::Error::BadInput(
        where, core::StrCat(method, " model version ", bundle.header.value("version", 0),
                            ", expected ", version));
  const auto count = reader.Get<uint32_t>();
  for (uint32_t i = 0; i < count; ++i) {
    const auto size = reader.Get<uint64_t>();
    bundle.forests.push_back(
        forest::DecodeModel(reader.Take(size), core::StrCat(where, ": forest ", i)));
  }
  if (!reader.done()) throw core::Error::BadInput(where, "trailing bytes in model bundle");
  return bundle;
}

}  // namespace posebench::methods::internal
