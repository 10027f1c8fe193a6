// Fuzz target: BVH motion files (bodymodels/bvh.h) parsed from text, then every frame's and the
// rest pose's global joint positions computed (docs/fuzzing.md).
#include <string_view>

#include "bodymodels/bvh.h"
#include "core/internal/fuzz_target.h"

POSEBENCH_FUZZ_TARGET(bvh_fuzz, data) {
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  posebench::core::internal::ExpectSuccessOrBadInput([&] {
    const posebench::bodymodels::BvhMotion motion =
        posebench::bodymodels::ParseBvh(text, "fuzz.bvh");
    motion.GlobalPositions(-1);
    const int num_frames = static_cast<int>(motion.frames.size());
    for (int f = 0; f < num_frames && f < 64; ++f) motion.GlobalPositions(f);
    if (!motion.joints.empty()) motion.FindJoint(motion.joints.back().name);
  });
}
