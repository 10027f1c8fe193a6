#include "core/data_paths.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::core {
namespace {

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(DataPaths, EnvironmentFoldersComeFirst) {
  ScopedTempDir dir;
  std::filesystem::create_directories(dir / "BVH");
  WriteFileAtomically(dir / "BVH" / "01_01.bvh", "HIERARCHY\n");
  ScopedEnv env("POSEBENCH_DATA_PATH", "/nonexistent:" + dir.path().string());
  const auto path = FindDataFile(GetDataFile("bvh_01_01"));
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(*path, dir / "BVH" / "01_01.bvh");
  EXPECT_EQ(DataSearchPath("assimp-testmodels").back(), "/usr/share/assimp/models");
}

TEST(DataPaths, MissingFileErrorNamesTheDebianPackage) {
  ScopedEnv env("POSEBENCH_DATA_PATH", "/nonexistent");
  const DataFile file{"absent", "assimp-testmodels", "Collada/not-shipped.zae", "a test model"};
  try {
    RequireDataFile(file);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("Collada/not-shipped.zae: a test model not found", 0), 0u) << message;
    EXPECT_NE(message.find("/nonexistent"), std::string::npos) << message;
    EXPECT_NE(message.find("install the Debian package assimp-testmodels"), std::string::npos)
        << message;
  }
}

TEST(DataPaths, EveryKnownFileHasAPackageFolder) {
  for (const auto& file : KnownDataFiles()) {
    EXPECT_FALSE(DataSearchPath(file.package).empty()) << file.id;
  }
  EXPECT_THROW(GetDataFile("no-such-id"), Error);
}

}  // namespace
}  // namespace posebench::core
