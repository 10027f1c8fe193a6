#include "core/sha256.h"

#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::core {
namespace {

TEST(Sha256, MatchesTheFips180Examples) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, FileDigestEqualsTheDigestOfItsBytes) {
  ScopedTempDir dir;
  std::string bytes(200000, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7 + 3);
  WriteFileAtomically(dir / "blob.bin", bytes);
  EXPECT_EQ(Sha256HexOfFile(dir / "blob.bin"), Sha256Hex(bytes));
  EXPECT_THROW(Sha256HexOfFile(dir / "missing.bin"), Error);
}

}  // namespace
}  // namespace posebench::core
