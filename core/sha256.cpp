#include "core/sha256.h"

#include <array>
#include <fstream>
#include <memory>

#include <openssl/evp.h>

#include "core/error.h"

namespace posebench::core {
namespace {

struct DigestContext {
  DigestContext() : context(EVP_MD_CTX_new()) {
    if (context == nullptr || EVP_DigestInit_ex(context, EVP_sha256(), nullptr) != 1) {
      throw Error::Internal("SHA-256: cannot initialise OpenSSL digest");
    }
  }
  ~DigestContext() { EVP_MD_CTX_free(context); }
  DigestContext(const DigestContext&) = delete;
  DigestContext& operator=(const DigestContext&) = delete;

  void Update(const void* data, size_t size) {
    if (EVP_DigestUpdate(context, data, size) != 1)
      throw Error::Internal("SHA-256: digest update failed");
  }
  std::string FinishHex() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int length = 0;
    if (EVP_DigestFinal_ex(context, digest.data(), &length) != 1)
      throw Error::Internal("SHA-256: digest failed");
    static constexpr char kHex[] = "0123456789abcdef";
    std::string hex;
    hex.reserve(2 * length);
    for (unsigned int i = 0; i < length; ++i) {
      hex.push_back(kHex[digest[i] >> 4]);
      hex.push_back(kHex[digest[i] & 15]);
    }
    return hex;
  }

  EVP_MD_CTX* context;
};

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  DigestContext digest;
  digest.Update(bytes.data(), bytes.size());
  return digest.FinishHex();
}

std::string Sha256HexOfFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error::BadInput(path.string(), "cannot open for reading");
  DigestContext digest;
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), buffer.size());
    if (in.gcount() > 0) digest.Update(buffer.data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw Error::BadInput(path.string(), "read failed");
  return digest.FinishHex();
}

}  // namespace posebench::core
