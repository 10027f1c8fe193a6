#include "bodymodels/pictures.h"

#include <algorithm>

#include "bodymodels/body_model.h"
#include "bodymodels/capsule_body.h"
#include "bodymodels/geodesics.h"
#include "bodymodels/internal/preview.h"
#include "bodymodels/lbs.h"
#include "bodymodels/parts.h"
#include "bodymodels/retarget.h"
#include "bodymodels/shapes.h"
#include "bodymodels/spheres.h"
#include "core/png.h"

namespace posebench::bodymodels {
namespace {

using internal::PreviewCanvas;

void DrawSkeleton(PreviewCanvas& canvas, const std::array<Eigen::Vector3d, kNumJoints>& joints,
                  const Eigen::Matrix3f& view, float scale, Eigen::Vector2f offset) {
  for (int j = 1; j < kNumJoints; ++j)
    canvas.DrawLine(joints[static_cast<size_t>(JointParent(j))].cast<float>(),
                    joints[static_cast<size_t>(j)].cast<float>(), view, scale, offset,
                    Eigen::Vector3f(0, 0, 0));
  for (const auto& p : joints)
    canvas.DrawDisc(p.cast<float>(), view, scale, offset, 2.5f, Eigen::Vector3f(0, 0, 0));
}

std::array<Eigen::Vector3d, kNumJoints> RestJoints(const Rig& rig) {
  std::array<Eigen::Vector3d, kNumJoints> joints;
  for (int j = 0; j < kNumJoints; ++j)
    joints[static_cast<size_t>(j)] = rig.joints_m[static_cast<size_t>(j)].cast<double>();
  return joints;
}

std::filesystem::path Save(const std::filesystem::path& folder, const char* name,
                           const PreviewCanvas& canvas, std::vector<std::filesystem::path>& files) {
  const auto path = folder / name;
  core::WritePng(path, canvas.image());
  files.push_back(path);
  return path;
}

}  // namespace

std::vector<std::filesystem::path> WriteBodyPictures(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  std::vector<std::filesystem::path> files;
  const BodyModel body = LoadMakeHumanBody();
  const core::TriangleMesh& mesh = body.rest_mesh;
  const size_t n = mesh.num_vertices();
  const std::vector<Eigen::Vector3f> grey(n, Eigen::Vector3f(0.85f, 0.8f, 0.75f));

  {  // The 15 shapes side by side, on a common scale (1 px = 5 mm), each placed by its own width.
    const auto& shapes = StandardBodyShapes();
    std::vector<BodyModel> shaped;
    float width_px = 20.0f;
    for (const BodyShape& shape : shapes) {
      shaped.push_back(ApplyBodyShape(body, shape));
      width_px += 200.0f * shaped.back().rest_mesh.Bounds().sizes().x() + 10.0f;
    }
    PreviewCanvas canvas(static_cast<int>(width_px), 440);
    float x = 10.0f;
    for (const BodyModel& b : shaped) {
      const float half = 100.0f * b.rest_mesh.Bounds().sizes().x();
      canvas.DrawMesh(b.rest_mesh, grey, internal::FrontView(), 200.0f,
                      Eigen::Vector2f(x + half, 420.0f));
      x += 2.0f * half + 10.0f;
    }
    Save(folder, "shapes.png", canvas, files);
  }
  {  // Parts, front and back.
    const std::vector<int32_t> parts = LabelBodyParts(mesh, body.rig);
    std::vector<Eigen::Vector3f> colour(n);
    for (size_t v = 0; v < n; ++v) colour[v] = internal::LabelColour(parts[v]);
    PreviewCanvas canvas(900, 460);
    canvas.DrawMesh(mesh, colour, internal::FrontView(), 260.0f, Eigen::Vector2f(225, 445));
    canvas.DrawMesh(mesh, colour, internal::BackView(), 260.0f, Eigen::Vector2f(675, 445));
    Save(folder, "parts_front_back.png", canvas, files);
  }
  {  // Skinning weights of four joints.
    const Joint shown[4] = {Joint::kShoulderLeft, Joint::kElbowRight, Joint::kSpine,
                            Joint::kKneeLeft};
    PreviewCanvas canvas(4 * 300, 460);
    for (int k = 0; k < 4; ++k) {
      std::vector<Eigen::Vector3f> colour(n);
      for (size_t v = 0; v < n; ++v) {
        float w = 0.0f;
        for (int i = 0; i < kMaxInfluences; ++i)
          if (body.rig.weights[v].joints[static_cast<size_t>(i)] == Index(shown[k]))
            w = body.rig.weights[v].weights[static_cast<size_t>(i)];
        colour[v] = internal::HeatColour(w);
      }
      const Eigen::Vector2f offset(150.0f + 300.0f * static_cast<float>(k), 445.0f);
      canvas.DrawMesh(mesh, colour, internal::FrontView(), 260.0f, offset);
      DrawSkeleton(canvas, RestJoints(body.rig), internal::FrontView(), 260.0f, offset);
    }
    Save(folder, "weights.png", canvas, files);
  }
  {  // One frame of each BVH file, posed and seen from the front, with the retargeted skeleton.
    PreviewCanvas canvas(3 * 360, 480);
    int k = 0;
    for (const std::string& id : MocapClipIds()) {
      const MotionClip clip = LoadMocapClip(id, body.rig);
      const size_t frame = clip.poses.size() / 3;
      PoseVector theta = clip.poses[frame];
      // Centre the root horizontally for the picture.
      theta[kTranslationParameter] -= PoseJoints(body.rig, theta)[0].x();
      theta[kTranslationParameter + 2] -= PoseJoints(body.rig, theta)[0].z();
      core::TriangleMesh posed = mesh;
      posed.positions = PoseVertices(mesh.positions, body.rig, theta);
      const float floor = posed.Bounds().min().y();
      const Eigen::Vector2f offset(180.0f + 360.0f * static_cast<float>(k),
                                   460.0f + 260.0f * floor);
      canvas.DrawMesh(posed, grey, internal::FrontView(), 260.0f, offset);
      DrawSkeleton(canvas, PoseJoints(body.rig, theta), internal::FrontView(), 260.0f, offset);
      ++k;
    }
    Save(folder, "poses.png", canvas, files);
  }
  {  // Geodesic distance from one vertex (the left hand's nearest vertex), front and back.
    const MeshGraph graph = BuildMeshGraph(mesh);
    uint32_t source = 0;
    double best = 1e300;
    const Eigen::Vector3f hand = body.rig.joints_m[static_cast<size_t>(Index(Joint::kHandLeft))];
    for (uint32_t v = 0; v < n; ++v)
      if ((mesh.positions[v] - hand).norm() < best)
        best = (mesh.positions[v] - hand).norm(), source = v;
    const std::vector<double> d = GeodesicDistances(graph, source);
    const double far = *std::max_element(d.begin(), d.end());
    std::vector<Eigen::Vector3f> colour(n);
    for (size_t v = 0; v < n; ++v) {
      // Bands of 10 cm in alternating brightness over the ramp.
      const float band = (static_cast<int>(d[v] / 0.1) % 2 == 0) ? 1.0f : 0.75f;
      colour[v] = band * internal::HeatColour(static_cast<float>(d[v] / far));
    }
    PreviewCanvas canvas(900, 460);
    canvas.DrawMesh(mesh, colour, internal::FrontView(), 260.0f, Eigen::Vector2f(225, 445));
    canvas.DrawMesh(mesh, colour, internal::BackView(), 260.0f, Eigen::Vector2f(675, 445));
    Save(folder, "geodesic.png", canvas, files);
  }
  {  // Intersection spheres inside the legs (mesh drawn pale, spheres as discs of their radius).
    const auto spheres = LegIntersectionSpheres(mesh, body.rig);
    PreviewCanvas canvas(450, 460);
    canvas.DrawMesh(mesh, grey, internal::FrontView(), 260.0f, Eigen::Vector2f(225, 445));
    for (const auto& s : spheres)
      canvas.DrawDisc(
          s.center_m, internal::FrontView(), 260.0f, Eigen::Vector2f(225, 445), 260.0f * s.radius_m,
          s.limb % 2 ? Eigen::Vector3f(0.9f, 0.3f, 0.2f) : Eigen::Vector3f(0.2f, 0.4f, 0.9f));
    Save(folder, "spheres.png", canvas, files);
  }
  {  // The procedural capsule body with its parts.
    const BodyModel capsule = MakeCapsuleBody();
    const std::vector<int32_t> parts = LabelBodyParts(capsule.rest_mesh, capsule.rig);
    std::vector<Eigen::Vector3f> colour(capsule.rest_mesh.num_vertices());
    for (size_t v = 0; v < colour.size(); ++v) colour[v] = internal::LabelColour(parts[v]);
    PreviewCanvas canvas(450, 480);
    canvas.DrawMesh(capsule.rest_mesh, colour, internal::FrontView(), 260.0f,
                    Eigen::Vector2f(225, 465));
    DrawSkeleton(canvas, RestJoints(capsule.rig), internal::FrontView(), 260.0f,
                 Eigen::Vector2f(225, 465));
    Save(folder, "capsule.png", canvas, files);
  }
  return files;
}

}  // namespace posebench::bodymodels
