// The objects of the object_rgbd datasets (Hough-forest paper, Sec. III; Tejani et al.'s household
// categories): real meshes from the Debian packages assimp-testmodels and glmark2-data, and
// procedural texture-less household shapes built in code with exact symmetries. Every object comes
// in its model frame (metres, +z up when standing upright, origin at the bounding-box centre),
// scaled to a realistic size (5-30 cm), with its diameter, its BOP-style symmetries and the
// rotations in which it rests stably on a table.
//
//   std::shared_ptr<const ZooObject> can = GetZooObject("can", "objects.names[6]");
//   can->symmetries_continuous[0].axis  // (0, 0, 1)
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "core/mesh.h"
#include "core/rng.h"

namespace posebench::scenes {

// A continuous rotational symmetry, BOP's {axis, offset}: rotating the model by any angle about
// the line through offset along axis maps it onto itself.
struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();     // Unit, model frame.
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // A point of the axis, model frame.
};

struct ZooObject {
  std::string name;         // Config name, e.g. "duck", "milk_carton".
  std::string family;       // "debian" (a mesh file) or "procedural" (built in code).
  std::string description;  // One line, for docs.
  core::TriangleMesh mesh;  // Model frame, metres; materials carry colours (and textures).
  double diameter_m = 0.0;  // Largest vertex-to-vertex distance (BOP "diameter").
  // Proper rigid transforms T (model frame, metres) with T(model) = model, identity excluded
  // (BOP's symmetries_discrete, which stores them as row-major 4x4 in millimetres).
  std::vector<Eigen::Isometry3d> symmetries_discrete;
  std::vector<ContinuousSymmetry> symmetries_continuous;
  // Rotations R_table_from_model under which the object rests stably on a horizontal plane
  // (world +z up); the first is upright (identity). A resting object is R * model, lifted so its
  // lowest vertex touches the plane, then turned about +z.
  std::vector<Eigen::Matrix3d> resting_rotations;
};

// Every zoo object's name: the Debian meshes first, then the procedural shapes.
const std::vector<std::string>& ZooObjectNames();
// The object named `name`, built or loaded once per process (thread-safe). Throws a bad-input
// Error naming `where` for an unknown name, and naming the file (with the Debian package to
// install) when a mesh file is missing.
std::shared_ptr<const ZooObject> GetZooObject(std::string_view name, std::string_view where);

// A distractor: a box, cylinder or ellipsoid of uniform colour with sides drawn from
// [size_min_m, size_max_m], in the zoo's model-frame conventions (upright only). `rng` is the
// caller's stream (core/rng.h). Its diameter_m is the bounding-box diagonal, an upper bound
// (distractors are never scored).
ZooObject MakeDistractor(core::Rng& rng, double size_min_m, double size_max_m);

// Largest distance between two of `points` (exact; O(n k) with k the points far from the centre).
double Diameter_m(const std::vector<Eigen::Vector3f>& points);

}  // namespace posebench::scenes
