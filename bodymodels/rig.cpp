#include "bodymodels/rig.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "bodymodels/cache.h"
#include "bodymodels/internal/geometry.h"
#include "core/error.h"

namespace posebench::bodymodels {
namespace {

using Eigen::Vector3d;
using internal::SectionLoop;

constexpr char kRigMagic[8] = {'P', 'B', 'R', 'I', 'G', '0', '0', '1'};

std::vector<SectionLoop> HorizontalSection(const core::TriangleMesh& mesh, double y) {
  return internal::CrossSection(mesh, Vector3d(0, y, 0), Vector3d(0, 1, 0));
}

// The loop of a horizontal section that contains the midline x = 0 (the torso), if any.
std::optional<SectionLoop> TorsoLoop(const std::vector<SectionLoop>& loops) {
  std::optional<SectionLoop> best;
  for (const auto& loop : loops)
    if (loop.min.x() < 0.0 && loop.max.x() > 0.0 && (!best || loop.length_m > best->length_m))
      best = loop;
  return best;
}

// The longest loop lying wholly on the left (x > 0) within |x| < max_abs_x.
std::optional<SectionLoop> LeftLoop(const std::vector<SectionLoop>& loops, double max_abs_x) {
  std::optional<SectionLoop> best;
  for (const auto& loop : loops)
    if (loop.min.x() > 0.0 && loop.max.x() < max_abs_x && (!best || loop.length_m > best->length_m))
      best = loop;
  return best;
}

// Length-weighted centroid of the left-arm loops at height y: loops wholly beyond the torso loop.
bool LeftArmCentre(const core::TriangleMesh& mesh, double y, double min_x, Vector3d* centre) {
  const auto loops = HorizontalSection(mesh, y);
  const std::optional<SectionLoop> torso = TorsoLoop(loops);
  const double inner = std::max(min_x, torso ? torso->max.x() : 0.0);
  Vector3d sum = Vector3d::Zero();
  double length = 0.0;
  for (const auto& loop : loops) {
    if (loop.min.x() <= inner) continue;
    sum += loop.length_m * loop.centroid;
    length += loop.length_m;
  }
  if (length <= 0.0) return false;
  *centre = sum / length;
  return true;
}

[[noreturn]] void Fail(const char* what) {
  throw core::Error::Internal(core::StrCat("auto-rig: ", what));
}

}  // namespace

std::vector<BoneSegment> BoneSegments(const Rig& rig) {
  std::vector<BoneSegment> segments;
  for (int j = 1; j < kNumJoints; ++j) {
    const int p = JointParent(j);
    segments.push_back({rig.joints_m[static_cast<size_t>(p)].cast<double>(),
                        rig.joints_m[static_cast<size_t>(j)].cast<double>(), p, j});
  }
  for (int j = 0; j < kNumJoints; ++j)
    if (NumChildren(j) == 0)
      segments.push_back({rig.joints_m[static_cast<size_t>(j)].cast<double>(),
                          rig.tips_m[static_cast<size_t>(j)].cast<double>(), j, -1});
  return segments;
}

void PlaceJointsFromGeometry(const core::TriangleMesh& mesh, Rig& rig) {
  const Eigen::AlignedBox3f box = mesh.Bounds();
  const double y0 = box.min().y();
  const double height = box.max().y() - y0;
  if (!(height > 0.0)) Fail("empty mesh");
  auto at = [&](double fraction) { return y0 + fraction * height; };
  std::array<Vector3d, kNumJoints> j;
  std::array<Vector3d, kNumJoints> tip;
  for (int k = 0; k < kNumJoints; ++k)
    j[static_cast<size_t>(k)] = tip[static_cast<size_t>(k)] = Vector3d::Zero();
  auto J = [&](Joint joint) -> Vector3d& { return j[static_cast<size_t>(Index(joint))]; };
  auto Tip = [&](Joint joint) -> Vector3d& { return tip[static_cast<size_t>(Index(joint))]; };
  const double max_leg_x = 0.2 * height;  // Excludes the hands, which hang beside the thighs.

  // Crotch: scanning down, the first height at which a thigh loop lies wholly at x > 0.
  double crotch_y = 0.0;
  for (double f = 0.62; f > 0.35; f -= 0.002) {
    const std::optional<SectionLoop> leg = LeftLoop(HorizontalSection(mesh, at(f)), max_leg_x);
    if (leg && leg->length_m > 0.15 * height) {
      crotch_y = at(f);
      break;
    }
  }
  if (crotch_y == 0.0) Fail("no crotch found (are there two legs?)");
  auto leg_centre = [&](double y) {
    const std::optional<SectionLoop> leg = LeftLoop(HorizontalSection(mesh, y), max_leg_x);
    if (!leg) Fail("no leg section");
    return leg->centroid;
  };
  // Hip joint centres a little above the crotch, over the thigh's centre just below it.
  const Vector3d thigh = leg_centre(crotch_y - 0.02 * height);
  const double hip_y = crotch_y + 0.04 * height;
  J(Joint::kHipLeft) = Vector3d(thigh.x(), hip_y, thigh.z());
  J(Joint::kHipCenter) = Vector3d(0.0, hip_y, thigh.z());
  const Vector3d knee = leg_centre(at(0.285));
  J(Joint::kKneeLeft) = Vector3d(knee.x(), at(0.285), knee.z());
  const Vector3d shin = leg_centre(at(0.08));
  J(Joint::kAnkleLeft) = Vector3d(shin.x(), at(0.045), shin.z());
  // Foot: centroid of the front half of the foot's surface; tip: the most forward foot vertex.
  const double foot_top = at(0.06);
  double toe_z = -1e300;
  Vector3d toe = Vector3d::Zero();
  for (const auto& p : mesh.positions) {
    if (p.y() < foot_top && p.x() > 0.0 && p.z() > toe_z) {
      toe_z = p.z();
      toe = p.cast<double>();
    }
  }
  const double ankle_z = J(Joint::kAnkleLeft).z();
  const double front_z = ankle_z + 0.5 * (toe_z - ankle_z);
  J(Joint::kFootLeft) = internal::SurfaceCentroid(mesh, [&](uint32_t v) {
    const auto& p = mesh.positions[v];
    return p.y() < foot_top && p.x() > 0.0 && p.z() > front_z;
  });
  Tip(Joint::kFootLeft) = toe;

  // Midline: neck, head, spine.
  const std::optional<SectionLoop> neck = TorsoLoop(HorizontalSection(mesh, at(0.855)));
  if (!neck) Fail("no neck section");
  J(Joint::kShoulderCenter) = Vector3d(0.0, at(0.82), neck->centroid.z());
  const double head_bottom = at(0.87);
  Vector3d head = internal::SurfaceCentroid(
      mesh, [&](uint32_t v) { return mesh.positions[v].y() > head_bottom; });
  J(Joint::kHead) = Vector3d(0.0, head.y(), head.z());
  Tip(Joint::kHead) = Vector3d(0.0, box.max().y(), head.z());
  const double spine_y = hip_y + 0.4 * (J(Joint::kShoulderCenter).y() - hip_y);
  const std::optional<SectionLoop> belly = TorsoLoop(HorizontalSection(mesh, spine_y));
  if (!belly) Fail("no torso section");
  J(Joint::kSpine) = Vector3d(0.0, spine_y, belly->centroid.z());

  // Left arm. Armpit: scanning down from the shoulders, the first height where an arm loop lies
  // wholly beyond the torso loop.
  double armpit_y = 0.0;
  for (double f = 0.80; f > 0.6; f -= 0.002) {
    const auto loops = HorizontalSection(mesh, at(f));
    const std::optional<SectionLoop> torso = TorsoLoop(loops);
    if (!torso) continue;
    bool separate = false;
    for (const auto& loop : loops)
      separate |= loop.min.x() > torso->max.x() && loop.length_m > 0.1 * height;
    if (separate) {
      armpit_y = at(f);
      break;
    }
  }
  if (armpit_y == 0.0) Fail("no armpit found (are the arms apart from the torso?)");
  // Fingertip: the lowest vertex well outside the torso.
  Vector3d fingertip(0, 1e300, 0);
  for (const auto& p : mesh.positions)
    if (p.x() > 0.18 * height && p.y() < fingertip.y()) fingertip = p.cast<double>();
  // Upper-arm axis: least-squares line x(y) through arm centres below the armpit.
  // The shoulder's depth (z) is that of the upper arm just below the armpit; its x comes from the
  // arm axis extrapolated upwards.
  Vector3d upper_arm;
  if (!LeftArmCentre(mesh, armpit_y - 0.01 * height, 0.0, &upper_arm)) Fail("no upper-arm section");
  double sy = 0, sx = 0, syy = 0, sxy = 0;
  int n = 0;
  for (double y = armpit_y - 0.02 * height; y > armpit_y - 0.10 * height; y -= 0.005 * height) {
    Vector3d c;
    if (!LeftArmCentre(mesh, y, 0.0, &c)) continue;
    sy += y, sx += c.x(), syy += y * y, sxy += c.x() * y;
    ++n;
  }
  if (n < 3) Fail("no upper-arm sections");
  const double det = n * syy - sy * sy;
  const double bx = (n * sxy - sx * sy) / det, ax = (sx - bx * sy) / n;
  const double shoulder_y = armpit_y + 0.05 * height;
  J(Joint::kShoulderLeft) = Vector3d(ax + bx * shoulder_y, shoulder_y, upper_arm.z());
  const Vector3d shoulder = J(Joint::kShoulderLeft);
  auto arm_joint = [&](double t) {
    const double y = shoulder.y() + t * (fingertip.y() - shoulder.y());
    Vector3d c;
    if (!LeftArmCentre(mesh, y, 0.0, &c)) Fail("no arm section");
    return Vector3d(c.x(), y, c.z());
  };
  // Drillis & Contini segment lengths: upper arm 0.186 H, forearm 0.146 H, hand 0.108 H.
  J(Joint::kElbowLeft) = arm_joint(0.186 / 0.44);
  J(Joint::kWristLeft) = arm_joint(0.332 / 0.44);
  J(Joint::kHandLeft) = arm_joint(0.386 / 0.44);
  Tip(Joint::kHandLeft) = fingertip;

  // Mirror the left side to the right: x -> -x.
  for (int k = 0; k < kNumJoints; ++k) {
    const int m = MirrorJoint(k);
    if (m == k) {
      j[static_cast<size_t>(k)].x() = 0.0;
      tip[static_cast<size_t>(k)].x() = 0.0;
    } else if (JointName(k).find("Left") != std::string_view::npos) {
      j[static_cast<size_t>(m)] = j[static_cast<size_t>(k)].cwiseProduct(Vector3d(-1, 1, 1));
      tip[static_cast<size_t>(m)] = tip[static_cast<size_t>(k)].cwiseProduct(Vector3d(-1, 1, 1));
    }
  }
  for (int k = 0; k < kNumJoints; ++k) {
    rig.joints_m[static_cast<size_t>(k)] = j[static_cast<size_t>(k)].cast<float>();
    rig.tips_m[static_cast<size_t>(k)] =
        (NumChildren(k) == 0 ? tip[static_cast<size_t>(k)] : j[static_cast<size_t>(k)])
            .cast<float>();
  }
}

std::vector<VertexWeights> ComputeSkinWeights(const core::TriangleMesh& mesh, const Rig& rig,
                                              const SkinningOptions& options) {
  const auto n = static_cast<int>(mesh.num_vertices());
  const std::vector<BoneSegment> segments = BoneSegments(rig);
  // Cotangent Laplacian C (clamped) and lumped areas M.
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<double> area(static_cast<size_t>(n), 0.0);
  for (const auto& t : mesh.triangles) {
    const Vector3d p[3] = {mesh.positions[t[0]].cast<double>(), mesh.positions[t[1]].cast<double>(),
                           mesh.positions[t[2]].cast<double>()};
    const double a2 = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (a2 <= 0.0) continue;
    for (int k = 0; k < 3; ++k) {
      area[t[static_cast<size_t>(k)]] += a2 / 6.0;
      // The angle at vertex k faces the edge (k+1, k+2).
      const int i = (k + 1) % 3, l = (k + 2) % 3;
      const Vector3d u = p[i] - p[k], v = p[l] - p[k];
      const double w = std::max(0.0, 0.5 * u.dot(v) / u.cross(v).norm());
      const auto vi = static_cast<int>(t[static_cast<size_t>(i)]);
      const auto vl = static_cast<int>(t[static_cast<size_t>(l)]);
      triplets.emplace_back(vi, vl, -w);
      triplets.emplace_back(vl, vi, -w);
      triplets.emplace_back(vi, vi, w);
      triplets.emplace_back(vl, vl, w);
    }
  }
  // Nearest segment per vertex; ties within 0.1 mm share the unit heat.
  std::vector<double> heat(static_cast<size_t>(n));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, kNumJoints);
  for (int v = 0; v < n; ++v) {
    const Vector3d p = mesh.positions[static_cast<size_t>(v)].cast<double>();
    double best = 1e300;
    std::vector<double> d(segments.size());
    for (size_t s = 0; s < segments.size(); ++s) {
      d[s] = internal::DistanceToSegment(p, segments[s].a, segments[s].b);
      best = std::min(best, d[s]);
    }
    best = std::max(best, 1e-4);
    std::array<double, kNumJoints> owner{};
    double count = 0;
    for (size_t s = 0; s < segments.size(); ++s) {
      if (d[s] <= best + 1e-4) {
        owner[static_cast<size_t>(segments[s].limb)] += 1.0;
        count += 1.0;
      }
    }
    const double h = area[static_cast<size_t>(v)] * options.heat_constant / (best * best);
    heat[static_cast<size_t>(v)] = h;
    triplets.emplace_back(v, v, h);
    for (int l = 0; l < kNumJoints; ++l) rhs(v, l) = h * owner[static_cast<size_t>(l)] / count;
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  if (solver.info() != Eigen::Success) Fail("bone-heat system is not positive definite");
  const Eigen::MatrixXd w = solver.solve(rhs);

  std::vector<VertexWeights> result(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) {
    // Without Pinocchio's visibility test heat leaks to limbs far away (a shoulder's weight on the
    // lower back); a limb whose bones are much further than the nearest bone gets no weight.
    const Vector3d p = mesh.positions[static_cast<size_t>(v)].cast<double>();
    std::array<double, kNumJoints> limb_distance;
    limb_distance.fill(1e300);
    for (const auto& s : segments) {
      auto& d = limb_distance[static_cast<size_t>(s.limb)];
      d = std::min(d, internal::DistanceToSegment(p, s.a, s.b));
    }
    const double nearest = *std::min_element(limb_distance.begin(), limb_distance.end());
    // Smooth falloff with r = d_l / d_nearest: 1 up to reach_full, 0 from reach_none on, so the
    // weights stay continuous over the surface.
    auto weight = [&](int l) {
      const double r = limb_distance[static_cast<size_t>(l)] / std::max(nearest, 1e-3);
      const double u = std::clamp(
          (options.reach_none - r) / (options.reach_none - options.reach_full), 0.0, 1.0);
      return w(v, l) * u * u * (3.0 - 2.0 * u);
    };
    std::array<int, kNumJoints> order;
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int x, int y) { return weight(x) > weight(y); });
    VertexWeights& out = result[static_cast<size_t>(v)];
    double sum = 0.0;
    for (int k = 0; k < kMaxInfluences; ++k)
      sum += std::max(0.0, weight(order[static_cast<size_t>(k)]));
    for (int k = 0; k < kMaxInfluences; ++k) {
      const double x = std::max(0.0, weight(order[static_cast<size_t>(k)]));
      const bool keep = sum > 0.0 ? x > 1e-6 * sum : k == 0;
      out.joints[static_cast<size_t>(k)] =
          keep ? static_cast<int16_t>(order[static_cast<size_t>(k)]) : int16_t{-1};
      out.weights[static_cast<size_t>(k)] =
          keep ? static_cast<float>(sum > 0.0 ? x / sum : 1.0) : 0.0f;
    }
    // Make the float weights sum to 1 exactly up to rounding: put the remainder on the largest.
    float total = 0.0f;
    for (float x : out.weights) total += x;
    out.weights[0] += 1.0f - total;
  }
  return result;
}

