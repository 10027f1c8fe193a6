// SHA-256 digests (OpenSSL's libcrypto) as lowercase hex, for dataset manifests and verification.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace posebench::core {

// The 64-character lowercase hex SHA-256 of `bytes`.
std::string Sha256Hex(std::string_view bytes);
// The SHA-256 of a file's contents, read in chunks; throws a bad-input Error naming an unreadable
// file.
std::string Sha256HexOfFile(const std::filesystem::path& path);

}  // namespace posebench::core
