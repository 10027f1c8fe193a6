// `posebench stereo-pictures --method stereo_grid|stereo_depthcmp --model M --dataset D
// [--frames 0,5,9] --out sheet.png`: a contact sheet of the stereo methods (methods/stereo_grid.h,
// methods/stereo_depthcmp.h) on a human_stereo dataset, one row per frame: the left image; the
// SGBM disparity (Turbo, near = red, black where invalid, over its 2-98% range); the stereo
// foreground mask against the true silhouette (both white, stereo only magenta, true only dark
// green); the true (red) and predicted (yellow) skeletons over the dimmed left image; below the row
// the predicted direction of the 8 (methods/stereo_orientation.h) against the true one, green when
// they agree, red when not. The predictions are the method's own Predict output of both tasks
// (human_joints and human_orientation) over the whole dataset, as `posebench predict` writes them.
//
// Layout: a 40 px margin of frame numbers, 4 panels of the dataset's width and height 4 px apart,
// a header of labels and under every row a line of text, each 7 * s + 8 px high (s: the text
// scale, 2 from 240 px wide panels on, else 1), rows 4 px apart.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "cli/sheet_drawing.h"
#include "core/error.h"
#include "core/image.h"
#include "core/png.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "methods/method.h"
#include "methods/stereo_grid.h"
#include "methods/stereo_orientation.h"
#include "metrics/prediction_files.h"
#include "render/visualize.h"
#include "scenes/human_dataset.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

constexpr Rgb kTrue = {230, 30, 30};
constexpr Rgb kPredicted = {250, 220, 0};
constexpr Rgb kAgree = {20, 140, 40};
constexpr Rgb kDisagree = {200, 30, 30};

struct Layout {
  int margin_w = 40, gap = 4, scale = 1, text_h = 15;
  explicit Layout(int width) : scale(width >= 240 ? 2 : 1), text_h(7 * scale + 8) {}
};

// Turbo over the inverse disparity, i.e. over depth: near (large disparity) red, far blue, over
// the 2nd to 98th percentile of the valid pixels, so that a few stray far matches do not paint the
// rest of the frame red.
core::Image<uint8_t> ColourDisparity(const core::Image<float>& disparity_px) {
  core::Image<float> inverse(disparity_px.width(), disparity_px.height());
  std::vector<float> valid;
  for (size_t i = 0; i < disparity_px.size(); ++i) {
    const float d = disparity_px.data()[i];
    inverse.data()[i] = d > 0.0f ? 1.0f / d : 0.0f;
    if (d > 0.0f) valid.push_back(1.0f / d);
  }
  if (valid.empty()) return render::ColourizeDepth(inverse.view());
  const auto at = [&](double q) {
    const auto k = static_cast<size_t>(q * static_cast<double>(valid.size() - 1));
    std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(k), valid.end());
    return static_cast<double>(valid[k]);
  };
  const double near = at(0.02), far = at(0.98);
  return render::ColourizeDepth(inverse.view(), near, far > near ? far : near * 1.01);
}

// The stereo mask against the true silhouette.
core::Image<uint8_t> CompareMasks(const scenes::HumanFrame& frame) {
  core::Image<uint8_t> rgb(frame.mask.width(), frame.mask.height(), 3, 0);
  for (int y = 0; y < rgb.height(); ++y)
    for (int x = 0; x < rgb.width(); ++x) {
      const bool stereo = frame.mask(x, y) != 0, truth = frame.gt_mask(x, y) != 0;
      rgb(x, y, 0) = rgb(x, y, 2) = stereo ? 255 : 0;
      rgb(x, y, 1) = stereo ? (truth ? 255 : 0) : (truth ? 110 : 0);
    }
  return rgb;
}

