// `posebench skeleton-pictures --dataset D --predictions LABEL=FILE [...] --frames 0,5,9 --out
// sheet.png [--side-view]`: a contact sheet of skeletons like the pose-correction paper's Fig. 4,
// one row per frame and one column per source: the dataset's ground truth (GS) first, then each
// joint prediction file (docs/formats.md) in the order given (e.g. ES, RFR, vMF). Each panel is
// the 20-joint skeleton with its bones, seen from the front of the ground-truth body (and, with
// --side-view, from its left as well), the GS drawn faintly under every prediction and the
// prediction's sum of joint errors (sJE, metres; its mean over frames is msJE) below it. The
// body's left limbs are drawn in the column's colour, its right limbs darker, so that left/right
// swaps show. Datasets of kind skeleton_pairs, human_depth and human_stereo.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bodymodels/skeleton.h"
#include "cli/cli.h"
#include "cli/sheet_drawing.h"
#include "core/error.h"
#include "core/image.h"
#include "core/png.h"
#include "core/strings.h"
#include "metrics/prediction_files.h"
#include "scenes/dataset.h"
#include "scenes/human_dataset.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;
using bodymodels::Joint;
using bodymodels::kNumJoints;

// World-frame joints; NaN where a source has none.
using Joints = std::array<Eigen::Vector3d, kNumJoints>;

struct Source {
  std::string label;
  std::map<int64_t, metrics::JointPredictionFrame> frames;
};

// A frame's GS in the world frame (y up) and the camera that saw it, from either dataset kind.
struct TruthFrame {
  Joints gt;
  core::Camera camera;
};

std::vector<TruthFrame> ReadTruth(const fs::path& dir, const std::vector<int64_t>& frames) {
  const std::string kind = scenes::Dataset::Open(dir).kind();
  std::vector<TruthFrame> truth;
  const auto check = [&](int64_t f, int64_t count) {
    if (f < 0 || f >= count)
      throw core::Error::BadInput(
          "--frames", core::StrCat("no frame ", f, " in ", dir.string(), " (", count, " frames)"));
  };
  if (kind == "skeleton_pairs") {
    const scenes::SkeletonPairsDataset data = scenes::SkeletonPairsDataset::Open(dir);
    for (const int64_t f : frames) {
      check(f, data.frames());
      const scenes::SkeletonPair pair = data.Read(f);
      truth.push_back({pair.gt_world_m, pair.camera});
    }
    return truth;
  }
  if (kind != "human_depth" && kind != "human_stereo")
    throw core::Error::BadInput(
        "--dataset", core::StrCat(dir.string(), " is of kind '", kind,
                                  "'; skeleton-pictures reads skeleton_pairs and human_depth"));
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dir);
  for (const int64_t f : frames) {
    check(f, data.frames());
    const scenes::HumanFrame frame = data.Read(f, {.depth = false, .parts = false, .mask = false});
    TruthFrame t{{}, frame.camera};
    for (int j = 0; j < kNumJoints; ++j)
      t.gt[static_cast<size_t>(j)] =
          frame.camera.T_world_from_camera * frame.joints_camera_m[static_cast<size_t>(j)];
    truth.push_back(t);
  }
  return truth;
}

// A prediction's joints in the world frame (predictions are in camera-frame metres); nullopt for
// a frame the file lacks.
std::optional<Joints> PredictedJoints(const Source& source, int64_t frame,
                                      const core::Camera& camera) {
  const auto it = source.frames.find(frame);
  if (it == source.frames.end()) return std::nullopt;
  Joints joints;
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3d p = it->second.joints.row(j).transpose();
    joints[static_cast<size_t>(j)] =
        p.allFinite() ? Eigen::Vector3d(camera.T_world_from_camera * p)
                      : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  return joints;
}

// The view of a row: the GS hip centre at the origin, y up, x along the GS body's left (front
// view: the body faces the viewer, its left on the picture's right) or against its facing
// direction (side view from the body's left: it faces the picture's left).
struct View {
  Eigen::Vector3d origin, right, up{0.0, 1.0, 0.0};
  Eigen::Vector2d operator()(const Eigen::Vector3d& p) const {
    return {(p - origin).dot(right), (p - origin).dot(up)};
  }
};

