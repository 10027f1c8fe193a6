// Replays the kept fuzz inputs of metrics' targets (core/internal/fuzz_replay.h).
#include "core/internal/fuzz_replay.h"

TEST(FuzzRegression, MetricsParsersSurviveEveryKeptInput) {
  posebench::core::internal::ReplayFuzzInputs("metrics");
}
