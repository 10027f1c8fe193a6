// `posebench fit-pictures --method M --model MODEL --dataset D --out sheet.png [--frames 0,1,2]`:
// a contact sheet of body-model fits to a correspondence forest's output (vitruvian_parts_fit,
// msig_corr_fit; methods/correspondence_fit.h), one row per frame: the depth; the predicted
// correspondences coloured by their Vitruvian (rest-pose) position; the fitted body's vertices,
// coloured the same way, projected over the depth, with the true joints (red) and the fitted
// joints (yellow). Where the fit is right, the second and third panels agree in colour.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bodymodels/lbs.h"
#include "cli/cli.h"
#include "core/error.h"
#include "core/image.h"
#include "core/png.h"
#include "core/strings.h"
#include "fitting/fit_pose.h"
#include "methods/correspondence_fit.h"
#include "scenes/human_dataset.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

using Rgb = std::array<uint8_t, 3>;

// Vitruvian position -> colour: each axis scaled over the rest mesh's bounding box.
struct VitruvianColours {
  Eigen::Vector3f low, high;
  explicit VitruvianColours(const core::TriangleMesh& mesh) {
    low = high = mesh.positions.front();
    for (const Eigen::Vector3f& p : mesh.positions) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
  }
  Rgb operator()(const Eigen::Vector3f& p) const {
    Rgb c;
    for (int k = 0; k < 3; ++k)
      c[static_cast<size_t>(k)] = static_cast<uint8_t>(std::clamp(
          40.0f + 215.0f * (p[k] - low[k]) / std::max(1e-6f, high[k] - low[k]), 0.0f, 255.0f));
    return c;
  }
};

void Put(core::Image<uint8_t>& sheet, int x, int y, const Rgb& c) {
  if (x < 0 || y < 0 || x >= sheet.width() || y >= sheet.height()) return;
  for (int k = 0; k < 3; ++k) sheet(x, y, k) = c[static_cast<size_t>(k)];
}

void Square(core::Image<uint8_t>& sheet, int x0, int y0, int x, int y, int w, int h, int r,
            const Rgb& c) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (x + dx >= 0 && y + dy >= 0 && x + dx < w && y + dy < h)
        Put(sheet, x0 + x + dx, y0 + y + dy, c);
}

// Depth as grey, near bright, over the frame's foreground range; background dark.
void DrawDepth(core::Image<uint8_t>& sheet, int x0, int y0, const scenes::HumanFrame& frame) {
  const int w = frame.depth_m.width(), h = frame.depth_m.height();
  float near = 1e9f, far = 0.0f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (frame.mask(x, y) != 0 && frame.depth_m(x, y) > 0.0f) {
        near = std::min(near, frame.depth_m(x, y));
        far = std::max(far, frame.depth_m(x, y));
      }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = frame.depth_m(x, y);
      uint8_t g = z > 0.0f ? 30 : 0;
      if (frame.mask(x, y) != 0 && z > 0.0f)
        g = static_cast<uint8_t>(230.0f - 150.0f * (z - near) / std::max(1e-3f, far - near));
      Put(sheet, x0 + x, y0 + y, {g, g, g});
    }
}

