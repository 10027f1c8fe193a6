// Replays the kept fuzz inputs of forest' targets (core/internal/fuzz_replay.h).
#include "core/internal/fuzz_replay.h"

TEST(FuzzRegression, ForestParsersSurviveEveryKeptInput) {
  posebench::core::internal::ReplayFuzzInputs("forest");
}
