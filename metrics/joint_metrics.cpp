#include "metrics/joint_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"

namespace posebench::metrics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double FrameMax(const Eigen::MatrixXd& errors, int64_t frame) {
  return errors.row(frame).maxCoeff();
}

}  // namespace

Eigen::MatrixXd JointErrors(std::span<const JointSet> ground_truth,
                            std::span<const JointSet> predicted, std::string_view where) {
  if (ground_truth.size() != predicted.size()) {
    throw core::Error::BadInput(where, core::StrCat(predicted.size(), " frames predicted, ",
                                                    ground_truth.size(), " in the ground truth"));
  }
  if (ground_truth.empty()) return Eigen::MatrixXd(0, 0);
  const Eigen::Index joints = ground_truth[0].rows();
  Eigen::MatrixXd errors(static_cast<Eigen::Index>(ground_truth.size()), joints);
  for (size_t f = 0; f < ground_truth.size(); ++f) {
    if (ground_truth[f].rows() != joints || predicted[f].rows() != joints) {
      throw core::Error::BadInput(
          where, core::StrCat("frame ", f, ": ", predicted[f].rows(), " joints predicted, ",
                              ground_truth[f].rows(), " in the ground truth, expected ", joints));
    }
    if (!ground_truth[f].allFinite()) {
      throw core::Error::BadInput("ground truth",
                                  core::StrCat("frame ", f, " has a non-finite joint"));
    }
    for (Eigen::Index j = 0; j < joints; ++j) {
      const auto p = predicted[f].row(j);
      errors(static_cast<Eigen::Index>(f), j) =
          p.allFinite() ? (p - ground_truth[f].row(j)).norm() : kInf;
    }
  }
  return errors;
}

std::vector<double> WorstJointCurve(const Eigen::MatrixXd& errors_m,
                                    std::span<const double> thresholds_m) {
  std::vector<double> worst(static_cast<size_t>(errors_m.rows()));
  for (Eigen::Index f = 0; f < errors_m.rows(); ++f)
    worst[static_cast<size_t>(f)] = FrameMax(errors_m, f);
  return FractionAtOrBelow(worst, thresholds_m);
}

Estimate WorstJointAccuracy(const Eigen::MatrixXd& errors_m, double threshold_m,
                            const BootstrapOptions& bootstrap) {
  std::vector<double> correct(static_cast<size_t>(errors_m.rows()));
  for (Eigen::Index f = 0; f < errors_m.rows(); ++f)
    correct[static_cast<size_t>(f)] = FrameMax(errors_m, f) <= threshold_m;
  return BootstrapMean(correct, bootstrap);
}

std::vector<double> PerJointAccuracy(const Eigen::MatrixXd& errors_m, double threshold_m) {
  std::vector<double> accuracy(static_cast<size_t>(errors_m.cols()), 0.0);
  if (errors_m.rows() == 0) return accuracy;
  for (Eigen::Index j = 0; j < errors_m.cols(); ++j) {
    accuracy[static_cast<size_t>(j)] =
        static_cast<double>((errors_m.col(j).array() <= threshold_m).count()) /
        static_cast<double>(errors_m.rows());
  }
  return accuracy;
}

Estimate JointAccuracy(const Eigen::MatrixXd& errors_m, double threshold_m,
                       const BootstrapOptions& bootstrap) {
  std::vector<double> per_frame(static_cast<size_t>(errors_m.rows()));
  for (Eigen::Index f = 0; f < errors_m.rows(); ++f) {
    per_frame[static_cast<size_t>(f)] =
        static_cast<double>((errors_m.row(f).array() <= threshold_m).count()) /
        static_cast<double>(errors_m.cols());
  }
  // Every frame has the same joint count, so the mean of per-frame fractions is the pooled
  // fraction.
  return BootstrapMean(per_frame, bootstrap);
}

std::vector<double> PerJointMedianError(const Eigen::MatrixXd& errors_m) {
  std::vector<double> medians;
  for (Eigen::Index j = 0; j < errors_m.cols(); ++j) {
    std::vector<double> column(errors_m.col(j).data(), errors_m.col(j).data() + errors_m.rows());
    medians.push_back(Median(std::move(column)));
  }
  return medians;
}

Estimate MeanSumJointError(const Eigen::MatrixXd& errors_m, const BootstrapOptions& bootstrap) {
  std::vector<double> sums(static_cast<size_t>(errors_m.rows()));
  for (Eigen::Index f = 0; f < errors_m.rows(); ++f)
    sums[static_cast<size_t>(f)] = errors_m.row(f).sum();
  return BootstrapMean(sums, bootstrap);
}

std::vector<JointProposal> ProposalsFromJointSets(std::span<const JointSet> predicted) {
  std::vector<JointProposal> proposals;
  for (size_t f = 0; f < predicted.size(); ++f) {
    for (Eigen::Index j = 0; j < predicted[f].rows(); ++j) {
      if (!predicted[f].row(j).allFinite()) continue;
      proposals.push_back(
          {static_cast<int64_t>(f), static_cast<int>(j), predicted[f].row(j).transpose(), 1.0});
    }
  }
  return proposals;
}

