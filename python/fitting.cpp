// posebench.fit and posebench.learn_pose_prior (docs/python.md): the body-model fitter of
// fitting/fit_pose.h (MSIG paper §4, Eq. 22) on correspondences from any method, and the Gaussian
// pose prior of Eq. 20 learned from poses. Bodies are loaded and prepared once per process.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bodymodels/body_model.h"
#include "bodymodels/capsule_body.h"
#include "core/error.h"
#include "core/strings.h"
#include "fitting/correspondence.h"
#include "fitting/fit_body.h"
#include "fitting/fit_pose.h"
#include "fitting/pose_prior.h"
#include "python/bindings.h"

namespace posebench::python {
namespace {

namespace fs = std::filesystem;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The prior when none is given: every pose rotation at the rest pose, 1 rad standard deviation
// (as an untrained correspondence-fit model's, methods/correspondence_fit.cpp).
constexpr double kDefaultPriorStddevRad = 1.0;

// A body and its FitBody, which points at it: both live here, at a fixed address.
struct PreparedBody {
  explicit PreparedBody(bodymodels::BodyModel&& loaded) : model(std::move(loaded)), body(model) {}
  bodymodels::BodyModel model;
  fitting::FitBody body;
};

// Loads `name` on its first use (MakeHuman takes seconds); later calls return the same body.
const fitting::FitBody& CachedBody(const std::string& name) {
  if (name != "makehuman" && name != "capsule")
    throw core::Error::BadInput("body",
                                core::StrCat("unknown body '", name, "' (makehuman or capsule)"));
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<PreparedBody>> bodies;
  const std::lock_guard lock(mutex);
  auto& slot = bodies[name];
  if (!slot) {
    slot = std::make_unique<PreparedBody>(name == "capsule" ? bodymodels::MakeCapsuleBody()
                                                            : bodymodels::LoadMakeHumanBody());
  }
  return slot->body;
}

// An (N, 3) array of finite-or-not points, as Vector3d.
std::vector<Eigen::Vector3d> PointsArgument(const py::handle& value, const char* name) {
  const auto a = DoubleArray::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw core::Error::BadInput(name, "must be an (N, 3) array of camera-frame metres");
  std::vector<Eigen::Vector3d> points(a.shape(0));
  const double* p = a.data();
  for (size_t i = 0; i < points.size(); ++i) points[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  return points;
}

// θ rows of a (K, 96) array.
std::vector<bodymodels::PoseVector> ThetasArgument(const py::handle& value, const char* name) {
  const auto a = DoubleArray::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(1) != bodymodels::kNumPoseParameters)
    throw core::Error::BadInput(
        name, core::StrCat("must be a (K, ", bodymodels::kNumPoseParameters, ") array of poses"));
  std::vector<bodymodels::PoseVector> thetas(a.shape(0));
  const double* p = a.data();
  for (size_t k = 0; k < thetas.size(); ++k) {
    for (int i = 0; i < bodymodels::kNumPoseParameters; ++i)
      thetas[k][i] = p[k * bodymodels::kNumPoseParameters + i];
  }
  return thetas;
}

fitting::GaussianPosePrior PriorArgument(const py::object& prior) {
  if (prior.is_none()) return fitting::GaussianPosePrior::Isotropic(kDefaultPriorStddevRad);
  if (py::isinstance<py::str>(prior) ||
      py::isinstance(prior, py::module_::import("os").attr("PathLike")))
    return fitting::GaussianPosePrior::Load(prior.cast<fs::path>());
  return fitting::GaussianPosePrior::Learn(ThetasArgument(prior, "prior"));
}

py::dict Fit(const py::object& points, const py::object& vertices, const py::object& weights,
             const py::object& depth_points, const std::string& body_name,
             const py::object& prior_argument, int icp_iterations, int max_iterations,
             double prior_weight, int max_correspondences) {
  const std::vector<Eigen::Vector3d> observed = PointsArgument(points, "points");
  const size_t n = observed.size();
  const auto v = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(vertices);
  if (!v || v.ndim() != 1 || static_cast<size_t>(v.shape(0)) != n)
    throw core::Error::BadInput("vertices", core::StrCat("must be an (N,) array of vertex indices, "
                                                         "N = ",
                                                         n, " as points"));
  std::vector<double> w(n, 1.0);
  if (!weights.is_none()) {
    const auto a = DoubleArray::ensure(weights);
    if (!a || a.ndim() != 1 || static_cast<size_t>(a.shape(0)) != n)
      throw core::Error::BadInput("weights",
                                  core::StrCat("must be an (N,) array, N = ", n, " as points"));
    w.assign(a.data(), a.data() + n);
  }
  std::vector<Eigen::Vector3d> depth;
  if (!depth_points.is_none()) depth = PointsArgument(depth_points, "depth_points");
  if (icp_iterations < 0) throw core::Error::BadInput("icp_iterations", "must be >= 0");
  if (max_iterations < 1) throw core::Error::BadInput("max_iterations", "must be >= 1");
  if (!(prior_weight >= 0.0)) throw core::Error::BadInput("prior_weight", "must be >= 0");
  if (max_correspondences < 0) throw core::Error::BadInput("max_correspondences", "must be >= 0");
  const fitting::GaussianPosePrior prior = PriorArgument(prior_argument);

  fitting::FitOptions options;
  options.icp_iterations = icp_iterations;
  options.max_iterations = max_iterations;
  options.prior_weight = prior_weight;
  options.max_correspondences = max_correspondences;
  fitting::FitResult fit;
  {
    py::gil_scoped_release release;
    const fitting::FitBody& body = CachedBody(body_name);
    std::vector<fitting::Correspondence> correspondences(n);
    const int64_t* index = v.data();
    for (size_t i = 0; i < n; ++i) {
      if (index[i] < 0 || static_cast<size_t>(index[i]) >= body.num_vertices())
        throw core::Error::BadInput(core::StrCat("vertices[", i, "]"),
                                    core::StrCat(index[i], " is not a vertex of the ", body_name,
                                                 " body (", body.num_vertices(), " vertices)"));
      correspondences[i] = {observed[i], static_cast<uint32_t>(index[i]), w[i]};
    }
    fit = fitting::FitPose(body, correspondences, prior, options, depth);
  }

  py::array_t<double> theta(bodymodels::kNumPoseParameters);
  for (int i = 0; i < bodymodels::kNumPoseParameters; ++i) theta.mutable_data()[i] = fit.theta[i];
  py::array_t<double> joints({static_cast<py::ssize_t>(bodymodels::kNumJoints), py::ssize_t{3}});
  auto r = joints.mutable_unchecked<2>();
  for (int j = 0; j < bodymodels::kNumJoints; ++j) {
    for (int c = 0; c < 3; ++c) r(j, c) = fit.joints_m[j][c];
  }
  const fitting::FitSummary& s = fit.summary;
  py::dict d;
  d["theta"] = theta;
  d["joints"] = joints;
  d["status"] = std::string(fitting::FitStatusName(s.status));
  d["message"] = s.message;
  d["iterations"] = s.iterations;
  d["initial_energy"] = s.initial_energy;
  d["final_energy"] = s.final_energy;
  d["correspondences_given"] = s.correspondences_given;
  d["correspondences_used"] = s.correspondences_used;
  d["icp_rounds"] = static_cast<int>(s.icp_rounds.size());
  d["elapsed_s"] = s.elapsed_s;
  return d;
}

void LearnPosePrior(const py::object& thetas, const fs::path& path) {
  const fitting::GaussianPosePrior prior =
      fitting::GaussianPosePrior::Learn(ThetasArgument(thetas, "thetas"));
  py::gil_scoped_release release;
  prior.Save(path);
}

}  // namespace

void BindFitting(py::module_& m) {
  m.def("fit", &Fit, py::arg("points"), py::arg("vertices"), py::kw_only(),
        py::arg("weights") = py::none(), py::arg("depth_points") = py::none(),
        py::arg("body") = "makehuman", py::arg("prior") = py::none(),
        py::arg("icp_iterations") = 10, py::arg("max_iterations") = 300,
        py::arg("prior_weight") = 0.1, py::arg("max_correspondences") = 500,
        R"doc(
Fits the body's pose θ to correspondences (fitting::FitPose, docs/fitting.md): points (N, 3)
camera-frame metres, vertices (N,) rest-mesh vertex indices of body ("makehuman" or "capsule"),
weights (N,) (default 1). depth_points (M, 3): the frame's foreground points for articulated ICP
(None: no ICP). prior: None (isotropic, 1 rad), a prior file (learn_pose_prior) or a (K, 96)
array of training θ. Deterministic; the GIL is released while fitting. Returns a dict: "theta"
(96,), "joints" (20, 3) camera-frame metres, "status" (converged, max_iterations,
too_few_correspondences or failed), "message", "iterations", "initial_energy", "final_energy",
"correspondences_given", "correspondences_used", "icp_rounds", "elapsed_s".)doc");
  m.def("learn_pose_prior", &LearnPosePrior, py::arg("thetas"), py::arg("path"),
        R"doc(
Learns the Gaussian pose prior (MSIG Eq. 20, fitting/pose_prior.h) from a (K, 96) array of θ and
writes it as a prior file (docs/fitting.md) for fit(..., prior=path).)doc");
}

}  // namespace posebench::python
