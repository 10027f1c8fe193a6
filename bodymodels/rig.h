// A rig binds a rest mesh to the canonical skeleton: joint positions inside the mesh, one end point
// ("tip") per leaf joint, and linear-blend-skinning weights with at most 4 joints per vertex that
// sum to 1. Built deterministically from geometry alone (no user input): joints from cross-sections
// of the A-pose mesh, weights by bone-heat diffusion (Baran & Popovic 2007).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/skeleton.h"
#include "core/mesh.h"

namespace posebench::bodymodels {

inline constexpr int kMaxInfluences = 4;

struct VertexWeights {
  std::array<int16_t, kMaxInfluences> joints = {0, 0, 0, 0};  // -1 pads unused slots.
  std::array<float, kMaxInfluences> weights = {0, 0, 0, 0};   // Sum to 1; padded slots are 0.
};

struct Rig {
  std::array<Eigen::Vector3f, kNumJoints> joints_m;  // Rest-pose joint positions, body frame.
  // End points of the leaf joints' bones (top of head, fingertips, toe tips); other entries equal
  // the joint itself.
  std::array<Eigen::Vector3f, kNumJoints> tips_m;
  std::vector<VertexWeights> weights;  // One per rest-mesh vertex.
};

// A bone segment for skinning and part labels: from `a` to `b`, moving with limb (joint) `limb`.
struct BoneSegment {
  Eigen::Vector3d a, b;
  int limb = 0;
  int child = -1;  // The joint at `b`, or -1 for a tip.
};
// Every parent->child segment (limb = parent) plus every leaf->tip segment (limb = leaf).
std::vector<BoneSegment> BoneSegments(const Rig& rig);

// Joint positions of a MakeHuman-like mesh in the A-pose (body frame of base_mesh.h) from
// horizontal cross-sections and anthropometric height fractions; left and right are estimated
// separately and symmetrised. Fills joints_m and tips_m. Throws an internal Error when the mesh
// does not have the expected topology (two legs, two arms separated from the torso).
void PlaceJointsFromGeometry(const core::TriangleMesh& mesh, Rig& rig);

struct SkinningOptions {
  double heat_constant = 1.0;  // c in H_ii = c / d_i^2 (Baran & Popovic use 1).
  // Without Pinocchio's visibility test, heat leaks to limbs far away (a shoulder's weight on the
  // sternum). A limb's weight is multiplied by a smooth step of r = (distance to the limb's
  // nearest bone) / (distance to the nearest bone of any limb): 1 for r <= reach_full, 0 for
  // r >= reach_none.
  double reach_full = 1.1;
  double reach_none = 1.6;
};

// Bone-heat weights: for each limb l solve (C + M H) w_l = M H p_l, C the cotangent Laplacian
// (negative cotangents clamped to 0 so weights stay in [0, 1]), M the lumped vertex areas, H_ii =
// c / d_i^2 with d_i the distance to the nearest bone segment and p_il = 1 where limb l owns that
// segment. Damps limbs out of reach (see SkinningOptions), keeps the 4 largest weights and
// renormalises them to sum to 1.
std::vector<VertexWeights> ComputeSkinWeights(const core::TriangleMesh& mesh, const Rig& rig,
                                              const SkinningOptions& options = {});

// Full auto-rig: PlaceJointsFromGeometry + ComputeSkinWeights.
Rig AutoRig(const core::TriangleMesh& mesh);

// Rig files: little-endian binary, "PBRIG" magic, format version, the key of the mesh they were
// built from, then joints, tips and weights. Same rig -> same bytes.
std::string EncodeRig(const Rig& rig, uint64_t key);
// Returns false when the bytes are not a rig of this format version and key (a stale cache).
bool DecodeRig(const std::string& bytes, uint64_t key, size_t num_vertices, Rig& rig);

}  // namespace posebench::bodymodels