namespace {

// AP per joint over the frames listed in `frames` (a multiset: a frame drawn twice counts twice).
std::vector<double> ApOverFrames(
    std::span<const JointSet> ground_truth, const VisibilityMask& visible,
    const std::vector<std::vector<const JointProposal*>>& proposals_by_frame,
    std::span<const int64_t> frames, int num_joints, double threshold_m) {
  std::vector<double> ap(static_cast<size_t>(num_joints), std::numeric_limits<double>::quiet_NaN());
  for (int j = 0; j < num_joints; ++j) {
    struct Ranked {
      double confidence;
      size_t order;  // Position in the frame multiset, then in the input: deterministic ties.
      bool true_positive;
    };
    std::vector<Ranked> ranked;
    int64_t positives = 0;
    for (size_t slot = 0; slot < frames.size(); ++slot) {
      const int64_t f = frames[slot];
      const bool is_visible = visible.size() == 0 || visible(f, j);
      if (!is_visible) continue;
      ++positives;
      // Within a frame, the most confident proposal within range is the true positive.
      std::vector<const JointProposal*> mine;
      for (const JointProposal* p : proposals_by_frame[static_cast<size_t>(f)]) {
        if (p->joint == j) mine.push_back(p);
      }
      std::stable_sort(mine.begin(), mine.end(),
                       [](auto* a, auto* b) { return a->confidence > b->confidence; });
      bool matched = false;
      for (size_t k = 0; k < mine.size(); ++k) {
        const bool hit = !matched && (mine[k]->position_m -
                                      ground_truth[static_cast<size_t>(f)].row(j).transpose())
                                             .norm() <= threshold_m;
        matched = matched || hit;
        ranked.push_back({mine[k]->confidence, ranked.size(), hit});
      }
    }
    if (positives == 0) continue;
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const Ranked& a, const Ranked& b) { return a.confidence > b.confidence; });
    std::vector<double> precision(ranked.size());
    std::vector<double> recall(ranked.size());
    int64_t tp = 0;
    for (size_t k = 0; k < ranked.size(); ++k) {
      tp += ranked[k].true_positive;
      precision[k] = static_cast<double>(tp) / static_cast<double>(k + 1);
      recall[k] = static_cast<double>(tp) / static_cast<double>(positives);
    }
    for (size_t k = ranked.size(); k-- > 1;)
      precision[k - 1] = std::max(precision[k - 1], precision[k]);
    double area = 0.0;
    double previous_recall = 0.0;
    for (size_t k = 0; k < ranked.size(); ++k) {
      area += (recall[k] - previous_recall) * precision[k];
      previous_recall = recall[k];
    }
    ap[static_cast<size_t>(j)] = area;
  }
  return ap;
}

double MeanIgnoringNan(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++n;
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

struct ApInputs {
  int num_joints = 0;
  std::vector<std::vector<const JointProposal*>> by_frame;
};

ApInputs PrepareAp(std::span<const JointSet> ground_truth, const VisibilityMask& visible,
                   std::span<const JointProposal> proposals) {
  ApInputs inputs;
  inputs.num_joints = ground_truth.empty() ? 0 : static_cast<int>(ground_truth[0].rows());
  if (visible.size() != 0 && (visible.rows() != static_cast<Eigen::Index>(ground_truth.size()) ||
                              visible.cols() != inputs.num_joints)) {
    throw core::Error::Internal(
        "AveragePrecision: visibility mask does not match the ground truth");
  }
  inputs.by_frame.resize(ground_truth.size());
  for (const auto& p : proposals) {
    if (p.frame < 0 || p.frame >= static_cast<int64_t>(ground_truth.size()) || p.joint < 0 ||
        p.joint >= inputs.num_joints) {
      throw core::Error::BadInput(
          "predictions",
          core::StrCat("proposal for frame ", p.frame, " joint ", p.joint, " is out of range"));
    }
    if (!p.position_m.allFinite() || !std::isfinite(p.confidence)) {
      throw core::Error::BadInput("predictions",
                                  core::StrCat("proposal for frame ", p.frame, " is not finite"));
    }
    inputs.by_frame[static_cast<size_t>(p.frame)].push_back(&p);
  }
  return inputs;
}

}  // namespace

std::vector<double> AveragePrecisionPerJoint(std::span<const JointSet> ground_truth,
                                             const VisibilityMask& visible,
                                             std::span<const JointProposal> proposals,
                                             double threshold_m) {
  const ApInputs inputs = PrepareAp(ground_truth, visible, proposals);
  std::vector<int64_t> frames(ground_truth.size());
  std::iota(frames.begin(), frames.end(), int64_t{0});
  return ApOverFrames(ground_truth, visible, inputs.by_frame, frames, inputs.num_joints,
                      threshold_m);
}

Estimate MeanAveragePrecision(std::span<const JointSet> ground_truth, const VisibilityMask& visible,
                              std::span<const JointProposal> proposals, double threshold_m,
                              const BootstrapOptions& bootstrap) {
  const ApInputs inputs = PrepareAp(ground_truth, visible, proposals);
  return Bootstrap(
      static_cast<int64_t>(ground_truth.size()),
      [&](std::span<const int64_t> frames) {
        return MeanIgnoringNan(ApOverFrames(ground_truth, visible, inputs.by_frame, frames,
                                            inputs.num_joints, threshold_m));
      },
      bootstrap);
}

}  // namespace posebench::metrics
