#include "methods/shotton_parts_options.h"

#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench::methods {
namespace {

// The bad-input message `read` throws; "" when it does not throw.
template <typename Read>
std::string BadInputMessage(Read read) {
  try {
    read();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    return e.what();
  }
  return "";
}

std::string FromJsonMessage(const core::Json& params) {
  return BadInputMessage([&] { ShottonPartsOptionsFromJson(params, "params"); });
}

TEST(ShottonPartsOptions, JsonRoundTripKeepsEveryOption) {
  const core::ConfigNode node = core::ParseYamlConfig(
      "num_trees: 2\nmax_depth: 7\nseed: 18446744073709551615\nvalidation_fraction: 0.3\n"
      "grid: {bandwidths_m: [0.04, 0.08]}\nmean_shift: {tolerance: 1e-4}\n"
      "fill_missing_joints: false\n",
      "params");
  const core::Json resolved = ShottonPartsOptionsToJson(ShottonPartsOptionsFromConfig(node));
  node.RejectUnknownKeys();
  EXPECT_EQ(ShottonPartsOptionsToJson(ShottonPartsOptionsFromJson(resolved, "params")), resolved);
  EXPECT_EQ(ShottonPartsOptionsFromJson(resolved, "params").seed, 18446744073709551615u);
}

TEST(ShottonPartsOptions, EmptyJsonGivesTheDefaults) {
  EXPECT_EQ(ShottonPartsOptionsToJson(ShottonPartsOptionsFromJson(core::Json::object(), "p")),
            ShottonPartsOptionsToJson(ShottonPartsOptions{}));
  EXPECT_EQ(ShottonPartsOptionsToJson(ShottonPartsOptionsFromJson(core::Json(), "p")),
            ShottonPartsOptionsToJson(ShottonPartsOptions{}));
}

TEST(ShottonPartsOptions, JsonAndYamlRefuseARangeWithTheSameMessage) {
  const std::string from_yaml = BadInputMessage([] {
    ShottonPartsOptionsFromConfig(core::ParseYamlConfig("mean_shift: {max_modes: 0}", "params"));
  });
  EXPECT_EQ(from_yaml, "params: mean_shift.max_modes: must be in [1, 100], got 0");
  EXPECT_EQ(FromJsonMessage({{"mean_shift", {{"max_modes", 0}}}}), from_yaml);
}

TEST(ShottonPartsOptions, JsonErrorsNameTheKey) {
  EXPECT_EQ(FromJsonMessage({{"num_trees", 2.5}}),
            "params: num_trees: expected an integer, got 2.5");
  EXPECT_EQ(FromJsonMessage({{"seed", -1}}),
            "params: seed: expected a non-negative integer, got -1");
  EXPECT_EQ(FromJsonMessage({{"fill_missing_joints", 1}}),
            "params: fill_missing_joints: expected a boolean (true or false), got 1");
  EXPECT_EQ(FromJsonMessage({{"grid", {{"bandwidths_m", {0.1, 0.0}}}}}),
            "params: grid.bandwidths_m: values must be > 0");
  EXPECT_EQ(FromJsonMessage({{"grid", {{"push_backs_m", {0.1, "x"}}}}}),
            "params: grid.push_backs_m[1]: expected a finite number, got \"x\"");
  EXPECT_EQ(FromJsonMessage({{"grid", 3}}), "params: grid: expected a mapping, got number");
  EXPECT_EQ(FromJsonMessage({{"max_depth", nullptr}}), "params: max_depth: has no value");
  EXPECT_EQ(FromJsonMessage(core::Json::array()),
            "params: <top level>: expected a mapping, got array");
}

TEST(ShottonPartsOptions, JsonUnknownKeysAreRefused) {
  EXPECT_EQ(FromJsonMessage({{"num_tress", 3}}), "params: num_tress: unknown key");
  EXPECT_EQ(FromJsonMessage({{"mean_shift", {{"max_seeds", 3}, {"max_seedz", 3}}}}),
            "params: mean_shift.max_seedz: unknown key");
}

}  // namespace
}  // namespace posebench::methods
