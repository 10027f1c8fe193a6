// Fuzz target: rigged glTF bodies read with tinygltf (bodymodels/gltf_body.h). The first byte picks
// the container (even: .gltf JSON, odd: binary .glb), the rest is the file; the joint map is the
// one the tests use for assimp-testmodels' simple_skin (node1, node2), so the seeds reach the skin
// and accessor code (docs/fuzzing.md).
#include "bodymodels/gltf_body.h"
#include "core/internal/fuzz_target.h"

POSEBENCH_FUZZ_TARGET(gltf_body_fuzz, data) {
  namespace bm = posebench::bodymodels;
  if (data.empty()) return;
  const bool binary = (data[0] & 1) != 0;
  const auto path =
      posebench::core::internal::WriteFuzzFile(binary ? "body.glb" : "body.gltf", data.subspan(1));
  bm::GltfBodyOptions options;
  for (int j = 0; j < bm::kNumJoints; ++j)
    options.joint_nodes[static_cast<size_t>(j)] = j == 0 ? "node1" : "node2";
  posebench::core::internal::ExpectSuccessOrBadInput([&] { bm::LoadGltfBody(path, options); });
}
