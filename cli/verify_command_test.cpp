// `posebench verify DIR` through the real binary. The contract: exit 0 on a freshly
// generated dataset, 1 after one byte of one file is changed, naming that file; missing, extra
// and corrupt files reported by name; 2 when DIR is not a folder.
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/file.h"
#include "core/json.h"
#include "core/rng.h"
#include "core/strings.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::Quote;
using testing::RunPosebenchCommand;

std::string Config(const std::string& name) {
  return std::string(POSEBENCH_SOURCE_DIR) + "/scenes/configs/" + name;
}

// Flips one bit of the byte at `offset`; returns the original contents.
std::string ChangeOneByte(const fs::path& path, size_t offset) {
  const std::string original = core::ReadFileToString(path);
  std::string changed = original;
  changed[offset] = static_cast<char>(changed[offset] ^ 0x01);
  core::WriteFileAtomically(path, changed);
  return original;
}

// One file of each kind changed in one byte (manifest.json at several offsets): verify exits 1
// and names it; restored, verify exits 0 again.
void ExpectEveryOneByteChangeIsFound(const fs::path& dir, int manifest_offsets) {
  const auto fresh = RunPosebenchCommand("verify " + Quote(dir));
  ASSERT_EQ(fresh.exit_code, 0) << fresh.output << fresh.error;
  EXPECT_THAT(fresh.output, HasSubstr("files checked, intact"));

  std::vector<std::pair<std::string, size_t>> changes;
  core::Rng rng(8);
  const core::Json manifest = core::ReadJsonFile(dir / "manifest.json");
  // One file of each kind: per folder and extension (a BOP dataset has dozens of masks).
  std::set<std::string> kinds;
  for (const auto& [path, sha] : manifest.at("files").items()) {
    const fs::path p(path);
    if (!kinds.insert(p.parent_path().string() + "|" + p.extension().string()).second) continue;
    const auto size = static_cast<uint32_t>(fs::file_size(dir / path));
    if (size > 0) changes.emplace_back(path, rng.UniformInt(size));
  }
  const auto manifest_size = static_cast<uint32_t>(fs::file_size(dir / "manifest.json"));
  changes.emplace_back("manifest.json", 0);
  changes.emplace_back("manifest.json", manifest_size - 1);  // The final newline.
  for (int i = 0; i < manifest_offsets; ++i)
    changes.emplace_back("manifest.json", rng.UniformInt(manifest_size));

  for (const auto& [path, offset] : changes) {
    const std::string original = ChangeOneByte(dir / path, offset);
    const auto result = RunPosebenchCommand("verify " + Quote(dir));
    EXPECT_EQ(result.exit_code, 1) << path << " byte " << offset << ":\n" << result.output;
    EXPECT_THAT(result.output + result.error, HasSubstr("corrupt: " + path))
        << path << " byte " << offset;
    EXPECT_THAT(result.output, HasSubstr("NOT intact"));
    core::WriteFileAtomically(dir / path, original);
  }
  EXPECT_EQ(RunPosebenchCommand("verify " + Quote(dir)).exit_code, 0);
}

TEST(Verify, FreshDatasetExitsZeroAndOneChangedByteExitsOneNamingTheFile) {
  const core::ScopedTempDir temp;
  const fs::path out = temp.path() / "pairs";
  ASSERT_EQ(RunPosebenchCommand(core::StrCat("--quiet generate ",
                                             Quote(Config("skeleton_pairs_quick.yaml")),
                                             " --frames 3 --out ", Quote(out)))
                .exit_code,
            0);
  ExpectEveryOneByteChangeIsFound(out, 8);
}

TEST(Verify, BopObjectDatasetExitsZeroAndOneChangedByteExitsOneNamingTheFile) {
  const core::ScopedTempDir temp;
  const fs::path out = temp.path() / "bop";
  const auto generated =
      RunPosebenchCommand(core::StrCat("--quiet generate ", Quote(Config("object_rgbd_quick.yaml")),
                                       " --frames 1 --out ", Quote(out)));
  ASSERT_EQ(generated.exit_code, 0) << generated.error;
  ExpectEveryOneByteChangeIsFound(out, 2);
}

TEST(Verify, ReportsMissingAndExtraFilesByNameAndABadFolder) {
  const core::ScopedTempDir temp;
  const fs::path out = temp.path() / "pairs";
  ASSERT_EQ(RunPosebenchCommand(core::StrCat("--quiet generate ",
                                             Quote(Config("skeleton_pairs_quick.yaml")),
                                             " --frames 2 --out ", Quote(out)))
                .exit_code,
            0);
  const std::string frame = core::ReadFileToString(out / "frames/000001.json");

  fs::remove(out / "frames/000001.json");
  auto result = RunPosebenchCommand("verify " + Quote(out));
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.output, HasSubstr("missing: frames/000001.json"));
  core::WriteFileAtomically(out / "frames/000001.json", frame);

  core::WriteFileAtomically(out / "frames/notes.txt", "not part of the dataset");
  result = RunPosebenchCommand("verify " + Quote(out));
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.output, HasSubstr("extra: frames/notes.txt"));
  EXPECT_THAT(result.output, Not(HasSubstr("missing:")));
  fs::remove(out / "frames/notes.txt");
  EXPECT_EQ(RunPosebenchCommand("verify " + Quote(out)).exit_code, 0);

  // Bookkeeping (.posebench/) is not data: an extra file there is not reported.
  core::WriteFileAtomically(out / ".posebench" / "scratch", "x");
  EXPECT_EQ(RunPosebenchCommand("verify " + Quote(out)).exit_code, 0);

  const std::string manifest = core::ReadFileToString(out / "manifest.json");
  fs::remove(out / "manifest.json");
  result = RunPosebenchCommand("verify " + Quote(out));
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.output, HasSubstr("missing: manifest.json"));
  core::WriteFileAtomically(out / "manifest.json", manifest);
  EXPECT_EQ(RunPosebenchCommand("verify " + Quote(out)).exit_code, 0);

  result = RunPosebenchCommand("verify " + Quote(temp.path() / "absent"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.error, HasSubstr((temp.path() / "absent").string()));
  EXPECT_EQ(std::count(result.error.begin(), result.error.end(), '\n'), 1) << result.error;
}

}  // namespace
}  // namespace posebench::cli
