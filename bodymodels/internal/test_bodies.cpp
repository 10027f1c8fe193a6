#include "bodymodels/internal/test_bodies.h"

#include <filesystem>

#include "bodymodels/capsule_body.h"

namespace posebench::bodymodels::internal {

const BodyModel& TestMakeHumanBody() {
  static const BodyModel body = [] {
    // Every test runs in its own process (CTest), so the rig is shared through a cache folder of
    // the tests; Rig.SameMeshGivesIdenticalRigBytes rebuilds it and would catch a stale file.
    BodyLoadOptions options;
    options.cache_dir = std::filesystem::temp_directory_path() / "posebench-bodymodels-tests";
    return LoadMakeHumanBody(options);
  }();
  return body;
}

const BodyModel& TestCapsuleBody() {
  static const BodyModel body = MakeCapsuleBody();
  return body;
}

}  // namespace posebench::bodymodels::internal
