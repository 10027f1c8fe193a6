// Model-file and prediction-file steps shared by skeleton_simulator and the pose-correction
// methods: the check of a small JSON model ({"format": ..., "version": ...}) and
// correcting every estimate of an input in parallel into a joint prediction file.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string_view>

#include "core/json.h"
#include "methods/internal/correction_pairs.h"
#include "methods/method.h"

namespace posebench::methods::internal {

// Input `estimates` of every correction method: an estimator's joint predictions, read for
// training too.
MethodInput CorrectionEstimatesInput();

// The JSON model at `path`, refused with a one-line bad-input Error naming the file unless it is
// `format` (named `method` in the message) at `version`; a forest model file is named as such.
core::Json ReadJsonModel(const std::filesystem::path& path, std::string_view format,
                         std::string_view method, int version);

// Writes `correct(E)` for every estimate with all joints finite and E unchanged for the others
// (null joints stay null), one line per frame of `estimates`, frames in parallel; returns the
// seconds spent correcting.
double WriteCorrectedPredictions(
    const std::map<int64_t, CorrectionSkeleton>& estimates,
    const std::function<CorrectionSkeleton(const CorrectionSkeleton&)>& correct,
    const std::filesystem::path& predictions_path);

// ReadCorrectionTrainingPairs, refused naming the input when no frame has a finite estimate.
CorrectionTrainingPairs ReadNonEmptyTrainingPairs(const std::filesystem::path& dataset_dir,
                                                  const std::filesystem::path& estimates_path);

}  // namespace posebench::methods::internal