int RunFitPictures(const std::string& method, const fs::path& model, const fs::path& dataset,
                   const fs::path& out, std::vector<int64_t> frames) {
  methods::CorrespondenceObjective objective;
  if (method == "vitruvian_parts_fit")
    objective = methods::CorrespondenceObjective::kParts;
  else if (method == "msig_corr_fit")
    objective = methods::CorrespondenceObjective::kMsig;
  else
    throw core::Error::BadInput("--method", core::StrCat("'", method,
                                                         "' is not a fit method (vitruvian_parts_"
                                                         "fit, msig_corr_fit)"));
  const methods::CorrespondenceFitter fitter =
      methods::CorrespondenceFitter::Load(model, objective);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset);
  if (frames.empty())
    for (int64_t f = 0; f < std::min<int64_t>(4, data.frames()); ++f) frames.push_back(f);
  for (const int64_t f : frames)
    if (f < 0 || f >= data.frames())
      throw core::Error::BadInput("--frames", core::StrCat("no frame ", f, " in ", dataset.string(),
                                                           " (", data.frames(), " frames)"));
  const int w = data.width(), h = data.height(), gap = 4;
  core::Image<uint8_t> sheet(3 * w + 2 * gap, static_cast<int>(frames.size()) * (h + gap) - gap, 3,
                             255);
  const bodymodels::BodyModel& body = fitter.body();
  const VitruvianColours colour(body.rest_mesh);
  for (size_t row = 0; row < frames.size(); ++row) {
    const scenes::HumanFrame frame =
        data.Read(frames[row], {.depth = true, .parts = false, .mask = true});
    const methods::CorrespondenceFitter::FrameFit fit = fitter.Fit(frame);
    const int y0 = static_cast<int>(row) * (h + gap);
    DrawDepth(sheet, 0, y0, frame);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) Put(sheet, w + gap + x, y0 + y, {0, 0, 0});
    for (const auto& c : fit.correspondences)
      Put(sheet, w + gap + c.x, y0 + c.y, colour(c.canonical_m));
    const int x2 = 2 * (w + gap);
    DrawDepth(sheet, x2, y0, frame);
    const core::PinholeIntrinsics& k = frame.camera.intrinsics;
    if (fit.fitted) {
      // Every vertex, far ones first, so that the visible surface ends on top.
      const std::vector<Eigen::Vector3f> posed =
          bodymodels::PoseVertices(body.rest_mesh.positions, body.rig, fit.fit.theta);
      std::vector<size_t> order(posed.size());
      std::iota(order.begin(), order.end(), size_t{0});
      std::sort(order.begin(), order.end(),
                [&](size_t a, size_t b) { return posed[a].z() > posed[b].z(); });
      for (const size_t v : order) {
        const Eigen::Vector3f& p = posed[v];
        if (!(p.z() > 0.0f)) continue;
        const int u = static_cast<int>(std::lround(k.fx * p.x() / p.z() + k.cx));
        const int vv = static_cast<int>(std::lround(k.fy * p.y() / p.z() + k.cy));
        if (u >= 0 && vv >= 0 && u < w && vv < h)
          Put(sheet, x2 + u, y0 + vv, colour(body.rest_mesh.positions[v]));
      }
    }
    const auto joint = [&](const Eigen::Vector3d& p, const Rgb& c) {
      if (!(p.z() > 0.0)) return;
      Square(sheet, x2, y0, static_cast<int>(std::lround(k.fx * p.x() / p.z() + k.cx)),
             static_cast<int>(std::lround(k.fy * p.y() / p.z() + k.cy)), w, h, 1, c);
    };
    for (const Eigen::Vector3d& p : frame.joints_camera_m) joint(p, {230, 30, 30});
    if (fit.has_joints)
      for (const Eigen::Vector3d& p : fit.joints_m) joint(p, {250, 220, 0});
    std::cout << "frame " << frames[row] << ": " << fitting::FitStatusName(fit.fit.summary.status)
              << ", " << fit.correspondences.size() << " correspondences\n";
  }
  core::WritePng(out, sheet.view());
  std::cout << "wrote " << out.string() << '\n';
  return 0;
}

void AddFitPicturesCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
  struct Args {
    std::string method, model, dataset, out;
    std::vector<int64_t> frames;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "fit-pictures",
      "Contact sheet of body-model fits: depth, predicted correspondences, fitted body");
  command->add_option("--method", args->method, "vitruvian_parts_fit or msig_corr_fit")->required();
  command->add_option("--model", args->model, "Model file of that method")->required();
  command->add_option("--dataset", args->dataset, "human_depth dataset")->required();
  command->add_option("--out", args->out, "PNG to write")->required();
  command->add_option("--frames", args->frames, "Frames to show (default the first 4)")
      ->delimiter(',');
  registry.Add(command, [args] {
    return RunFitPictures(args->method, args->model, args->dataset, args->out, args->frames);
  });
}

POSEBENCH_REGISTER_COMMAND(74, AddFitPicturesCommand);

}  // namespace
}  // namespace posebench::cli
