#include "core/file.h"

#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/temp_dir.h"

namespace posebench::core {
namespace {

size_t CountFiles(const std::filesystem::path& folder) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder)) ++n;
  return n;
}

TEST(WriteFileAtomically, ReplacesTheFile) {
  ScopedTempDir dir;
  WriteFileAtomically(dir / "a.txt", "old");
  WriteFileAtomically(dir / "a.txt", "new contents");
  EXPECT_EQ(ReadFileToString(dir / "a.txt"), "new contents");
  EXPECT_EQ(CountFiles(dir.path()), 1u);
}

TEST(WriteFileAtomically, AWriterThatThrowsHalfwayLeavesTheOldFileAndNoTemporary) {
  ScopedTempDir dir;
  WriteFileAtomically(dir / "data.bin", "the old, complete file");
  EXPECT_THROW(WriteFileAtomically(dir / "data.bin",
                                   [](std::ostream& out) {
                                     out << "half of the new fi";
                                     out.flush();
                                     throw std::runtime_error("interrupted");
                                   }),
               std::runtime_error);
  EXPECT_EQ(ReadFileToString(dir / "data.bin"), "the old, complete file");
  EXPECT_EQ(CountFiles(dir.path()), 1u) << "a temporary file was left behind";
}

TEST(AtomicOutputFile, UncommittedFileIsRemovedAndTargetUntouched) {
  ScopedTempDir dir;
  std::filesystem::path temp;
  {
    AtomicOutputFile file(dir / "out.exr");
    temp = file.temp_path();
    EXPECT_TRUE(std::filesystem::exists(temp));
    EXPECT_TRUE(IsTemporaryFileName(temp.filename().string()));
    EXPECT_EQ(temp.parent_path(), dir.path());
  }
  EXPECT_FALSE(std::filesystem::exists(temp));
  EXPECT_FALSE(std::filesystem::exists(dir / "out.exr"));
  EXPECT_FALSE(IsTemporaryFileName("out.exr"));
}

TEST(WriteFileAtomically, MissingFolderIsABadInputNamingThePath) {
  ScopedTempDir dir;
  try {
    WriteFileAtomically(dir / "no" / "such" / "folder.txt", "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("folder.txt"), std::string::npos) << e.what();
  }
}

TEST(ReadFileToString, MissingFileIsABadInputNamingIt) {
  try {
    ReadFileToString("/nonexistent/posebench.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/posebench.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace posebench::core