std::vector<View> ViewsOf(const Joints& gt, bool side_view) {
  const auto at = [&](Joint j) { return gt[static_cast<size_t>(bodymodels::Index(j))]; };
  const Eigen::Vector3d up(0.0, 1.0, 0.0);
  Eigen::Vector3d left = at(Joint::kHipLeft) - at(Joint::kHipRight);
  left -= left.dot(up) * up;
  if (left.norm() < 1e-9) left = Eigen::Vector3d::UnitX();
  left.normalize();
  const Eigen::Vector3d facing = left.cross(up);  // As the dataset defines it.
  std::vector<View> views = {{at(Joint::kHipCenter), left}};
  if (side_view) views.push_back({at(Joint::kHipCenter), -facing});
  return views;
}

// Sum of joint errors against the GS (pose-correction paper §5.1); NaN when a joint is missing.
double SumJointError(const Joints& predicted, const Joints& gt) {
  double sum = 0.0;
  for (size_t j = 0; j < gt.size(); ++j) sum += (predicted[j] - gt[j]).norm();
  return sum;
}

bool IsRight(int joint) {
  return (joint >= bodymodels::Index(Joint::kShoulderRight) &&
          joint <= bodymodels::Index(Joint::kHandRight)) ||
         (joint >= bodymodels::Index(Joint::kHipRight) &&
          joint <= bodymodels::Index(Joint::kFootRight));
}

std::string Metres(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", value);
  return buffer;
}

Rgb Darker(const Rgb& c) {
  return {static_cast<uint8_t>(c[0] * 3 / 5), static_cast<uint8_t>(c[1] * 3 / 5),
          static_cast<uint8_t>(c[2] * 3 / 5)};
}

constexpr Rgb kColours[] = {{30, 140, 40}, {215, 40, 40},  {30, 100, 200},
                            {230, 130, 0}, {140, 70, 180}, {20, 150, 160}};
constexpr Rgb kFaint = {205, 205, 205};

struct Layout {
  int panel_w = 170, panel_h = 230, gap = 6, label_h = 24, margin_w = 64, error_h = 20;
};

// Draws `joints` in one panel whose origin (the GS hip centre) sits at `centre` pixels.
void DrawSkeleton(core::Image<uint8_t>& sheet, const Joints& joints, const View& view,
                  const Eigen::Vector2d& centre, double scale, const Rgb& colour, bool faint) {
  const auto pixel = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q = view(p);
    return Eigen::Vector2d(centre.x() + scale * q.x(), centre.y() - scale * q.y());
  };
  for (int j = 1; j < kNumJoints; ++j) {
    const Eigen::Vector3d& a = joints[static_cast<size_t>(bodymodels::JointParent(j))];
    const Eigen::Vector3d& b = joints[static_cast<size_t>(j)];
    if (!a.allFinite() || !b.allFinite()) continue;
    const Rgb c = faint ? kFaint : (IsRight(j) ? Darker(colour) : colour);
    DrawSegment(sheet, pixel(a), pixel(b), c, 1);
  }
  for (const Eigen::Vector3d& p : joints)
    if (p.allFinite()) FillDisc(sheet, pixel(p), faint ? 2.0 : 2.5, faint ? kFaint : colour);
}

