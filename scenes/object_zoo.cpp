#include "scenes/object_zoo.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

#include "core/data_paths.h"
#include "core/error.h"
#include "core/mesh_io.h"

namespace posebench::scenes {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr double kPi = std::numbers::pi;
constexpr double kCm = 0.01;  // The shapes below are specified in centimetres.

// The rotation by `deg` degrees about the unit `axis`, for the exact multiples of 90 degrees the
// zoo uses: Eigen's AngleAxis leaves 1e-17 residues where cos and sin are 0 or +-1, and rounding
// them keeps symmetry matrices and resting rotations exact.
Eigen::Matrix3d Turn(double deg, const Vector3d& axis) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(deg * kPi / 180.0, axis).toRotationMatrix();
  return r.unaryExpr([](double v) {
    const double rounded = std::round(v);
    return std::abs(v - rounded) < 1e-12 ? rounded : v;
  });
}

// Builds procedural meshes part by part; coordinates in centimetres until Finish().
class MeshBuilder {
 public:
  int AddMaterial(const std::string& name, const Vector3f& rgb) {
    core::Material material;
    material.name = name;
    material.diffuse_rgb = rgb;
    mesh_.materials.push_back(material);
    return static_cast<int>(mesh_.materials.size()) - 1;
  }
  void UseMaterial(int material) { material_ = material; }

  // A convex planar polygon with its own vertices and the given outward normal.
  void AddFlatPolygon(const std::vector<Vector3d>& corners, const Vector3d& outward) {
    const Vector3d n = outward.normalized();
    const auto base = static_cast<uint32_t>(mesh_.positions.size());
    for (const auto& c : corners) AddVertex(c, n);
    for (size_t i = 1; i + 1 < corners.size(); ++i)
      AddTriangle(base, base + static_cast<uint32_t>(i), base + static_cast<uint32_t>(i + 1));
  }

