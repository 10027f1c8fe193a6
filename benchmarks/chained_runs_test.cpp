// Chained suite runs (benchmarks/suite.h): what LoadSuite refuses, and RunSuite feeding one run's
// predictions to another with caches keyed by the whole chain.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "benchmarks/suite.h"
#include "core/error.h"
#include "core/file.h"
#include "core/strings.h"
#include "core/temp_dir.h"

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr std::string_view kTinyConfig = R"(kind: human_depth
seed: 1
frames: 6
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: false}
)";

// A disjoint split (tr, te) and `other`, which shares body shape 12 with te.
constexpr std::string_view kDatasets = R"(name: chain
bootstrap: {resamples: 20, seed: 3}
datasets:
  tr: {config: tiny.yaml, frames: 6, set: ["body.shapes=[3, 7]", "pose.frame_range=[0, 0.7]"]}
  te:
    config: tiny.yaml
    frames: 4
    set: ["body.shapes=[12]", "pose.frame_range=[0.7, 1]", seed=2]
    test_of: tr
  other: {config: tiny.yaml, frames: 4, set: ["body.shapes=[12]", seed=4]}
runs:
)";

constexpr std::string_view kShottonParams =
    "{num_trees: 1, max_depth: DEPTH, pixels_per_image: 50, candidate_features: 10, "
    "candidate_thresholds: 4, grid: {probability_thresholds: [0.1], bandwidths_m: [0.065], "
    "push_backs_m: [0.03]}}";

class ChainedRuns : public ::testing::Test {
 protected:
  ChainedRuns() : temp_("posebench-chain-test") {
    core::WriteFileAtomically(temp_.path() / "tiny.yaml", kTinyConfig);
  }
  fs::path SuiteWith(const std::string& runs) {
    const fs::path path = temp_.path() / "chain.yaml";
    core::WriteFileAtomically(path, core::StrCat(kDatasets, runs));
    return path;
  }
  // The message of LoadSuite's error on `runs`; empty when it loads.
  std::string LoadError(const std::string& runs) {
    try {
      LoadSuite(SuiteWith(runs));
    } catch (const core::Error& e) {
      EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
      return e.what();
    }
    return "";
  }
  core::ScopedTempDir temp_;
};

constexpr std::string_view kUpstream = "  - {id: mp, method: mean_pose, train: tr, test: te}\n";

TEST_F(ChainedRuns, LoadSuiteResolvesInputsToEarlierRuns) {
  const Suite suite = LoadSuite(SuiteWith(core::StrCat(
      kUpstream, "  - {method: identity, train: tr, test: te, inputs: {estimates: mp@te}}\n",
      "  - {id: plain, method: identity, train: tr, test: te, inputs: {estimates: mp}}\n")));
  ASSERT_EQ(suite.runs.size(), 3u);
  EXPECT_EQ(suite.runs[0].id, "mp");
  ASSERT_EQ(suite.runs[1].inputs.size(), 1u);
  EXPECT_EQ(suite.runs[1].inputs[0].name, "estimates");
  EXPECT_EQ(suite.runs[1].inputs[0].run, "mp");
  EXPECT_EQ(suite.runs[1].inputs[0].run_index, 0u);
  EXPECT_EQ(suite.runs[2].inputs[0].run, "mp");  // RUN_ID alone: on this run's test set.
}

TEST_F(ChainedRuns, LoadSuiteRefusesBrokenChainsNamingTheKey) {
  const std::string identity = "  - {method: identity, train: tr, test: te, inputs: ";
  EXPECT_THAT(LoadError(core::StrCat(kUpstream, identity, "{estimates: nope@te}}\n")),
              HasSubstr("no earlier run with id 'nope'"));
  // A run can only read runs above it, so a chain has no cycle.
  EXPECT_THAT(LoadError(core::StrCat(identity, "{estimates: mp@te}}\n", kUpstream)),
              HasSubstr("no earlier run with id 'mp'"));
  EXPECT_THAT(LoadError(core::StrCat(kUpstream, identity, "{estimates: mp@tr}}\n")),
              HasSubstr("predictions of the dataset this run predicts"));
  EXPECT_THAT(LoadError(core::StrCat(kUpstream, identity, "{estimates: mp, extra: mp}}\n")),
              HasSubstr("reads no input 'extra'"));
  EXPECT_THAT(LoadError(core::StrCat(kUpstream, "  - {method: identity, train: tr, test: te}\n")),
              HasSubstr("needs input 'estimates'"));
  EXPECT_THAT(LoadError(core::StrCat(
                  kUpstream, "  - {method: mean_pose, train: tr, test: te, inputs: {x: mp}}\n")),
              HasSubstr("mean_pose reads no input 'x' (it reads none)"));
  EXPECT_THAT(LoadError(core::StrCat(kUpstream, kUpstream)), HasSubstr("a second run with id"));
  EXPECT_THAT(LoadError("  - {id: 'a b', method: mean_pose, train: tr, test: te}\n"),
              HasSubstr("chain.yaml: runs[0].id"));
  // Estimates of the test set from a model trained on it, or on a set sharing its body shape.
  EXPECT_THAT(LoadError(core::StrCat("  - {id: u, method: mean_pose, train: te, test: tr}\n",
                                     identity, "{estimates: u}}\n")),
              HasSubstr("the test set of this run"));
  EXPECT_THAT(LoadError(core::StrCat("  - {id: u, method: mean_pose, train: other, test: tr}\n",
                                     identity, "{estimates: u}}\n")),
              HasSubstr("not disjoint from the test set 'te'"));
}

