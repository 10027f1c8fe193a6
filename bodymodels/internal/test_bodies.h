// Shared fixtures of the bodymodels tests: the MakeHuman body and the capsule body, each built once
// per test process. The MakeHuman rig goes through a cache folder of the tests (not the user's).
#pragma once

#include "bodymodels/body_model.h"

namespace posebench::bodymodels::internal {

const BodyModel& TestMakeHumanBody();
const BodyModel& TestCapsuleBody();

}  // namespace posebench::bodymodels::internal
