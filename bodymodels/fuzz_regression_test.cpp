// Replays the kept fuzz inputs of bodymodels' targets (core/internal/fuzz_replay.h).
#include "core/internal/fuzz_replay.h"

TEST(FuzzRegression, BodymodelsParsersSurviveEveryKeptInput) {
  posebench::core::internal::ReplayFuzzInputs("bodymodels");
}