Rig AutoRig(const core::TriangleMesh& mesh) {
  Rig rig;
  PlaceJointsFromGeometry(mesh, rig);
  rig.weights = ComputeSkinWeights(mesh, rig);
  return rig;
}

std::string EncodeRig(const Rig& rig, uint64_t key) {
  ByteWriter w;
  w.PutBytes(kRigMagic, sizeof(kRigMagic));
  w.Put(key);
  w.Put(static_cast<uint32_t>(rig.weights.size()));
  for (const auto& p : rig.joints_m) w.PutBytes(p.data(), 3 * sizeof(float));
  for (const auto& p : rig.tips_m) w.PutBytes(p.data(), 3 * sizeof(float));
  for (const auto& v : rig.weights) {
    w.PutBytes(v.joints.data(), sizeof(v.joints));
    w.PutBytes(v.weights.data(), sizeof(v.weights));
  }
  return w.bytes();
}

bool DecodeRig(const std::string& bytes, uint64_t key, size_t num_vertices, Rig& rig) {
  ByteReader r(bytes);
  char magic[sizeof(kRigMagic)];
  uint64_t file_key = 0;
  uint32_t count = 0;
  if (!r.GetBytes(magic, sizeof(magic)) || std::memcmp(magic, kRigMagic, sizeof(magic)) != 0)
    return false;
  if (!r.Get(file_key) || file_key != key || !r.Get(count) || count != num_vertices) return false;
  Rig out;
  for (auto& p : out.joints_m)
    if (!r.GetBytes(p.data(), 3 * sizeof(float))) return false;
  for (auto& p : out.tips_m)
    if (!r.GetBytes(p.data(), 3 * sizeof(float))) return false;
  out.weights.resize(count);
  for (auto& v : out.weights)
    if (!r.GetBytes(v.joints.data(), sizeof(v.joints)) ||
        !r.GetBytes(v.weights.data(), sizeof(v.weights)))
      return false;
  if (!r.AtEnd()) return false;
  rig = std::move(out);
  return true;
}

}  // namespace posebench::bodymodels
