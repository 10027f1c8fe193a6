// The parts of the `posebench` Python module (docs/python.md), each binding existing C++ APIs:
// datasets and frames (scenes/ readers), generation (scenes/generate.h), scoring
// (benchmarks/tasks.h, metrics/prediction_files.h) and depth-forest inference (forest/).
#pragma once

#include <pybind11/pybind11.h>

namespace posebench::python {

namespace py = pybind11;

void BindDatasets(py::module_& m);    // python/datasets.cpp
void BindForest(py::module_& m);      // python/forest.cpp
void BindEvaluation(py::module_& m);  // python/module.cpp: generate, evaluate, prediction files
void BindImagePredictions(py::module_& m);  // python/image_predictions.cpp: part, corr. folders
void BindFitting(py::module_& m);           // python/fitting.cpp: body-model fitting, pose priors

}  // namespace posebench::python
