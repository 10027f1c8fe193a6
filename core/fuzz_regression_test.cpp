// Replays the kept fuzz inputs of core' targets (core/internal/fuzz_replay.h).
#include "core/internal/fuzz_replay.h"

TEST(FuzzRegression, CoreParsersSurviveEveryKeptInput) {
  posebench::core::internal::ReplayFuzzInputs("core");
}