int RunSkeletonPictures(const fs::path& dataset, const std::vector<std::string>& predictions,
                        std::vector<int64_t> frames, const fs::path& out, bool side_view) {
  std::vector<Source> sources;
  for (const std::string& spec : predictions) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
      throw core::Error::BadInput(
          "--predictions", core::StrCat("'", spec, "' is not LABEL=FILE (e.g. ES=es.jsonl)"));
    sources.push_back({spec.substr(0, eq), metrics::ReadJointPredictions(spec.substr(eq + 1))});
  }
  if (frames.empty()) frames = {0};
  const std::vector<TruthFrame> truth = ReadTruth(dataset, frames);

  const Layout l;
  const int views = side_view ? 2 : 1;
  const int cell_w = views * l.panel_w;
  const int columns = 1 + static_cast<int>(sources.size());
  const int rows = static_cast<int>(frames.size());
  const int row_h = l.panel_h + l.error_h;
  core::Image<uint8_t> sheet(l.margin_w + columns * (cell_w + l.gap),
                             l.label_h + rows * (row_h + l.gap), 3, 255);
  DrawText(sheet, 4, 6, "FRAME", {0, 0, 0});
  for (int c = 0; c < columns; ++c) {
    const std::string label = c == 0 ? "GS" : sources[static_cast<size_t>(c - 1)].label;
    const int x0 = l.margin_w + c * (cell_w + l.gap);
    DrawText(sheet, x0 + (cell_w - TextWidth(label)) / 2, 6, label,
             kColours[static_cast<size_t>(c) % std::size(kColours)]);
  }
  for (int r = 0; r < rows; ++r) {
    const TruthFrame& t = truth[static_cast<size_t>(r)];
    const int64_t frame = frames[static_cast<size_t>(r)];
    const int y0 = l.label_h + r * (row_h + l.gap);
    DrawText(sheet, 4, y0 + l.panel_h / 2 - 7, std::to_string(frame), {0, 0, 0});
    std::vector<std::optional<Joints>> skeletons = {t.gt};
    for (const Source& s : sources) skeletons.push_back(PredictedJoints(s, frame, t.camera));
    const std::vector<View> view = ViewsOf(t.gt, side_view);
    // One scale for the whole row, so that its panels compare; fitted to every finite joint.
    double half_w = 0.3, top = 0.3, bottom = -0.3;
    for (const View& v : view)
      for (const auto& joints : skeletons)
        if (joints)
          for (const Eigen::Vector3d& p : *joints)
            if (p.allFinite()) {
              const Eigen::Vector2d q = v(p);
              half_w = std::max(half_w, std::abs(q.x()));
              top = std::max(top, q.y());
              bottom = std::min(bottom, q.y());
            }
    const double margin = 10.0;
    const double scale = std::min(
        {(l.panel_w / 2.0 - margin) / half_w, (l.panel_h - 2.0 * margin) / (top - bottom), 160.0});
    // Centred vertically where the width limits the scale (a T pose).
    const double slack = 0.5 * (l.panel_h - 2.0 * margin - scale * (top - bottom));
    for (int c = 0; c < columns; ++c) {
      const int x0 = l.margin_w + c * (cell_w + l.gap);
      const Rgb colour = kColours[static_cast<size_t>(c) % std::size(kColours)];
      for (int k = 0; k < cell_w; ++k)
        for (int y = 0; y < l.panel_h; ++y)
          for (int ch = 0; ch < 3; ++ch) sheet(x0 + k, y0 + y, ch) = 246;
      const std::optional<Joints>& joints = skeletons[static_cast<size_t>(c)];
      for (int v = 0; v < views; ++v) {
        const Eigen::Vector2d centre(x0 + v * l.panel_w + l.panel_w / 2.0,
                                     y0 + margin + slack + scale * top);
        if (v > 0)
          for (int y = 0; y < l.panel_h; ++y)
            for (int ch = 0; ch < 3; ++ch) sheet(x0 + v * l.panel_w, y0 + y, ch) = 225;
        if (c > 0) DrawSkeleton(sheet, t.gt, view[static_cast<size_t>(v)], centre, scale, {}, true);
        if (joints)
          DrawSkeleton(sheet, *joints, view[static_cast<size_t>(v)], centre, scale, colour, false);
      }
      std::string note;
      if (c > 0)
        note = joints ? core::StrCat("SJE ", Metres(SumJointError(*joints, t.gt)))
                      : std::string("NO FRAME");
      DrawText(sheet, x0 + (cell_w - TextWidth(note)) / 2, y0 + l.panel_h + 4, note, {60, 60, 60});
    }
    std::cout << "frame " << frame;
    for (size_t s = 0; s < sources.size(); ++s) {
      const auto& joints = skeletons[s + 1];
      std::cout << ", " << sources[s].label << " sJE "
                << (joints ? Metres(SumJointError(*joints, t.gt)) : "missing");
    }
    std::cout << '\n';
  }
  core::WritePng(out, sheet.view());
  std::cout << "wrote " << out.string() << '\n';
  return 0;
}

void AddSkeletonPicturesCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions&) {
  struct Args {
    std::string dataset, out;
    std::vector<std::string> predictions;
    std::vector<int64_t> frames;
    bool side_view = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "skeleton-pictures",
      "Contact sheet of skeletons: ground truth and each prediction file, per frame");
  command->add_option("--dataset", args->dataset, "skeleton_pairs or human_depth dataset")
      ->required();
  command->add_option("--predictions", args->predictions,
                      "LABEL=FILE: a joint prediction file of the dataset (repeatable; columns in "
                      "the order given)");
  command->add_option("--frames", args->frames, "Frames to show, one row each (default 0)")
      ->delimiter(',');
  command->add_option("--out", args->out, "PNG to write")->required();
  command->add_flag("--side-view", args->side_view,
                    "Beside each front view, the view from the body's left");
  registry.Add(command, [args] {
    return RunSkeletonPictures(args->dataset, args->predictions, args->frames, args->out,
                               args->side_view);
  });
}

POSEBENCH_REGISTER_COMMAND(75, AddSkeletonPicturesCommand);

}  // namespace
}  // namespace posebench::cli
