#include "core/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::core {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

constexpr const char* kScene = R"(
seed: 7
frames: 100
camera:
  width: 320
  fx: 285.5
  backend: embree
objects:
  - name: bunny
    scale: 0.2
  - name: cat
sizes: [1, 2, 3]
)";

TEST(ConfigNode, ReadsValuesWithDefaultsAndDottedPaths) {
  const ConfigNode config = ParseYamlConfig(kScene, "scene.yaml");
  EXPECT_EQ(config.Get<int>("seed", 0), 7);
  EXPECT_EQ(config.Get<int>("absent", 42), 42);
  EXPECT_EQ(config.Get<int>("camera.width", 0), 320);
  EXPECT_DOUBLE_EQ(config.Child("camera").Required<double>("fx"), 285.5);
  EXPECT_EQ(config.GetChoice("camera.backend", "embree", {"embree", "osmesa", "egl"}), "embree");
  EXPECT_EQ(config.Get<std::vector<int>>("sizes", {}), (std::vector<int>{1, 2, 3}));
  const auto objects = config.Sequence("objects");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].Required<std::string>("name"), "bunny");
  EXPECT_DOUBLE_EQ(objects[1].Get<double>("scale", 1.0), 1.0);
  EXPECT_EQ(objects[1].Get<std::string>("name", ""), "cat");
  EXPECT_EQ(objects[1].path(), "objects[1]");
  EXPECT_EQ(config.GetInRange<int64_t>("frames", 1, 1, 1000), 100);
  config.Get<double>("objects[0].scale", 0.0);  // Not a valid path form; reads nothing.
  objects[0].Get<double>("scale", 1.0);
  config.RejectUnknownKeys();  // Everything was read.
}

TEST(ConfigNode, UnknownKeyFailsNamingTheKeyAndLine) {
  const ConfigNode config = ParseYamlConfig("width: 320\nwidht: 640\n", "typo.yaml");
  config.Get<int>("width", 0);
  const std::string message = ErrorOf([&] { config.RejectUnknownKeys(); });
  EXPECT_THAT(message, HasSubstr("typo.yaml: widht: unknown key"));
  EXPECT_THAT(message, HasSubstr("line 2"));
}

TEST(ConfigNode, UnknownNestedKeysAreFoundInMapsAndLists) {
  {
    const ConfigNode config = ParseYamlConfig(kScene, "scene.yaml");
    for (const char* key : {"seed", "frames", "camera.width", "camera.backend"})
      config.Get<std::string>(key, "");
    config.Get<std::vector<int>>("sizes", {});
    for (const auto& object : config.Sequence("objects")) {
      object.Get<std::string>("name", "");
      object.Get<double>("scale", 1.0);
    }
    EXPECT_THAT(ErrorOf([&] { config.RejectUnknownKeys(); }),
                HasSubstr("scene.yaml: camera.fx: unknown key"));
  }
  {
    const ConfigNode config = ParseYamlConfig(kScene, "scene.yaml");
    for (const char* key : {"seed", "frames", "camera.width", "camera.fx", "camera.backend"})
      config.Get<std::string>(key, "");
    config.Get<std::vector<int>>("sizes", {});
    for (const auto& object : config.Sequence("objects")) object.Get<std::string>("name", "");
    EXPECT_THAT(ErrorOf([&] { config.RejectUnknownKeys(); }),
                HasSubstr("scene.yaml: objects[0].scale: unknown key"));
  }
}

TEST(ConfigNode, WrongTypesAndRangesNameTheKey) {
  const ConfigNode config =
      ParseYamlConfig("width: wide\nfx: -3\nratio: .nan\nname: [a]\nflag: maybe\n", "bad.yaml");
  EXPECT_THAT(ErrorOf([&] { config.Get<int>("width", 0); }),
              HasSubstr("bad.yaml: width: expected an integer, got 'wide'"));
  EXPECT_THAT(ErrorOf([&] { config.GetInRange<double>("fx", 1.0, 0.0, 1e4); }),
              HasSubstr("bad.yaml: fx: must be in"));
  EXPECT_THAT(ErrorOf([&] { config.Get<uint32_t>("fx", 0); }), HasSubstr("non-negative integer"));
  EXPECT_THAT(ErrorOf([&] { config.Get<double>("ratio", 0.0); }),
              HasSubstr("bad.yaml: ratio: expected a finite number"));
  EXPECT_THAT(ErrorOf([&] { config.Get<std::string>("name", ""); }), HasSubstr("got a list"));
  EXPECT_THAT(ErrorOf([&] { config.Get<bool>("flag", false); }), HasSubstr("bad.yaml: flag"));
  EXPECT_THAT(ErrorOf([&] { config.Required<int>("missing"); }),
              HasSubstr("bad.yaml: missing: required key is missing"));
  EXPECT_THAT(ErrorOf([&] { config.Child("width"); }), HasSubstr("expected a mapping"));
  EXPECT_THAT(ErrorOf([&] {
                config.GetChoice("width", "a", {"a", "b"});
              }),
              HasSubstr("must be one of a, b"));
}

TEST(LoadYamlConfig, DuplicateKeysAndSyntaxErrorsNameTheFile) {
  ScopedTempDir dir;
  WriteFileAtomically(dir / "dup.yaml", "a: 1\nb:\n  c: 2\n  c: 3\n");
  EXPECT_THAT(ErrorOf([&] { LoadYamlConfig(dir / "dup.yaml"); }),
              HasSubstr("dup.yaml: b.c: duplicate key (line 4)"));
  WriteFileAtomically(dir / "syntax.yaml", "a: [1, 2\nb: 3\n");
  EXPECT_THAT(ErrorOf([&] { LoadYamlConfig(dir / "syntax.yaml"); }),
              HasSubstr("syntax.yaml: YAML syntax error"));
  WriteFileAtomically(dir / "list.yaml", "- a\n- b\n");
  EXPECT_THAT(ErrorOf([&] { LoadYamlConfig(dir / "list.yaml"); }),
              HasSubstr("list.yaml: expected a mapping"));
  EXPECT_THAT(ErrorOf([&] { LoadYamlConfig(dir / "absent.yaml"); }), HasSubstr("absent.yaml"));
  WriteFileAtomically(dir / "empty.yaml", "");
  EXPECT_EQ(LoadYamlConfig(dir / "empty.yaml").Get<int>("x", 5), 5);
}

}  // namespace
}  // namespace posebench::core
