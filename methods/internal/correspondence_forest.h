// The shared implementation of the correspondence-forest methods (`vitruvian_parts`,
// `msig_corr`; methods/correspondence_forest.h): training a model from a human dataset with
// correspondences, and the Method both register with their objective.
#pragma once

#include <memory>

#include "forest/repopulate.h"
#include "forest/train_options.h"
#include "methods/canonical_body.h"
#include "methods/correspondence_forest.h"
#include "methods/method.h"
#include "scenes/human_dataset.h"

namespace posebench::methods::internal {

struct CorrespondenceTrainReport {
  int64_t structure_frames = 0;
  int64_t structure_pixels = 0;
  int64_t repopulation_pixels = 0;
  forest::TrainSummary structure;        // Growing the trees (the objective's cost).
  forest::RepopulateSummary repopulate;  // Refitting the leaves.
  double repopulate_s = 0.0;             // Repopulation and projection.
};

// Trains the forest on frames [0, data.frames()) of `data`, whose canonical body is `body`: the
// first options.structure_fraction of them (at least one) grow the structure with `objective`,
// every frame repopulates the leaves. Returns the model with its metadata set.
CorrespondenceForestModel TrainCorrespondenceForest(const scenes::HumanDataset& data,
                                                    const CanonicalBody& body,
                                                    CorrespondenceObjective objective,
                                                    const CorrespondenceForestOptions& options,
                                                    CorrespondenceTrainReport* report);

// The method named CorrespondenceMethodName(objective), predicting tasks human_correspondences
// (default) and human_parts (the part of each pixel's predicted vertex).
std::unique_ptr<Method> MakeCorrespondenceForestMethod(CorrespondenceObjective objective,
                                                       std::string_view summary);

}  // namespace posebench::methods::internal
