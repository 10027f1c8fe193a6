#include "bodymodels/capsule_body.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "bodymodels/base_mesh.h"
#include "bodymodels/internal/geometry.h"
#include "core/error.h"

namespace posebench::bodymodels {
namespace {

struct Capsule {
  Eigen::Vector3d a, b;
  double radius_m;
};

// Joint positions of an A-pose adult of 1.7 m (body frame of base_mesh.h).
Rig CapsuleSkeleton() {
  Rig rig;
  auto set = [&](Joint j, double x, double y, double z) {
    rig.joints_m[static_cast<size_t>(Index(j))] =
        Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  };
  set(Joint::kHipCenter, 0, 0.90, 0);
  set(Joint::kSpine, 0, 1.10, 0);
  set(Joint::kShoulderCenter, 0, 1.42, 0);
  set(Joint::kHead, 0, 1.58, 0.01);
  set(Joint::kShoulderLeft, 0.18, 1.40, 0);
  set(Joint::kElbowLeft, 0.34, 1.16, 0);
  set(Joint::kWristLeft, 0.48, 0.94, 0);
  set(Joint::kHandLeft, 0.52, 0.87, 0);
  set(Joint::kHipLeft, 0.09, 0.90, 0);
  set(Joint::kKneeLeft, 0.10, 0.48, 0);
  set(Joint::kAnkleLeft, 0.10, 0.09, 0);
  set(Joint::kFootLeft, 0.10, 0.04, 0.12);
  for (int j = 0; j < kNumJoints; ++j)
    rig.tips_m[static_cast<size_t>(j)] = rig.joints_m[static_cast<size_t>(j)];
  rig.tips_m[static_cast<size_t>(Index(Joint::kHead))] = Eigen::Vector3f(0, 1.66f, 0.01f);
  rig.tips_m[static_cast<size_t>(Index(Joint::kHandLeft))] = Eigen::Vector3f(0.55f, 0.80f, 0);
  rig.tips_m[static_cast<size_t>(Index(Joint::kFootLeft))] = Eigen::Vector3f(0.10f, 0.04f, 0.19f);
  for (int j = 0; j < kNumJoints; ++j) {
    const int m = MirrorJoint(j);
    if (m != j && JointName(j).find("Left") != std::string_view::npos) {
      rig.joints_m[static_cast<size_t>(m)] =
          rig.joints_m[static_cast<size_t>(j)].cwiseProduct(Eigen::Vector3f(-1, 1, 1));
      rig.tips_m[static_cast<size_t>(m)] =
          rig.tips_m[static_cast<size_t>(j)].cwiseProduct(Eigen::Vector3f(-1, 1, 1));
    }
  }
  return rig;
}

double BoneRadius(int limb, int child) {
  switch (static_cast<Joint>(limb)) {
    case Joint::kHipCenter:
      return child == Index(Joint::kSpine) ? 0.13 : 0.11;
    case Joint::kSpine:
      return 0.13;
    case Joint::kShoulderCenter:
      return child == Index(Joint::kHead) ? 0.05 : 0.06;
    case Joint::kHead:
      return 0.10;
    case Joint::kShoulderLeft:
    case Joint::kShoulderRight:
      return 0.045;
    case Joint::kElbowLeft:
    case Joint::kElbowRight:
      return 0.038;
    case Joint::kWristLeft:
    case Joint::kWristRight:
      return 0.03;
    case Joint::kHandLeft:
    case Joint::kHandRight:
      return 0.025;
    case Joint::kHipLeft:
    case Joint::kHipRight:
      return 0.07;
    case Joint::kKneeLeft:
    case Joint::kKneeRight:
      return 0.05;
    default:
      return 0.04;
  }
}

}  // namespace

BodyModel MakeCapsuleBody(const CapsuleBodyOptions& options) {
  if (!(options.grid_step_m >= 0.005 && options.grid_step_m <= 0.1))
    throw core::Error::BadInput("capsule body: grid_step_m", "must be in [0.005, 0.1]");
  BodyModel body;
  body.name = "capsule";
  body.rig = CapsuleSkeleton();
  std::vector<Capsule> capsules;
  for (const BoneSegment& s : BoneSegments(body.rig))
    capsules.push_back({s.a, s.b, BoneRadius(s.limb, s.child)});
  auto sdf = [&](const Eigen::Vector3d& p) {
    double d = 1e300;
    for (const auto& c : capsules)
      d = std::min(d, internal::DistanceToSegment(p, c.a, c.b) - c.radius_m);
    return d;
  };
  // Grid over the capsules' bounds plus one cell.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& c : capsules) {
    lo = lo.cwiseMin(c.a.cwiseMin(c.b) - Eigen::Vector3d::Constant(c.radius_m));
    hi = hi.cwiseMax(c.a.cwiseMax(c.b) + Eigen::Vector3d::Constant(c.radius_m));
  }
  const double h = options.grid_step_m;
  lo -= Eigen::Vector3d::Constant(h);
  const Eigen::Vector3i size = ((hi - lo) / h).array().ceil().cast<int>() + 2;
  auto corner_index = [&](int x, int y, int z) {
    return (static_cast<int64_t>(z) * size.y() + y) * size.x() + x;
  };
  std::vector<double> value(static_cast<size_t>(size.x()) * static_cast<size_t>(size.y()) *
                            static_cast<size_t>(size.z()));
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x)
        value[static_cast<size_t>(corner_index(x, y, z))] = sdf(lo + h * Eigen::Vector3d(x, y, z));
  // Marching tetrahedra: each cube split into 6 tetrahedra around its main diagonal (Kuhn), which
  // conforms across cube faces, so the surface is closed. Vertices sit on grid edges and are
  // shared through a map keyed by the edge's corner pair.
  static constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                        {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  static constexpr int kTets[6][4] = {{0, 5, 1, 6}, {0, 1, 2, 6}, {0, 2, 3, 6},
                                      {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}};
  std::map<std::pair<int64_t, int64_t>, uint32_t> edge_vertex;
  core::TriangleMesh& mesh = body.rest_mesh;
  auto vertex_on = [&](int64_t a, int64_t b, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
    const auto key = std::minmax(a, b);
    const auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const double va = value[static_cast<size_t>(a)], vb = value[static_cast<size_t>(b)];
    const Eigen::Vector3d p = pa + (pb - pa) * (va / (va - vb));
    const auto index = static_cast<uint32_t>(mesh.positions.size());
    mesh.positions.push_back(p.cast<float>());
    edge_vertex.emplace(key, index);
    return index;
  };
  for (int z = 0; z + 1 < size.z(); ++z)
    for (int y = 0; y + 1 < size.y(); ++y)
      for (int x = 0; x + 1 < size.x(); ++x) {
        int64_t id[8];
        Eigen::Vector3d pos[8];
        for (int k = 0; k < 8; ++k) {
          id[k] = corner_index(x + kCorner[k][0], y + kCorner[k][1], z + kCorner[k][2]);
          pos[k] =
              lo + h * Eigen::Vector3d(x + kCorner[k][0], y + kCorner[k][1], z + kCorner[k][2]);
        }
        for (const auto& tet : kTets) {
          std::vector<int> in, out;
          for (int k : tet) (value[static_cast<size_t>(id[k])] < 0.0 ? in : out).push_back(k);
          if (in.empty() || out.empty()) continue;
          Eigen::Vector3d inside = Eigen::Vector3d::Zero(), outside = Eigen::Vector3d::Zero();
          for (int k : in) inside += pos[k] / static_cast<double>(in.size());
          for (int k : out) outside += pos[k] / static_cast<double>(out.size());
          auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
            if (a == b || b == c || a == c) return;
            const Eigen::Vector3d n =
                (mesh.positions[b] - mesh.positions[a])
                    .cast<double>()
                    .cross((mesh.positions[c] - mesh.positions[a]).cast<double>());
            if (n.dot(outside - inside) < 0.0) std::swap(b, c);  // Counter-clockwise from outside.
            mesh.triangles.push_back({a, b, c});
          };
          auto v = [&](int i, int o) { return vertex_on(id[i], id[o], pos[i], pos[o]); };
          if (in.size() == 1 || out.size() == 1) {
            const bool single_in = in.size() == 1;
            const int s = single_in ? in[0] : out[0];
            const std::vector<int>& rest = single_in ? out : in;
            emit(v(s, rest[0]), v(s, rest[1]), v(s, rest[2]));
          } else {
            const uint32_t a = v(in[0], out[0]), b = v(in[0], out[1]), c = v(in[1], out[1]),
                           d = v(in[1], out[0]);
            emit(a, b, c);
            emit(a, c, d);
          }
        }
      }
  // Vertices of degenerate (zero-area) triangles are merged by nothing here; drop any strays.
  KeepLargestComponent(mesh);
  body.rig.weights = ComputeSkinWeights(mesh, body.rig);
  return body;
}

}  // namespace posebench::bodymodels