  void AddBox(const Vector3d& lo, const Vector3d& hi) {
    const double x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
    AddFlatPolygon({{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}}, -Vector3d::UnitZ());
    AddFlatPolygon({{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}}, Vector3d::UnitZ());
    AddFlatPolygon({{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}, -Vector3d::UnitY());
    AddFlatPolygon({{x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}}, Vector3d::UnitY());
    AddFlatPolygon({{x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}}, -Vector3d::UnitX());
    AddFlatPolygon({{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}}, Vector3d::UnitX());
  }

  // A surface of revolution about the local z axis. `profile` holds (r, z) points traversed so
  // that the material lies to the right of the walk (bottom centre outwards, up the outside, in
  // across the top, and down the inside for hollow shapes): the outward normal of a profile
  // segment (dr, dz) is (dz, -dr). Angles 2 pi j / segments start on +x, so rotations by multiples
  // of 2 pi / segments map the vertex set onto itself. The cross-section is scaled by (scale_x,
  // scale_y) (an ellipse) and the result placed by `placement`. Profile corners sharper than 30
  // degrees stay creased; gentler ones are smoothed.
  void AddRevolution(const std::vector<Eigen::Vector2d>& profile, int segments,
                     const Eigen::Isometry3d& placement = Eigen::Isometry3d::Identity(),
                     double scale_x = 1.0, double scale_y = 1.0) {
    const size_t n = profile.size();
    std::vector<Eigen::Vector2d> seg_normal(n - 1);
    for (size_t s = 0; s + 1 < n; ++s) {
      const Eigen::Vector2d d = profile[s + 1] - profile[s];
      seg_normal[s] = Eigen::Vector2d(d.y(), -d.x()).normalized();
    }
    const double crease_cos = std::cos(30.0 * kPi / 180.0);
    auto end_normal = [&](size_t s, size_t other) {
      if (other >= n - 1 || seg_normal[s].dot(seg_normal[other]) < crease_cos) return seg_normal[s];
      return Eigen::Vector2d((seg_normal[s] + seg_normal[other]).normalized());
    };
    for (size_t s = 0; s + 1 < n; ++s) {
      const Eigen::Vector2d n0 = end_normal(s, s - 1);  // s - 1 wraps to a large value for s = 0.
      const Eigen::Vector2d n1 = end_normal(s, s + 1);
      const auto ring0 = static_cast<uint32_t>(mesh_.positions.size());
      AddRing(profile[s], n0, segments, placement, scale_x, scale_y);
      const auto ring1 = static_cast<uint32_t>(mesh_.positions.size());
      AddRing(profile[s + 1], n1, segments, placement, scale_x, scale_y);
      const bool pole0 = profile[s].x() == 0.0;
      const bool pole1 = profile[s + 1].x() == 0.0;
      for (int j = 0; j < segments; ++j) {
        const uint32_t j1 = static_cast<uint32_t>((j + 1) % segments);
        const uint32_t a = ring0 + j, b = ring0 + j1, c = ring1 + j1, d = ring1 + j;
        if (!pole0) AddTriangle(a, b, c);
        if (!pole1) AddTriangle(a, c, d);
      }
    }
  }

  // A tube of radius tube_r around the arc of radius arc_r in the local xz plane, centred at the
  // local origin, from angle phi0 to phi1 (degrees, 0 on +x, 90 on +z); ends left open (they sit
  // inside another part).
  void AddTubeArc(double arc_r, double tube_r, double phi0_deg, double phi1_deg, int arc_steps,
                  int tube_segments, const Eigen::Isometry3d& placement) {
    const auto base = static_cast<uint32_t>(mesh_.positions.size());
    for (int i = 0; i <= arc_steps; ++i) {
      const double phi = (phi0_deg + (phi1_deg - phi0_deg) * i / arc_steps) * kPi / 180.0;
      const Vector3d centre(arc_r * std::cos(phi), 0.0, arc_r * std::sin(phi));
      const Vector3d radial(std::cos(phi), 0.0, std::sin(phi));
      for (int j = 0; j < tube_segments; ++j) {
        const double psi = 2.0 * kPi * j / tube_segments;
        const Vector3d n = std::cos(psi) * radial + std::sin(psi) * Vector3d::UnitY();
        AddVertex(placement * (centre + tube_r * n), placement.linear() * n);
      }
    }
    for (int i = 0; i < arc_steps; ++i) {
      for (int j = 0; j < tube_segments; ++j) {
        const uint32_t j1 = static_cast<uint32_t>((j + 1) % tube_segments);
        const uint32_t a = base + i * tube_segments + j, b = base + i * tube_segments + j1;
        const uint32_t c = base + (i + 1) * tube_segments + j1,
                       d = base + (i + 1) * tube_segments + j;
        AddTriangle(a, b, c);
        AddTriangle(a, c, d);
      }
    }
  }

  // Metres, centred on the bounding box (only along z when `centre_xy` is false: shapes whose
  // symmetry axes pass through x = y = 0 are built there).
  core::TriangleMesh Finish(bool centre_xy) {
    for (auto& p : mesh_.positions) p *= static_cast<float>(kCm);
    Eigen::Vector3f centre = mesh_.Bounds().center();
    if (!centre_xy) centre.head<2>().setZero();
    for (auto& p : mesh_.positions) p -= centre;
    mesh_.Validate("procedural mesh");
    return std::move(mesh_);
  }

 private:
  void AddRing(const Eigen::Vector2d& rz, const Eigen::Vector2d& nrz, int segments,
               const Eigen::Isometry3d& placement, double sx, double sy) {
    for (int j = 0; j < segments; ++j) {
      const double theta = 2.0 * kPi * j / segments;
      const double c = std::cos(theta), s = std::sin(theta);
      const Vector3d p(sx * rz.x() * c, sy * rz.x() * s, rz.y());
      const Vector3d n = Vector3d(nrz.x() * c / sx, nrz.x() * s / sy, nrz.y()).normalized();
      AddVertex(placement * p, placement.linear() * n);
    }
  }
  void AddVertex(const Vector3d& p, const Vector3d& n) {
    mesh_.positions.push_back(p.cast<float>());
    mesh_.normals.push_back(n.normalized().cast<float>());
  }
  // Counter-clockwise seen from outside, decided by the vertex normals.
  void AddTriangle(uint32_t a, uint32_t b, uint32_t c) {
    const Vector3f& pa = mesh_.positions[a];
    const Vector3f face = (mesh_.positions[b] - pa).cross(mesh_.positions[c] - pa);
    const Vector3f n = mesh_.normals[a] + mesh_.normals[b] + mesh_.normals[c];
    if (face.dot(n) < 0) std::swap(b, c);
    mesh_.triangles.push_back({a, b, c});
    mesh_.triangle_materials.push_back(static_cast<uint32_t>(std::max(material_, 0)));
  }

  core::TriangleMesh mesh_;
  int material_ = 0;
};

// A box of half-widths (hx, hy) and wall height h with a gable roof rising by roof_h to a ridge
// along x, and a thin sealing fin on the ridge (the shape of a milk or juice carton), in cm.
void AddCarton(MeshBuilder& b, double hx, double hy, double h, double roof_h, double fin_h) {
  const double top = h + roof_h;
  b.AddFlatPolygon({{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}}, -Vector3d::UnitZ());
  b.AddFlatPolygon({{-hx, -hy, 0}, {hx, -hy, 0}, {hx, -hy, h}, {-hx, -hy, h}}, -Vector3d::UnitY());
  b.AddFlatPolygon({{-hx, hy, 0}, {hx, hy, 0}, {hx, hy, h}, {-hx, hy, h}}, Vector3d::UnitY());
  // The end walls carry the gable triangles: one pentagon each.
  b.AddFlatPolygon({{-hx, -hy, 0}, {-hx, hy, 0}, {-hx, hy, h}, {-hx, 0, top}, {-hx, -hy, h}},
                   -Vector3d::UnitX());
  b.AddFlatPolygon({{hx, -hy, 0}, {hx, hy, 0}, {hx, hy, h}, {hx, 0, top}, {hx, -hy, h}},
                   Vector3d::UnitX());
  b.AddFlatPolygon({{-hx, -hy, h}, {hx, -hy, h}, {hx, 0, top}, {-hx, 0, top}},
                   Vector3d(0, -roof_h, hy));
  b.AddFlatPolygon({{-hx, hy, h}, {hx, hy, h}, {hx, 0, top}, {-hx, 0, top}},
                   Vector3d(0, roof_h, hy));
  b.AddBox({-hx, -0.25, top - 0.6}, {hx, 0.25, top + fin_h});
}

std::vector<Eigen::Vector2d> CylinderProfile(double r, double z0, double z1) {
  return {{0, z0}, {r, z0}, {r, z1}, {0, z1}};
}

ZooObject MakeProcedural(const std::string& name) {
  ZooObject o;
  o.name = name;
  o.family = "procedural";
  o.resting_rotations = {Eigen::Matrix3d::Identity()};
  MeshBuilder b;
  bool centre_xy = false;
  if (name == "milk_carton") {
    // 1 l carton: 7 x 7 cm base, 19.5 cm walls, gable top. Rz(180) maps it onto itself.
    o.description = "milk carton: 7 x 7 x 19.5 cm box with gable top and fin (symmetry Rz 180)";
    b.UseMaterial(b.AddMaterial("carton", {0.92f, 0.92f, 0.88f}));
    AddCarton(b, 3.5, 3.5, 19.5, 3.0, 0.8);
    o.symmetries_discrete = {Eigen::Isometry3d(Turn(180, Vector3d::UnitZ()))};
    o.resting_rotations.push_back(Turn(90, Vector3d::UnitY()));
    o.resting_rotations.push_back(Turn(-90, Vector3d::UnitY()));
    o.resting_rotations.push_back(Turn(90, Vector3d::UnitX()));
    o.resting_rotations.push_back(Turn(-90, Vector3d::UnitX()));
  } else if (name == "juice_carton") {
    // 1.5 l carton with a screw cap on one roof slope, which breaks every symmetry.
    o.description = "juice carton: 9 x 6 x 20 cm box with gable top and screw cap (no symmetry)";
    b.UseMaterial(b.AddMaterial("carton", {0.95f, 0.6f, 0.15f}));
    AddCarton(b, 4.5, 3.0, 20.0, 2.4, 0.6);
    b.UseMaterial(b.AddMaterial("cap", {0.2f, 0.45f, 0.9f}));
    Eigen::Isometry3d cap = Eigen::Isometry3d::Identity();
    cap.translation() = Vector3d(2.2, -1.5, 0.0);
    b.AddRevolution(CylinderProfile(1.4, 20.0, 22.8), 24, cap);
    centre_xy = true;
    o.resting_rotations.push_back(Turn(90, Vector3d::UnitY()));
    o.resting_rotations.push_back(Turn(-90, Vector3d::UnitY()));
    o.resting_rotations.push_back(Turn(-90, Vector3d::UnitX()));
  } else if (name == "cup") {
    // Coffee cup: tapered hollow wall 0.4 cm thick, 9.5 cm high, and a handle (mirror symmetry
    // only, which is not a rigid motion: no BOP symmetry).
    o.description = "coffee cup with handle: 8 cm rim, 9.5 cm high (no symmetry)";
    b.UseMaterial(b.AddMaterial("ceramic", {0.9f, 0.88f, 0.82f}));
    b.AddRevolution({{0, 0}, {3.2, 0}, {4.0, 9.5}, {3.6, 9.5}, {2.85, 0.6}, {0, 0.6}}, 48);
    Eigen::Isometry3d handle = Eigen::Isometry3d::Identity();
    handle.translation() = Vector3d(3.7, 0.0, 5.0);
    b.AddTubeArc(2.6, 0.55, -80.0, 80.0, 16, 12, handle);
    centre_xy = true;
    o.resting_rotations.push_back(Turn(180, Vector3d::UnitX()));
  } else if (name == "shampoo") {
    // Elliptic bottle (6.4 x 3.6 cm) with a shoulder and a cap: Rz(180) maps it onto itself.
    o.description = "shampoo bottle: elliptic 6.4 x 3.6 x 16 cm body and cap (symmetry Rz 180)";
    b.UseMaterial(b.AddMaterial("bottle", {0.3f, 0.55f, 0.85f}));
    b.AddRevolution({{0, 0},
                     {0.9, 0},
                     {1.0, 0.4},
                     {1.0, 12.5},
                     {0.92, 14.0},
                     {0.7, 15.2},
                     {0.38, 16.0},
                     {0, 16.0}},
                    48, Eigen::Isometry3d::Identity(), 3.2, 1.8);
    b.UseMaterial(b.AddMaterial("cap", {0.95f, 0.95f, 0.95f}));
    b.AddRevolution({{0, 15.8}, {1.1, 15.8}, {1.1, 18.6}, {0.9, 19.0}, {0, 19.0}}, 48);
    o.symmetries_discrete = {Eigen::Isometry3d(Turn(180, Vector3d::UnitZ()))};
    o.resting_rotations.push_back(Turn(90, Vector3d::UnitX()));
    o.resting_rotations.push_back(Turn(-90, Vector3d::UnitX()));
  } else if (name == "camera") {
    // Compact system camera: body, offset lens, viewfinder hump, grip and shutter button.
    o.description = "camera: 13 x 7 x 10 cm body with 6 cm lens, grip and button (no symmetry)";
    b.UseMaterial(b.AddMaterial("body", {0.12f, 0.12f, 0.13f}));
    b.AddBox({-6.5, -3.5, 0}, {6.5, 3.5, 8.0});
    b.AddBox({-4.0, -2.5, 8.0}, {1.0, 2.5, 10.0});
    b.AddBox({4.0, -4.8, 0.5}, {6.5, -3.5, 7.5});
    b.UseMaterial(b.AddMaterial("lens", {0.25f, 0.25f, 0.27f}));
    Eigen::Isometry3d lens = Eigen::Isometry3d::Identity();
    lens.linear() = Turn(90, Vector3d::UnitX());  // Lens axis (local +z) along the body's -y.
    lens.translation() = Vector3d(-1.5, -3.5, 4.0);
    b.AddRevolution({{0, -0.5},
                     {3.0, -0.5},
                     {3.0, 4.0},
                     {3.5, 4.0},
                     {3.5, 6.0},
                     {2.6, 6.0},
                     {2.6, 5.6},
                     {0, 5.6}},
                    40, lens);
    b.UseMaterial(b.AddMaterial("button", {0.75f, 0.1f, 0.1f}));
    Eigen::Isometry3d button = Eigen::Isometry3d::Identity();
    button.translation() = Vector3d(4.6, -1.0, 0.0);
    b.AddRevolution(CylinderProfile(0.8, 7.9, 8.7), 16, button);
    centre_xy = true;
    o.resting_rotations.push_back(Turn(-90, Vector3d::UnitX()));
  } else if (name == "joystick") {
    // Square base, rubber gaiter, stick and ball knob, all centred: 4-fold symmetry about z.
    o.description = "joystick: 15 x 15 cm base, 18 cm high stick with ball knob (symmetry Rz 90)";
    b.UseMaterial(b.AddMaterial("base", {0.22f, 0.22f, 0.24f}));
    b.AddBox({-7.5, -7.5, 0}, {7.5, 7.5, 3.5});
    b.UseMaterial(b.AddMaterial("stick", {0.08f, 0.08f, 0.08f}));
    b.AddRevolution(
        {{0, 3.4}, {3.0, 3.4}, {2.4, 4.6}, {1.4, 5.8}, {0.9, 6.2}, {0.9, 15.0}, {0, 15.0}}, 32);
    b.UseMaterial(b.AddMaterial("knob", {0.8f, 0.12f, 0.1f}));
    std::vector<Eigen::Vector2d> knob;
    for (int i = 0; i <= 12; ++i) {
      const double a = kPi * i / 12;
      knob.emplace_back(i == 0 || i == 12 ? 0.0 : 2.2 * std::sin(a), 15.8 - 2.2 * std::cos(a));
    }
    b.AddRevolution(knob, 32);
    o.symmetries_discrete = {Eigen::Isometry3d(Turn(90, Vector3d::UnitZ())),
                             Eigen::Isometry3d(Turn(180, Vector3d::UnitZ())),
                             Eigen::Isometry3d(Turn(270, Vector3d::UnitZ()))};
  } else if (name == "can") {
    // Food can: a cylinder with identical bevelled rims at both ends, so any rotation about its
    // axis and the half turn about x map it onto itself.
    o.description = "can: 6.6 cm diameter, 11 cm high cylinder (continuous symmetry about z)";
    b.UseMaterial(b.AddMaterial("tin", {0.75f, 0.75f, 0.78f}));
    b.AddRevolution({{0, 0}, {3.0, 0}, {3.3, 0.35}, {3.3, 10.65}, {3.0, 11.0}, {0, 11.0}}, 64);
    o.symmetries_discrete = {Eigen::Isometry3d(Turn(180, Vector3d::UnitX()))};
    o.symmetries_continuous = {ContinuousSymmetry{}};
  } else {
    POSEBENCH_CHECK(false);
  }
  o.mesh = b.Finish(centre_xy);
  return o;
}

// A Debian mesh and how it becomes a zoo object: the rotation turning the file's frame into ours
// (+z up), and the object's largest extent in metres.
struct DebianModel {
  const char* name;
  const char* data_id;  // core/data_paths.h
  const char* description;
  Eigen::Matrix3d R_model_from_file;
  double largest_extent_m;
  int only_material = -1;  // Keep only the triangles of this material (-1: all).
};

const std::vector<DebianModel>& DebianModels() {
  static const std::vector<DebianModel> models = {
      {"duck", "duck", "rubber duck (assimp-testmodels Collada/duck.dae), textured",
       Turn(90, Vector3d::UnitX()), 0.12},
      // teapots.DAE holds three teapots, one material each: the first (blue, patterned) is ours.
      {"teapot", "teapots", "teapot (the blue one of assimp-testmodels Collada/teapots.DAE)",
       Turn(90, Vector3d::UnitX()), 0.22, 0},
      {"spider", "spider", "toy spider (assimp-testmodels OBJ/spider.obj), textured",
       Turn(90, Vector3d::UnitX()), 0.16},
      {"wuson", "wuson", "Wuson figurine (assimp-testmodels OBJ/WusonOBJ.obj)",
       Turn(90, Vector3d::UnitX()), 0.14},
      {"bunny", "bunny", "Stanford bunny (glmark2-data bunny.obj)", Turn(90, Vector3d::UnitX()),
       0.15},
      {"cat", "cat", "lying cat figurine (glmark2-data cat.3ds)", Turn(180, Vector3d::UnitX()),
       0.18},
      {"horse", "horse", "rearing horse figurine (glmark2-data horse.3ds)",
       Turn(180, Vector3d::UnitX()), 0.22},
  };
  return models;
}

const std::vector<std::string>& ProceduralNames() {
  static const std::vector<std::string> names = {"milk_carton", "juice_carton", "cup", "shampoo",
                                                 "camera",      "joystick",     "can"};
  return names;
}

// Drops the triangles of other materials and the vertices no triangle uses.
void KeepMaterial(core::TriangleMesh& mesh, uint32_t material) {
  if (mesh.triangle_materials.empty()) return;
  std::vector<int64_t> remap(mesh.num_vertices(), -1);
  core::TriangleMesh out;
  out.materials = mesh.materials;
  auto keep_vertex = [&](uint32_t v) {
    if (remap[v] < 0) {
      remap[v] = static_cast<int64_t>(out.positions.size());
      out.positions.push_back(mesh.positions[v]);
      if (!mesh.normals.empty()) out.normals.push_back(mesh.normals[v]);
      if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[v]);
    }
    return static_cast<uint32_t>(remap[v]);
  };
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    if (mesh.triangle_materials[t] != material) continue;
    const auto& tri = mesh.triangles[t];
    out.triangles.push_back({keep_vertex(tri[0]), keep_vertex(tri[1]), keep_vertex(tri[2])});
    out.triangle_materials.push_back(material);
  }
  mesh = std::move(out);
}

