#include "fitting/fit_body.h"

#include "core/error.h"

namespace posebench::fitting {

FitBody::FitBody(const bodymodels::BodyModel& body, const bodymodels::SphereOptions& sphere_options)
    : body_(&body) {
  if (body.rig.weights.size() != body.rest_mesh.num_vertices())
    throw core::Error::BadInput(core::StrCat("FitBody: ", body.name),
                                "the rig has no skinning weights for every vertex");
  if (body.rest_mesh.normals.size() == body.rest_mesh.num_vertices()) {
    rest_normals_ = body.rest_mesh.normals;
  } else {
    core::TriangleMesh mesh;
    mesh.positions = body.rest_mesh.positions;
    mesh.triangles = body.rest_mesh.triangles;
    mesh.ComputeVertexNormals();
    rest_normals_ = std::move(mesh.normals);
  }
  spheres_ = bodymodels::LegIntersectionSpheres(body.rest_mesh, body.rig, sphere_options);
}

}  // namespace posebench::fitting
