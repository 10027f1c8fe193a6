#include "methods/internal/correction_io.h"

#include <vector>

#include "core/error.h"
#include "core/file.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "metrics/prediction_files.h"

namespace posebench::methods::internal {

MethodInput CorrectionEstimatesInput() {
  return {.name = "estimates",
          .task = "human_joints",
          .training = true,
          .summary = "an estimator's joint predictions (20 joints a frame) of the dataset"};
}

core::Json ReadJsonModel(const std::filesystem::path& path, std::string_view format,
                         std::string_view method, int version) {
  const std::string where = path.string();
  const std::string text = core::ReadFileToString(path);
  if (text.starts_with("PBFOREST"))
    throw core::Error::BadInput(
        where, core::StrCat("is a posebench forest model, not a ", method, " model"));
  const core::Json model = core::ParseJson(text, where);
  const std::string found = model.is_object() ? model.value("format", "") : "";
  if (found != format)
    throw core::Error::BadInput(
        where, core::StrCat("not a ", method, " model",
                            found.empty() ? " (format)" : core::StrCat(" (it holds ", found, ")")));
  if (model.value("version", 0) != version)
    throw core::Error::BadInput(
        where,
        core::StrCat(method, " model version ", model.value("version", 0), ", expected ", version));
  return model;
}

double WriteCorrectedPredictions(
    const std::map<int64_t, CorrectionSkeleton>& estimates,
    const std::function<CorrectionSkeleton(const CorrectionSkeleton&)>& correct,
    const std::filesystem::path& predictions_path) {
  std::vector<std::pair<int64_t, const CorrectionSkeleton*>> items;
  for (const auto& [f, skeleton] : estimates) items.emplace_back(f, &skeleton);
  std::vector<metrics::JointPredictionFrame> corrected(items.size());
  const auto start = core::SteadyClock::now();
  core::ParallelFor(0, static_cast<int64_t>(items.size()), 4, [&](int64_t b, int64_t e) {
    for (int64_t n = b; n < e; ++n) {
      const CorrectionSkeleton& es = *items[static_cast<size_t>(n)].second;
      corrected[static_cast<size_t>(n)].joints = es.allFinite() ? correct(es) : es;
    }
  });
  const double seconds = core::SecondsSince(start);
  std::map<int64_t, metrics::JointPredictionFrame> file;
  for (size_t n = 0; n < items.size(); ++n) file[items[n].first] = std::move(corrected[n]);
  metrics::WriteJointPredictions(predictions_path, file);
  return seconds;
}

CorrectionTrainingPairs ReadNonEmptyTrainingPairs(const std::filesystem::path& dataset_dir,
                                                  const std::filesystem::path& estimates_path) {
  CorrectionTrainingPairs pairs = ReadCorrectionTrainingPairs(dataset_dir, estimates_path);
  if (pairs.estimates.empty())
    throw core::Error::BadInput(
        estimates_path.string(),
        core::StrCat("no frame of ", dataset_dir.string(), " has a finite estimate to train on"));
  return pairs;
}

}  // namespace posebench::methods::internal
