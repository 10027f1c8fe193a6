// Replays the kept fuzz inputs of scenes' targets (core/internal/fuzz_replay.h).
#include "core/internal/fuzz_replay.h"

TEST(FuzzRegression, ScenesParsersSurviveEveryKeptInput) {
  posebench::core::internal::ReplayFuzzInputs("scenes");
}