// Camera-frame joints (metres; NaN rows: none) projected into the left image.
std::vector<Eigen::Vector2d> Project(const core::PinholeIntrinsics& k,
                                     const std::vector<Eigen::Vector3d>& joints_m) {
  std::vector<Eigen::Vector2d> px;
  for (const Eigen::Vector3d& p : joints_m)
    px.push_back(p.allFinite() && p.z() > 0.0
                     ? k.Project(p)
                     : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  return px;
}

// Mean distance (m) of the predicted joints to the true ones; NaN when a joint is missing.
double MeanJointError(const std::vector<Eigen::Vector3d>& predicted,
                      const std::vector<Eigen::Vector3d>& truth) {
  double sum = 0.0;
  for (size_t j = 0; j < truth.size(); ++j) sum += (predicted[j] - truth[j]).norm();
  return sum / static_cast<double>(truth.size());
}

int RunStereoPictures(const std::string& method_name, const fs::path& model,
                      const fs::path& dataset, std::vector<int64_t> frames, const fs::path& out) {
  if (method_name != "stereo_grid" && method_name != "stereo_depthcmp")
    throw core::Error::BadInput(
        "--method",
        core::StrCat("'", method_name, "' is not a stereo method (stereo_grid, stereo_depthcmp)"));
  methods::RequireStereoDataset(dataset);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset);
  if (frames.empty())
    for (int64_t f = 0; f < std::min<int64_t>(4, data.frames()); ++f) frames.push_back(f);
  for (const int64_t f : frames)
    if (f < 0 || f >= data.frames())
      throw core::Error::BadInput("--frames", core::StrCat("no frame ", f, " in ", dataset.string(),
                                                           " (", data.frames(), " frames)"));

  const methods::Method& method = methods::FindMethod(method_name);
  core::ScopedTempDir temp("posebench-stereo-pictures");
  method.Predict(model, dataset, temp.path() / "joints.jsonl", "human_joints", {});
  method.Predict(model, dataset, temp.path() / "orientation.jsonl", "human_orientation", {});
  const auto joints = metrics::ReadJointPredictions(temp.path() / "joints.jsonl");
  const auto orientation = methods::ReadOrientationPredictions(temp.path() / "orientation.jsonl");

  const int w = data.width(), h = data.height();
  const Layout l(w);
  const int rows = static_cast<int>(frames.size());
  core::Image<uint8_t> sheet(l.margin_w + 4 * w + 3 * l.gap,
                             l.text_h + rows * (h + l.text_h + l.gap) - l.gap, 3, 255);
  const char* labels[] = {"LEFT", "SGBM DISPARITY", "STEREO MASK", "TRUE / PREDICTED"};
  for (int c = 0; c < 4; ++c) {
    const int x0 = l.margin_w + c * (w + l.gap);
    const std::string_view label =
        TextWidth(labels[c], l.scale) <= w ? labels[c] : std::string_view(labels[c]).substr(0, 4);
    DrawText(sheet, x0 + (w - TextWidth(label, l.scale)) / 2, 4, label, {0, 0, 0}, l.scale);
  }
  for (int r = 0; r < rows; ++r) {
    const int64_t f = frames[static_cast<size_t>(r)];
    const scenes::HumanFrame frame =
        data.Read(f, {.depth = false, .parts = false, .mask = true, .stereo = true});
    const int y0 = l.text_h + r * (h + l.text_h + l.gap);
    DrawText(sheet, 4, y0 + h / 2 - 7 * l.scale / 2, std::to_string(f), {0, 0, 0}, l.scale);
    Blit(sheet, l.margin_w, y0, frame.left_rgb.view());
    Blit(sheet, l.margin_w + (w + l.gap), y0, ColourDisparity(frame.disparity_px).view());
    Blit(sheet, l.margin_w + 2 * (w + l.gap), y0, CompareMasks(frame).view());
    // The skeletons on a copy of the left image, so that they clip at its border.
    core::Image<uint8_t> overlay(w, h, 3, 0);
    Blit(overlay, 0, 0, frame.left_rgb.view(), 0.55);
    const core::PinholeIntrinsics& k = frame.camera.intrinsics;
    DrawSkeleton2d(overlay, Project(k, frame.joints_camera_m), kTrue);
    std::vector<Eigen::Vector3d> predicted(
        frame.joints_camera_m.size(),
        Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    if (const auto it = joints.find(f); it != joints.end())
      for (size_t j = 0; j < predicted.size(); ++j)
        predicted[j] = it->second.joints.row(static_cast<Eigen::Index>(j)).transpose();
    DrawSkeleton2d(overlay, Project(k, predicted), kPredicted);
    Blit(sheet, l.margin_w + 3 * (w + l.gap), y0, overlay.view());

    const int true_direction = methods::DirectionFromYaw(frame.torso_yaw_deg);
    const auto o = orientation.find(f);
    const int predicted_direction = o == orientation.end() ? -1 : o->second.direction;
    const std::string true_name(methods::kDirectionNames[static_cast<size_t>(true_direction)]);
    const std::string predicted_name =
        predicted_direction < 0
            ? std::string("NONE")
            : std::string(methods::kDirectionNames[static_cast<size_t>(predicted_direction)]);
    const double error_m = MeanJointError(predicted, frame.joints_camera_m);
    char error[32];
    std::snprintf(error, sizeof(error), "%.2f", error_m);
    const std::string note = core::StrCat("PREDICTED ", predicted_name, "  TRUE ", true_name,
                                          "  MEAN JOINT ERROR ", error, " M");
    DrawText(sheet, l.margin_w, y0 + h + 4, note,
             predicted_direction == true_direction ? kAgree : kDisagree, l.scale);
    std::cout << "frame " << f << ": predicted " << predicted_name << ", true " << true_name
              << ", mean joint error " << error << " m\n";
  }
  core::WritePng(out, sheet.view());
  std::cout << "wrote " << out.string() << '\n';
  return 0;
}

void AddStereoPicturesCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
  struct Args {
    std::string method, model, dataset, out;
    std::vector<int64_t> frames;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "stereo-pictures",
      "Contact sheet of a stereo method: left image, SGBM disparity, stereo mask, skeletons, "
      "direction");
  command->add_option("--method", args->method, "stereo_grid or stereo_depthcmp")->required();
  command->add_option("--model", args->model, "Model file of that method")->required();
  command->add_option("--dataset", args->dataset, "human_stereo dataset")->required();
  command->add_option("--out", args->out, "PNG to write")->required();
  command
      ->add_option("--frames", args->frames, "Frames to show, one row each (default the first 4)")
      ->delimiter(',');
  registry.Add(command, [args] {
    return RunStereoPictures(args->method, args->model, args->dataset, args->frames, args->out);
  });
}

POSEBENCH_REGISTER_COMMAND(76, AddStereoPicturesCommand);

}  // namespace
}  // namespace posebench::cli
