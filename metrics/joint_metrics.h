// Scores of 3D joint predictions against ground truth, as the papers define them. Joints are rows
// of a J x 3 matrix in camera-frame metres, in the canonical joint order; a joint the method did
// not predict is NaN and counts as an infinite error (never correct). Errors are Euclidean, metres.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "metrics/statistics.h"

namespace posebench::metrics {

using JointSet = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// frames x joints; true where the ground-truth joint is visible in the image.
using VisibilityMask = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>;

// frames x joints matrix of errors ||pred - gt|| in metres; +inf where the prediction is NaN.
// Throws a bad-input Error (naming `where`) when frame or joint counts differ, or a ground-truth
// joint is not finite.
Eigen::MatrixXd JointErrors(std::span<const JointSet> ground_truth,
                            std::span<const JointSet> predicted,
                            std::string_view where = "predictions");

// Worst-joint accuracy (Taylor et al. 2012; MSIG paper §5, Figs. 9-10): the fraction of frames
// whose largest joint error is <= D, for each threshold D in metres.
std::vector<double> WorstJointCurve(const Eigen::MatrixXd& errors_m,
                                    std::span<const double> thresholds_m);
Estimate WorstJointAccuracy(const Eigen::MatrixXd& errors_m, double threshold_m,
                            const BootstrapOptions& bootstrap = {});

// Per-joint accuracy (stereo paper §4.3): for each joint, the fraction of frames with error <=
// threshold.
std::vector<double> PerJointAccuracy(const Eigen::MatrixXd& errors_m, double threshold_m);
// The fraction of all (frame, joint) pairs with error <= threshold, bootstrapped over frames.
Estimate JointAccuracy(const Eigen::MatrixXd& errors_m, double threshold_m,
                       const BootstrapOptions& bootstrap = {});
// Median error per joint in metres (stereo paper Fig. 3b); +inf if more than half are missing.
std::vector<double> PerJointMedianError(const Eigen::MatrixXd& errors_m);

// msJE (pose-correction paper §5): the mean over frames of the sum over joints of the error,
// metres.
Estimate MeanSumJointError(const Eigen::MatrixXd& errors_m, const BootstrapOptions& bootstrap = {});

// A joint hypothesis with a confidence, e.g. a mean-shift mode of Shotton's body-part pipeline.
struct JointProposal {
  int64_t frame = 0;
  int joint = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double confidence = 0.0;
};

// Each predicted joint of every frame as a proposal of confidence 1 (NaN joints are skipped).
std::vector<JointProposal> ProposalsFromJointSets(std::span<const JointSet> predicted);

// Average precision per joint (Shotton et al. 2011): proposals of a joint over all frames are
// ranked by confidence; a proposal is a true positive if it lies within threshold_m of its frame's
// ground-truth joint and is the first to do so, else a false positive. Joints invisible in a frame
// are not counted as false negatives, and proposals for them are ignored. AP is the area under the
// precision-recall curve with the precision envelope (PASCAL VOC 2010 all-point interpolation).
// A joint with no visible ground truth gets NaN. `visible` may be empty (everything visible).
std::vector<double> AveragePrecisionPerJoint(std::span<const JointSet> ground_truth,
                                             const VisibilityMask& visible,
                                             std::span<const JointProposal> proposals,
                                             double threshold_m = 0.1);
// Mean of the per-joint APs that are not NaN (mAP), bootstrapped over frames.
Estimate MeanAveragePrecision(std::span<const JointSet> ground_truth, const VisibilityMask& visible,
                              std::span<const JointProposal> proposals, double threshold_m = 0.1,
                              const BootstrapOptions& bootstrap = {});

}  // namespace posebench::metrics
