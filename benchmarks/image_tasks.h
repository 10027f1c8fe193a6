// The per-pixel tasks of benchmarks/tasks.h (human_parts, human_correspondences): scoring
// prediction folders (metrics/image_predictions.h) against a human dataset and exporting its ground
// truth in the same format. Used through EvaluateTask / ExportGroundTruth.
#pragma once

#include <filesystem>

#include "benchmarks/tasks.h"

namespace posebench::benchmarks {

// The thresholds of the correspondence error curve: 0 to 0.50 m in 0.01 m steps (the MSIG paper
// calls errors below 0.15 m useful and 0.25 m about a lower arm, §5.1.3, §5.2).
std::vector<double> CorrespondenceThresholds_m();

TaskEvaluation EvaluateHumanParts(const std::filesystem::path& dataset_dir,
                                  const std::filesystem::path& predictions,
                                  const EvalOptions& options);
TaskEvaluation EvaluateHumanCorrespondences(const std::filesystem::path& dataset_dir,
                                            const std::filesystem::path& predictions,
                                            const EvalOptions& options);
void ExportHumanParts(const std::filesystem::path& dataset_dir, const std::filesystem::path& out);
void ExportHumanCorrespondences(const std::filesystem::path& dataset_dir,
                                const std::filesystem::path& out);

}  // namespace posebench::benchmarks