const ResultEntry& EntryOf(const SuiteResults& results, const std::string& method) {
  for (const ResultEntry& e : results.entries)
    if (e.method == method) return e;
  throw core::Error::Internal(core::StrCat("no entry of ", method));
}

TEST_F(ChainedRuns, RunSuiteFeedsPredictionsDownstreamAndKeysTheCacheByTheChain) {
  const auto suite_of_depth = [&](int depth) {
    std::string params(kShottonParams);
    params.replace(params.find("DEPTH"), 5, std::to_string(depth));
    return LoadSuite(SuiteWith(core::StrCat(
        "  - {id: parts, method: shotton_parts, train: tr, test: te, params: ", params, "}\n",
        "  - {method: identity, train: tr, test: te, inputs: {estimates: parts@te}}\n")));
  };
  RunSuiteOptions options;
  options.cache_dir = temp_.path() / "cache";
  options.out_dir = temp_.path() / "a";
  const RunSuiteSummary a = RunSuite(suite_of_depth(4), options);
  ASSERT_EQ(a.results.entries.size(), 2u);
  const ResultEntry& upstream = EntryOf(a.results, "shotton_parts");
  const ResultEntry& identity = EntryOf(a.results, "identity");
  // The identity method passes the upstream predictions on: the same scores.
  EXPECT_EQ(identity.metrics.at("msJE").value, upstream.metrics.at("msJE").value);
  EXPECT_EQ(identity.metrics.at("mAP@0.10").value, upstream.metrics.at("mAP@0.10").value);
  EXPECT_EQ(upstream.run, "parts");
  ASSERT_TRUE(identity.inputs.is_object());
  const core::Json& input = identity.inputs.at("estimates");
  EXPECT_EQ(input.at("run"), "parts");
  EXPECT_EQ(input.at("method"), "shotton_parts");
  EXPECT_EQ(input.at("predictions"), "parts@te");
  EXPECT_TRUE(input.at("training_predictions").is_null());  // identity trains on no input.
  EXPECT_EQ(EntryLabel(identity), "identity \u2190 parts");
  EXPECT_EQ(EntryLabel(upstream), "shotton_parts [parts]");
  // The results file keeps run and inputs.
  const SuiteResults read = ReadSuiteResults(options.out_dir / "results.json");
  EXPECT_EQ(EntryOf(read, "identity").inputs, identity.inputs);
  EXPECT_EQ(EntryOf(read, "shotton_parts").run, "parts");

  // The same chain again: both models come from the cache, the chain key is unchanged.
  options.out_dir = temp_.path() / "b";
  const RunSuiteSummary again = RunSuite(suite_of_depth(4), options);
  EXPECT_EQ(again.models_trained, 0);
  EXPECT_EQ(EntryOf(again.results, "identity").inputs, identity.inputs);
  // A change upstream retrains upstream and changes the key of everything downstream.
  options.out_dir = temp_.path() / "c";
  const RunSuiteSummary changed = RunSuite(suite_of_depth(3), options);
  EXPECT_EQ(changed.models_trained, 1);
  const ResultEntry& changed_identity = EntryOf(changed.results, "identity");
  EXPECT_NE(changed_identity.inputs.at("estimates").at("chain"), input.at("chain"));
  EXPECT_EQ(changed_identity.metrics.at("msJE").value,
            EntryOf(changed.results, "shotton_parts").metrics.at("msJE").value);
}

}  // namespace
}  // namespace posebench::benchmarks
