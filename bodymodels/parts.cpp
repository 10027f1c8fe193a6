#include "bodymodels/parts.h"

#include <array>
#include <numeric>

#include "bodymodels/internal/geometry.h"
#include "core/error.h"

namespace posebench::bodymodels {
namespace {

constexpr std::array<std::string_view, kNumBodyParts> kPartNames = {
    "LeftUpperHead",   "RightUpperHead", "LeftLowerHead",  "RightLowerHead",  "Neck",
    "LeftShoulder",    "RightShoulder",  "LeftUpperArm",   "RightUpperArm",   "LeftLowerArm",
    "RightLowerArm",   "LeftElbow",      "RightElbow",     "LeftWrist",       "RightWrist",
    "LeftHand",        "RightHand",      "LeftUpperTorso", "RightUpperTorso", "LeftLowerTorso",
    "RightLowerTorso", "LeftUpperLeg",   "RightUpperLeg",  "LeftLowerLeg",    "RightLowerLeg",
    "LeftKnee",        "RightKnee",      "LeftAnkle",      "RightAnkle",      "LeftFoot",
    "RightFoot"};

int P(BodyPart part) {
  return static_cast<int>(part);
}

// Left/right variant: parts come in (left, right) pairs at consecutive indices.
int Side(BodyPart left, bool right) {
  return P(left) + (right ? 1 : 0);
}

// Part of a point at segment parameter t on the bone from `limb` to `child` (-1: the tip).
int PartOf(const Rig& rig, int limb, int child, double t, const Eigen::Vector3d& p, bool right) {
  const auto joint_y = [&](Joint j) {
    return static_cast<double>(rig.joints_m[static_cast<size_t>(Index(j))].y());
  };
  switch (static_cast<Joint>(limb)) {
    case Joint::kHipCenter:
    case Joint::kSpine: {
      if (child == Index(Joint::kHipLeft) || child == Index(Joint::kHipRight))
        return Side(BodyPart::kLeftLowerTorso, right);
      return Side(
          p.y() < joint_y(Joint::kSpine) ? BodyPart::kLeftLowerTorso : BodyPart::kLeftUpperTorso,
          right);
    }
    case Joint::kShoulderCenter:
      if (child == Index(Joint::kHead)) {
        if (t < 0.55) return P(BodyPart::kNeck);
        return Side(
            p.y() < joint_y(Joint::kHead) ? BodyPart::kLeftLowerHead : BodyPart::kLeftUpperHead,
            right);
      }
      return t < 0.6 ? Side(BodyPart::kLeftUpperTorso, right)
                     : Side(BodyPart::kLeftShoulder, right);
    case Joint::kHead:
      return Side(
          p.y() < joint_y(Joint::kHead) ? BodyPart::kLeftLowerHead : BodyPart::kLeftUpperHead,
          right);
    case Joint::kShoulderLeft:
    case Joint::kShoulderRight:
      if (t < 0.2) return Side(BodyPart::kLeftShoulder, right);
      if (t > 0.85) return Side(BodyPart::kLeftElbow, right);
      return Side(BodyPart::kLeftUpperArm, right);
    case Joint::kElbowLeft:
    case Joint::kElbowRight:
      if (t < 0.15) return Side(BodyPart::kLeftElbow, right);
      if (t > 0.85) return Side(BodyPart::kLeftWrist, right);
      return Side(BodyPart::kLeftLowerArm, right);
    case Joint::kWristLeft:
    case Joint::kWristRight:
      return t < 0.25 ? Side(BodyPart::kLeftWrist, right) : Side(BodyPart::kLeftHand, right);
    case Joint::kHandLeft:
    case Joint::kHandRight:
      return Side(BodyPart::kLeftHand, right);
    case Joint::kHipLeft:
    case Joint::kHipRight:
      return t > 0.85 ? Side(BodyPart::kLeftKnee, right) : Side(BodyPart::kLeftUpperLeg, right);
    case Joint::kKneeLeft:
    case Joint::kKneeRight:
      if (t < 0.15) return Side(BodyPart::kLeftKnee, right);
      if (t > 0.85) return Side(BodyPart::kLeftAnkle, right);
      return Side(BodyPart::kLeftLowerLeg, right);
    case Joint::kAnkleLeft:
    case Joint::kAnkleRight:
      return t < 0.2 && p.y() > 0.6 * joint_y(Joint::kAnkleLeft) ? Side(BodyPart::kLeftAnkle, right)
                                                                 : Side(BodyPart::kLeftFoot, right);
    case Joint::kFootLeft:
    case Joint::kFootRight:
      return Side(BodyPart::kLeftFoot, right);
  }
  return P(BodyPart::kNeck);
}

}  // namespace

std::string_view BodyPartName(int part) {
  if (part < 0 || part >= kNumBodyParts)
    throw core::Error::Internal(core::StrCat("body part out of range: ", part));
  return kPartNames[static_cast<size_t>(part)];
}

int MirrorBodyPart(int part) {
  if (part == P(BodyPart::kNeck)) return part;
  // Pairs are (left, right) at (even, odd) below the neck and (odd, even) above it.
  if (part < P(BodyPart::kNeck)) return part ^ 1;
  return ((part - 5) ^ 1) + 5;
}

std::vector<int32_t> LabelBodyParts(const core::TriangleMesh& mesh, const Rig& rig) {
  const std::vector<BoneSegment> segments = BoneSegments(rig);
  const size_t n = mesh.num_vertices();
  std::vector<int32_t> label(n);
  for (size_t v = 0; v < n; ++v) {
    const Eigen::Vector3d p = mesh.positions[v].cast<double>();
    double best = 1e300, best_t = 0.0;
    size_t best_s = 0;
    for (size_t s = 0; s < segments.size(); ++s) {
      // Segments on the other side of the midline never claim a vertex (a hand near a thigh).
      const Eigen::Vector3d mid = 0.5 * (segments[s].a + segments[s].b);
      if (std::abs(mid.x()) > 0.02 && (mid.x() > 0) != (p.x() > 0)) continue;
      double t = 0.0;
      const double d = internal::DistanceToSegment(p, segments[s].a, segments[s].b, &t);
      if (d < best) {
        best = d;
        best_t = t;
        best_s = s;
      }
    }
    // Vertices on the midline (x = 0 exactly) go left or right by index parity, so that both
    // sides get half of them.
    const bool right = p.x() < 0.0 || (p.x() == 0.0 && v % 2 == 1);
    label[v] = PartOf(rig, segments[best_s].limb, segments[best_s].child, best_t, p, right);
  }
  // Merge islands: for each part keep its largest connected component; other vertices take the
  // most common label among neighbours of a different component, repeated until stable.
  const auto neighbours = internal::VertexNeighbours(mesh);
  for (int round = 0; round < 50; ++round) {
    std::vector<uint32_t> component(n, UINT32_MAX);
    std::vector<size_t> size;
    std::vector<int32_t> component_label;
    for (uint32_t v = 0; v < n; ++v) {
      if (component[v] != UINT32_MAX) continue;
      const auto c = static_cast<uint32_t>(size.size());
      size.push_back(0);
      component_label.push_back(label[v]);
      std::vector<uint32_t> stack = {v};
      component[v] = c;
      while (!stack.empty()) {
        const uint32_t u = stack.back();
        stack.pop_back();
        ++size[c];
        for (uint32_t w : neighbours[u])
          if (component[w] == UINT32_MAX && label[w] == label[u]) {
            component[w] = c;
            stack.push_back(w);
          }
      }
    }
    std::vector<uint32_t> largest(kNumBodyParts, UINT32_MAX);
    for (uint32_t c = 0; c < size.size(); ++c) {
      auto& best = largest[static_cast<size_t>(component_label[c])];
      if (best == UINT32_MAX || size[c] > size[best]) best = c;
    }
    bool changed = false;
    std::vector<int32_t> next = label;
    for (uint32_t v = 0; v < n; ++v) {
      if (largest[static_cast<size_t>(label[v])] == component[v]) continue;
      std::array<int, kNumBodyParts> votes{};
      for (uint32_t w : neighbours[v])
        if (component[w] != component[v]) ++votes[static_cast<size_t>(label[w])];
      const auto best = std::max_element(votes.begin(), votes.end());
      if (*best > 0) {
        next[v] = static_cast<int32_t>(best - votes.begin());
        changed = true;
      }
    }
    label = std::move(next);
    if (!changed) break;
  }
  return label;
}

}  // namespace posebench::bodymodels
