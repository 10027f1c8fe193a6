#include "core/json_params.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench::core {
namespace {

std::string ErrorOf(const Json& params, void (*read)(const JsonParams&)) {
  try {
    const JsonParams reader(params, "params");
    read(reader);
    reader.RejectUnknownKeys();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    return e.what();
  }
  return "";
}

TEST(JsonParams, ReadsDottedKeysWithDefaultsAndRanges) {
  const Json params = {{"trees", 3}, {"grid", {{"steps", {0.5, 1.0}}, {"on", true}}}};
  const JsonParams reader(params, "params");
  EXPECT_EQ(reader.GetInRange<int>("trees", 1, 1, 10), 3);
  EXPECT_EQ(reader.Get<int>("depth", 20), 20);
  EXPECT_EQ(reader.Get<std::vector<double>>("grid.steps", {}), (std::vector<double>{0.5, 1.0}));
  EXPECT_TRUE(reader.Get<bool>("grid.on", false));
  EXPECT_NO_THROW(reader.RejectUnknownKeys());
  const Json null_params;
  EXPECT_EQ(JsonParams(null_params, "params").Get<double>("x", 2.5), 2.5);
}

TEST(JsonParams, BadValuesAndUnknownKeysNameTheKey) {
  EXPECT_EQ(ErrorOf({{"trees", 2.5}}, [](const JsonParams& r) { r.Get<int>("trees", 1); }),
            "params: trees: expected an integer, got 2.5");
  EXPECT_EQ(ErrorOf({{"seed", -1}}, [](const JsonParams& r) { r.Get<uint64_t>("seed", 0); }),
            "params: seed: expected a non-negative integer, got -1");
  EXPECT_EQ(ErrorOf({{"on", 1}}, [](const JsonParams& r) { r.Get<bool>("on", false); }),
            "params: on: expected a boolean (true or false), got 1");
  EXPECT_EQ(
      ErrorOf({{"trees", 0}}, [](const JsonParams& r) { r.GetInRange<int>("trees", 1, 1, 9); }),
      "params: trees: must be in [1, 9], got 0");
  EXPECT_EQ(ErrorOf({{"grid", {{"on", true}, {"typo", 1}}}},
                    [](const JsonParams& r) { r.Get<bool>("grid.on", false); }),
            "params: grid.typo: unknown key");
  EXPECT_EQ(ErrorOf(Json::array(), [](const JsonParams&) {}),
            "params: <top level>: expected a mapping, got array");
}

}  // namespace
}  // namespace posebench::core