ZooObject LoadDebian(const DebianModel& model) {
  ZooObject o;
  o.name = model.name;
  o.family = "debian";
  o.description = model.description;
  o.resting_rotations = {Eigen::Matrix3d::Identity()};
  o.mesh = core::LoadMesh(core::RequireDataFile(model.data_id));
  if (model.only_material >= 0) KeepMaterial(o.mesh, static_cast<uint32_t>(model.only_material));
  const Eigen::Matrix3f r = model.R_model_from_file.cast<float>();
  for (auto& p : o.mesh.positions) p = r * p;
  for (auto& n : o.mesh.normals) n = r * n;
  const Eigen::AlignedBox3f box = o.mesh.Bounds();
  const Vector3f centre = box.center();
  const float scale = static_cast<float>(model.largest_extent_m) / box.sizes().maxCoeff();
  for (auto& p : o.mesh.positions) p = (p - centre) * scale;
  o.mesh.Validate(model.name);
  return o;
}

}  // namespace

const std::vector<std::string>& ZooObjectNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const auto& m : DebianModels()) all.emplace_back(m.name);
    for (const auto& n : ProceduralNames()) all.push_back(n);
    return all;
  }();
  return names;
}

ZooObject MakeDistractor(core::Rng& rng, double size_min_m, double size_max_m) {
  ZooObject o;
  o.family = "distractor";
  o.resting_rotations = {Eigen::Matrix3d::Identity()};
  MeshBuilder b;
  const Vector3f rgb(static_cast<float>(rng.Uniform(0.1, 0.95)),
                     static_cast<float>(rng.Uniform(0.1, 0.95)),
                     static_cast<float>(rng.Uniform(0.1, 0.95)));
  b.UseMaterial(b.AddMaterial("distractor", rgb));
  const double lo_cm = size_min_m / kCm, hi_cm = size_max_m / kCm;
  const double sx = rng.Uniform(lo_cm, hi_cm), sy = rng.Uniform(lo_cm, hi_cm);
  const double sz = rng.Uniform(lo_cm, hi_cm);
  switch (rng.UniformInt(3)) {
    case 0:
      o.name = "box";
      b.AddBox({-0.5 * sx, -0.5 * sy, 0}, {0.5 * sx, 0.5 * sy, sz});
      break;
    case 1:
      o.name = "cylinder";
      b.AddRevolution(CylinderProfile(0.5 * sx, 0, sz), 24);
      break;
    default: {
      o.name = "ellipsoid";
      std::vector<Eigen::Vector2d> profile;
      for (int i = 0; i <= 10; ++i) {
        const double a = kPi * i / 10;
        profile.emplace_back(i == 0 || i == 10 ? 0.0 : std::sin(a), -0.5 * sz * std::cos(a));
      }
      b.AddRevolution(profile, 20, Eigen::Isometry3d::Identity(), 0.5 * sx, 0.5 * sy);
      break;
    }
  }
  o.mesh = b.Finish(false);
  o.description = "distractor " + o.name;
  o.diameter_m = std::sqrt(sx * sx + sy * sy + sz * sz) * kCm;  // Bounding-box diagonal (bound).
  return o;
}

double Diameter_m(const std::vector<Vector3f>& points) {
  if (points.size() < 2) return 0.0;
  // A first pair from the bounding-box centre: p0 farthest from it, p1 farthest from p0.
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p.cast<double>());
  const Vector3d c = box.center();
  auto farthest = [&](const Vector3d& from) {
    double best = -1.0;
    Vector3d arg = from;
    for (const auto& p : points) {
      const double d = (p.cast<double>() - from).squaredNorm();
      if (d > best) best = d, arg = p.cast<double>();
    }
    return arg;
  };
  const Vector3d p0 = farthest(c);
  double diameter = (farthest(p0) - p0).norm();
  // Any pair longer than `diameter` has a point farther than diameter / 2 from c (triangle
  // inequality), so only those points need pairing with all others.
  for (const auto& p : points) {
    const Vector3d pd = p.cast<double>();
    if ((pd - c).norm() <= 0.5 * diameter) continue;
    for (const auto& q : points) diameter = std::max(diameter, (q.cast<double>() - pd).norm());
  }
  return diameter;
}

std::shared_ptr<const ZooObject> GetZooObject(std::string_view name, std::string_view where) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const ZooObject>, std::less<>> cache;
  const std::vector<std::string>& names = ZooObjectNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw core::Error::BadInput(
        where, core::StrCat("unknown object '", name, "'; one of: ", core::StrJoin(names, ", ")));
  }
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  ZooObject object;
  bool debian = false;
  for (const auto& model : DebianModels()) {
    if (model.name == name) {
      object = LoadDebian(model);
      debian = true;
    }
  }
  if (!debian) object = MakeProcedural(std::string(name));
  object.diameter_m = Diameter_m(object.mesh.positions);
  auto shared = std::make_shared<const ZooObject>(std::move(object));
  cache.emplace(std::string(name), shared);
  return shared;
}

}  // namespace posebench::scenes
