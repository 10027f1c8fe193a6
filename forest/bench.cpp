#include "forest/bench.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "core/error.h"
#include "core/file.h"
#include "core/image.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "forest/depth_inference.h"
#include "forest/features.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/objectives.h"
#include "forest/sklearn_reference.h"
#include "forest/train.h"

namespace posebench::forest {
namespace {

// CPU seconds this process has used (all threads): on a shared machine, what the work actually
// got, next to the wall-clock times.
double ProcessCpuSeconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

// SHA-256 of a forest's model-file encoding: runs (and code versions) that should train the same
// forest can be compared byte for byte.
template <typename Params>
std::string ModelSha256(const Forest<Params>& forest) {
  return core::Sha256Hex(EncodeModel(ToRawModel(forest)));
}

using Eigen::Matrix3d;
using Eigen::Vector3d;

// The rotation by `angle` about coordinate axis `axis` (0 = x, 1 = y, 2 = z): Eigen::AngleAxisd's
// matrix with the axis' own diagonal entry set to exactly 1. Eigen computes that entry as
// (1 - cos) + cos, which rounds to 1 - 2^-53 for some angles past 90 degrees; the figures (and the
// model SHA-256s of the committed results) were posed with exactly 1. The other entries are
// exactly cos, +-sin and +0, as in the matrix written out.
Matrix3d AxisRotation(int axis, double angle) {
  Matrix3d rotation = Eigen::AngleAxisd(angle, Vector3d::Unit(axis)).toRotationMatrix();
  rotation(axis, axis) = 1.0;
  return rotation;
}

// A capsule in the figure's rest frame (x right, y down, metres) and the joint it swings about.
struct Capsule {
  Vector3d a, b;
  double radius;
  Vector3d joint;
  bool swings;
};

// Head, torso, two upper arms, two forearms, two thighs, two shins.
const std::vector<Capsule>& Figure() {
  static const std::vector<Capsule> figure = {
      {{0, -1.58, 0}, {0, -1.55, 0}, 0.11, {0, -1.45, 0}, false},
      {{0, -1.35, 0}, {0, -0.9, 0}, 0.16, {0, -1.1, 0}, false},
      {{-0.22, -1.38, 0}, {-0.27, -1.1, 0}, 0.055, {-0.22, -1.38, 0}, true},
      {{0.22, -1.38, 0}, {0.27, -1.1, 0}, 0.055, {0.22, -1.38, 0}, true},
      {{-0.27, -1.1, 0}, {-0.3, -0.82, 0}, 0.045, {-0.22, -1.38, 0}, true},
      {{0.27, -1.1, 0}, {0.3, -0.82, 0}, 0.045, {0.22, -1.38, 0}, true},
      {{-0.1, -0.85, 0}, {-0.11, -0.45, 0}, 0.075, {-0.1, -0.85, 0}, true},
      {{0.1, -0.85, 0}, {0.11, -0.45, 0}, 0.075, {0.1, -0.85, 0}, true},
      {{-0.11, -0.45, 0}, {-0.12, -0.05, 0}, 0.06, {-0.1, -0.85, 0}, true},
      {{0.11, -0.45, 0}, {0.12, -0.05, 0}, 0.06, {0.1, -0.85, 0}, true}};
  return figure;
}

// Ray (origin 0, unit direction d) against a capsule: distance to the first hit or -1.
// After Quilez's closed-form capsule intersection.
double IntersectCapsule(const Vector3d& d, const Vector3d& pa, const Vector3d& pb, double r) {
  const Vector3d ba = pb - pa, oa = -pa;
  const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa),
               oaoa = oa.dot(oa);
  const double a = baba - bard * bard, b = baba * rdoa - baoa * bard,
               c = baba * oaoa - baoa * baoa - r * r * baba;
  double h = b * b - a * c;
  if (h >= 0.0 && a > 1e-12) {
    const double t = (-b - std::sqrt(h)) / a;
    const double y = baoa + t * bard;
    if (y > 0.0 && y < baba) return t;
  }
  // Caps.
  double best = -1.0;
  for (const Vector3d& centre : {pa, pb}) {
    const Vector3d oc = -centre;
    const double bb = d.dot(oc), cc = oc.dot(oc) - r * r;
    h = bb * bb - cc;
    if (h > 0.0) {
      const double t = -bb - std::sqrt(h);
      if (t > 0.0 && (best < 0.0 || t < best)) best = t;
    }
  }
  return best;
}

// One procedural frame: depth (metres, 0 = background), primitive id and rest-frame surface point.
struct Frame {
  core::Image<float> depth_m;
  core::Image<int32_t> primitive;
  core::Image<float> rest_point_m;  // 3 channels.
};

constexpr int kWidth = 320, kHeight = 240;
constexpr double kFocal = 285.0;  // Kinect-like field of view at 320 x 240.

Frame RenderFigure(uint64_t seed, int index) {
  core::Rng rng =
      core::Rng::ForItem(seed, core::RngStream::kBenchForestFigure, static_cast<uint64_t>(index));
  const Matrix3d yaw = AxisRotation(1, rng.Uniform(-3.14159, 3.14159));
  // Braces: the three draws are made left to right.
  const Vector3d translation{rng.Uniform(-0.3, 0.3), rng.Uniform(0.75, 0.95),
                             rng.Uniform(2.2, 3.8)};
  const std::vector<Capsule>& figure = Figure();
  std::vector<double> swing(figure.size(), 0.0);
  for (size_t i = 2; i < figure.size(); i += 2) {
    swing[i] = rng.Uniform(-1.2, 1.2);  // Left and right limbs of a pair swing independently.
    if (i + 1 < figure.size()) swing[i + 1] = rng.Uniform(-1.2, 1.2);
  }
  // Forearms and shins follow their upper segment (same joint and angle).
  for (size_t i = 4; i < 6; ++i) swing[i] = swing[i - 2];
  for (size_t i = 8; i < 10; ++i) swing[i] = swing[i - 2];
  struct Posed {
    Vector3d a, b;
    double r;
    Matrix3d rotation;
    Vector3d t;
  };
  std::vector<Posed> posed;
  for (size_t i = 0; i < figure.size(); ++i) {
    const Capsule& c = figure[i];
    const Matrix3d local = c.swings ? AxisRotation(0, swing[i]) : Matrix3d::Identity().eval();
    const Matrix3d rotation = yaw * local;
    const Vector3d t = yaw * (c.joint - local * c.joint) + translation;
    posed.push_back({rotation * c.a + t, rotation * c.b + t, c.radius, rotation, t});
  }
  Frame f{core::Image<float>(kWidth, kHeight, 1, 0.0f),
          core::Image<int32_t>(kWidth, kHeight, 1, -1),
          core::Image<float>(kWidth, kHeight, 3, 0.0f)};
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const Vector3d d =
          Vector3d((x - (kWidth - 1) / 2.0) / kFocal, (y - (kHeight - 1) / 2.0) / kFocal, 1.0)
              .normalized();
      double best = -1.0;
      int hit = -1;
      for (size_t i = 0; i < posed.size(); ++i) {
        const double t = IntersectCapsule(d, posed[i].a, posed[i].b, posed[i].r);
        if (t > 0.0 && (best < 0.0 || t < best)) {
          best = t;
          hit = static_cast<int>(i);
        }
      }
      if (hit < 0) continue;
      const Vector3d p = d * best;
      const Posed& q = posed[static_cast<size_t>(hit)];
      const Vector3d rest = q.rotation.transpose() * (p - q.t);
      f.depth_m(x, y) = static_cast<float>(p.z());
      f.primitive(x, y) = hit;
      for (int c = 0; c < 3; ++c) f.rest_point_m(x, y, c) = static_cast<float>(rest[c]);
    }
  return f;
}

struct DenseData {
  std::vector<float> rows;
  std::vector<int32_t> labels;
};

// Ten classes, each a mixture of three Gaussian blobs in the first 16 of 64 features; the other
// 48 features are noise.
DenseData MakeDense(int64_t n, int features, int classes, uint64_t seed, uint64_t part) {
  const int informative = std::min(16, features);
  core::Rng centres_rng = core::Rng::ForItem(seed, core::RngStream::kBenchForestDense, 0);
  std::vector<double> centres(static_cast<size_t>(classes * 3 * informative));
  for (double& c : centres) c = centres_rng.Normal(0.0, 1.0);
  DenseData d;
  d.rows.resize(static_cast<size_t>(n) * static_cast<size_t>(features));
  d.labels.resize(static_cast<size_t>(n));
  core::ParallelFor(0, n, 4096, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      core::Rng rng = core::Rng::ForItem(seed, core::RngStream::kBenchForestDense,
                                         core::HashCombine(part, static_cast<uint64_t>(i)));
      const int c = static_cast<int>(rng.UniformInt(static_cast<uint32_t>(classes)));
      const int blob = static_cast<int>(rng.UniformInt(3));
      float* row = d.rows.data() + i * features;
      for (int f = 0; f < features; ++f) {
        const double centre =
            f < informative ? centres[static_cast<size_t>((c * 3 + blob) * informative + f)] : 0.0;
        row[f] = static_cast<float>(centre + rng.Normal(0.0, 0.9));
      }
      d.labels[static_cast<size_t>(i)] = c;
    }
  });
  return d;
}

core::Json DenseBenchmark(const BenchOptions& o) {
  const DenseData train =
      MakeDense(o.dense_train_samples, o.dense_features, o.dense_classes, o.seed, 1);
  const DenseData test =
      MakeDense(o.dense_test_samples, o.dense_features, o.dense_classes, o.seed, 2);
  core::Json result;
  result["dense_task"] = {{"train_samples", o.dense_train_samples},
                          {"test_samples", o.dense_test_samples},
                          {"features", o.dense_features},
                          {"classes", o.dense_classes},
                          {"trees", o.dense_trees},
                          {"max_depth", o.dense_depth},
                          {"candidate_features_per_node", o.dense_candidates},
                          {"min_samples_split", o.dense_min_samples_split},
                          {"bootstrap", true},
                          {"posebench_thresholds_per_feature", o.dense_thresholds}};

  const std::vector<float> train_cols =
      ToColumnMajor(train.rows, o.dense_train_samples, o.dense_features);
  const std::vector<float> test_cols =
      ToColumnMajor(test.rows, o.dense_test_samples, o.dense_features);
  TrainOptions options;
  options.num_trees = o.dense_trees;
  options.max_depth = o.dense_depth;
  options.candidate_features = o.dense_candidates;
  options.candidate_thresholds = o.dense_thresholds;
  options.min_samples_split = o.dense_min_samples_split;
  options.bootstrap = true;
  options.seed = o.seed;
  const AxisAlignedFeature feature(train_cols, o.dense_train_samples, o.dense_features);
  const ShannonObjective objective(train.labels, o.dense_classes);
  const ClassHistogramLeaf leaf(train.labels, o.dense_classes);
  auto accuracy_of = [&](const Forest<AxisAlignedFeature::Params>& forest) {
    const AxisAlignedFeature test_feature(test_cols, o.dense_test_samples, o.dense_features);
    std::vector<float> p(static_cast<size_t>(o.dense_test_samples * o.dense_classes));
    PredictAverage(forest, test_feature, o.dense_test_samples, p);
    const auto predicted = ArgMaxRows(p, o.dense_classes);
    int64_t correct = 0;
    for (size_t i = 0; i < predicted.size(); ++i) correct += predicted[i] == test.labels[i];
    return static_cast<double>(correct) / static_cast<double>(o.dense_test_samples);
  };
  const int threads = core::DefaultThreadCount();
  TrainSummary summary;
  double cpu = ProcessCpuSeconds();
  const auto forest = Train(feature, objective, leaf, o.dense_train_samples, options, &summary);
  result["posebench_train_cpu_s"] = ProcessCpuSeconds() - cpu;
  result["posebench_train_s"] = summary.elapsed_s;
  result["posebench_threads"] = threads;
  result["posebench_accuracy"] = accuracy_of(forest);
  result["posebench_nodes"] = summary.num_nodes;
  result["posebench_depth_reached"] = summary.max_depth_reached;
  result["model_sha256"]["dense"] = ModelSha256(forest);
  // Training time on one thread, as many as OpenCV's RTrees uses: the like-for-like comparison.
  // 0 when the one-thread run is skipped on more threads.
  double one_thread_s = threads == 1 ? summary.elapsed_s : 0.0;
  if (o.run_dense_one_thread) {
    core::SetDefaultThreadCount(1);
    TrainSummary one;
    cpu = ProcessCpuSeconds();
    const auto forest_one = Train(feature, objective, leaf, o.dense_train_samples, options, &one);
    result["posebench_train_cpu_s_1_thread"] = ProcessCpuSeconds() - cpu;
    core::SetDefaultThreadCount(threads);
    result["posebench_train_s_1_thread"] = one.elapsed_s;
    one_thread_s = one.elapsed_s;
    result["one_and_all_threads_identical"] = ModelSha256(forest_one) == ModelSha256(forest);
    core::Log(core::LogLevel::kInfo,
              core::StrCat("bench forest: posebench dense ", summary.elapsed_s, " s (", threads,
                           " threads), ", one.elapsed_s, " s (1 thread)"));
  }

  if (o.run_opencv) {
    const int cv_threads = cv::getNumThreads();
    cv::setNumThreads(1);
    cv::Mat x(static_cast<int>(o.dense_train_samples), o.dense_features, CV_32F,
              const_cast<float*>(train.rows.data()));
    cv::Mat y(static_cast<int>(o.dense_train_samples), 1, CV_32S,
              const_cast<int32_t*>(train.labels.data()));
    cv::Mat var_type(1, o.dense_features + 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
    var_type.at<uint8_t>(0, o.dense_features) = cv::ml::VAR_CATEGORICAL;
    auto data = cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y, cv::noArray(), cv::noArray(),
                                          cv::noArray(), var_type);
    auto rtrees = cv::ml::RTrees::create();
    rtrees->setMaxDepth(o.dense_depth);
    rtrees->setMinSampleCount(o.dense_min_samples_split);
    rtrees->setRegressionAccuracy(0.0f);
    rtrees->setUseSurrogates(false);
    rtrees->setCVFolds(0);
    rtrees->setCalculateVarImportance(false);
    rtrees->setActiveVarCount(o.dense_candidates);
    rtrees->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, o.dense_trees, 0.0));
    const auto start = core::SteadyClock::now();
    const double cv_cpu = ProcessCpuSeconds();
    rtrees->train(data);
    const double cv_train_s = core::SecondsSince(start);
    result["opencv_train_cpu_s"] = ProcessCpuSeconds() - cv_cpu;
    cv::Mat xt(static_cast<int>(o.dense_test_samples), o.dense_features, CV_32F,
               const_cast<float*>(test.rows.data()));
    cv::Mat predicted;
    rtrees->predict(xt, predicted);
    int64_t correct = 0;
    for (int i = 0; i < predicted.rows; ++i)
      correct += static_cast<int>(std::lround(predicted.at<float>(i, 0))) ==
                 test.labels[static_cast<size_t>(i)];
    cv::setNumThreads(cv_threads);
    result["opencv_train_s"] = cv_train_s;
    result["opencv_threads"] = 1;
    result["opencv_version"] = CV_VERSION;
    result["opencv_accuracy"] =
        static_cast<double>(correct) / static_cast<double>(o.dense_test_samples);
    // Like for like: both on one thread. All threads against OpenCV's one is not (notes).
    if (one_thread_s > 0.0) result["speedup_vs_opencv"] = cv_train_s / one_thread_s;
    result["speedup_vs_opencv_all_threads"] = cv_train_s / summary.elapsed_s;
    core::Log(core::LogLevel::kInfo, core::StrCat("bench forest: opencv dense ", cv_train_s, " s"));
  }

  if (o.run_sklearn) {
    // The second reference: scikit-learn's RandomForestClassifier with the same trees, depth,
    // candidate features (max_features), min samples, bootstrap and split criterion (Shannon
    // entropy, as ShannonObjective), n_jobs = posebench's threads, on the same rows, run by
    // Debian's python3 (forest/sklearn_reference.h).
    ScikitLearnOptions sk;
    sk.trees = o.dense_trees;
    sk.max_depth = o.dense_depth;
    sk.max_features = o.dense_candidates;
    sk.min_samples_split = o.dense_min_samples_split;
    sk.bootstrap = true;
    sk.criterion = "entropy";
    sk.n_jobs = threads;
    sk.seed = o.seed;
    const ScikitLearnSummary s = RunScikitLearnForest(train.rows, train.labels, test.rows,
                                                      test.labels, o.dense_features, sk);
    result["sklearn_available"] = s.available;
    if (s.available) {
      result["sklearn_version"] = s.version;
      result["sklearn_n_jobs"] = s.n_jobs;
      result["sklearn_criterion"] = s.criterion;
      result["sklearn_train_s"] = s.train_s;
      result["sklearn_train_cpu_s"] = s.train_cpu_s;
      result["sklearn_accuracy"] = s.accuracy;
      result["speedup_vs_sklearn"] = s.train_s / summary.elapsed_s;
      core::Log(core::LogLevel::kInfo,
                core::StrCat("bench forest: scikit-learn ", s.version, " dense ", s.train_s,
                             " s (n_jobs ", s.n_jobs, ")"));
    } else {
      result["sklearn_unavailable_reason"] = s.reason;
      core::Log(core::LogLevel::kInfo, core::StrCat("bench forest: no scikit-learn: ", s.reason));
    }
  }
  return result;
}

struct DepthData {
  std::vector<Frame> frames;
  DepthImageSamples samples;
  std::vector<float> rest_points;  // 3 per sample.
};

DepthData MakeDepthData(const BenchOptions& o, int first_frame, int num_frames,
                        int pixels_per_image) {
  DepthData data;
  data.frames.resize(static_cast<size_t>(num_frames));
  core::ParallelFor(0, num_frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i)
      data.frames[static_cast<size_t>(i)] = RenderFigure(o.seed, first_frame + static_cast<int>(i));
  });
  for (int i = 0; i < num_frames; ++i) {
    const Frame& f = data.frames[static_cast<size_t>(i)];
    data.samples.depth_m.push_back(f.depth_m.view());
    std::vector<PixelSample> fg;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        if (f.primitive(x, y) >= 0)
          fg.push_back(
              {static_cast<uint32_t>(i), static_cast<uint16_t>(x), static_cast<uint16_t>(y)});
    if (fg.empty()) continue;
    core::Rng rng = core::Rng::ForItem(o.seed, core::RngStream::kBenchForestPixel,
                                       static_cast<uint64_t>(first_frame + i));
    for (int k = 0; k < pixels_per_image; ++k) {
      const PixelSample px = fg[rng.UniformInt(static_cast<uint32_t>(fg.size()))];
      data.samples.pixels.push_back(px);
      for (int c = 0; c < 3; ++c) data.rest_points.push_back(f.rest_point_m(px.x, px.y, c));
    }
  }
  return data;
}

// Farthest-point sampling of `count` points from `pool` (3 per point): a near-uniform
// discretisation U' of the figure's surface; the first `parts` points seed the parts.
std::vector<float> FarthestPoints(const std::vector<float>& pool, int count) {
  const size_t n = pool.size() / 3;
  std::vector<double> dist(n, 1e30);
  std::vector<float> chosen;
  size_t next = 0;
  for (int k = 0; k < count && k < static_cast<int>(n); ++k) {
    chosen.insert(chosen.end(), pool.begin() + static_cast<std::ptrdiff_t>(next * 3),
                  pool.begin() + static_cast<std::ptrdiff_t>(next * 3 + 3));
    size_t far = 0;
    for (size_t i = 0; i < n; ++i) {
      double d2 = 0;
      for (size_t c = 0; c < 3; ++c) d2 += std::pow(pool[i * 3 + c] - pool[next * 3 + c], 2);
      dist[i] = std::min(dist[i], d2);
      if (dist[i] > dist[far]) far = i;
    }
    next = far;
  }
  return chosen;
}

std::vector<int32_t> NearestPoint(const std::vector<float>& queries,
                                  const std::vector<float>& points, int limit) {
  std::vector<int32_t> out(queries.size() / 3);
  core::ParallelFor(0, static_cast<int64_t>(out.size()), 1024, [&](int64_t b, int64_t e) {
    for (int64_t q = b; q < e; ++q) {
      double best = 1e30;
      int32_t arg = 0;
      for (int p = 0; p < limit; ++p) {
        double d2 = 0;
        for (int c = 0; c < 3; ++c)
          d2 += std::pow(
              queries[static_cast<size_t>(q * 3 + c)] - points[static_cast<size_t>(p * 3 + c)], 2);
        if (d2 < best) {
          best = d2;
          arg = p;
        }
      }
      out[static_cast<size_t>(q)] = arg;
    }
  });
  return out;
}

core::Json DepthBenchmark(const BenchOptions& o) {
  core::Json result;
  auto start = core::SteadyClock::now();
  const DepthData train = MakeDepthData(o, 0, o.depth_images, o.depth_pixels_per_image);
  const double render_s = core::SecondsSince(start);
  const int64_t n = static_cast<int64_t>(train.samples.pixels.size());
  // U': farthest points of the training samples' rest-frame surface points; parts from the first.
  const std::vector<float> discretisation = FarthestPoints(train.rest_points, o.msig_points);
  const int v = static_cast<int>(discretisation.size() / 3);
  const std::vector<int32_t> bins = NearestPoint(train.rest_points, discretisation, v);
  const std::vector<int32_t> part_of_point = NearestPoint(discretisation, discretisation, o.parts);
  std::vector<int32_t> parts(bins.size());
  for (size_t i = 0; i < bins.size(); ++i) parts[i] = part_of_point[static_cast<size_t>(bins[i])];
  const double sigma_m = 0.04;
  const MetricSpaceKernel kernel =
      MetricSpaceKernel::FromEuclideanPoints(discretisation, 3, sigma_m);

  result["depth_data"] = {
      {"source", "procedural: ray-cast capsule figure (10 capsules), not the posebench renderer"},
      {"images", o.depth_images},
      {"image_size", {kWidth, kHeight}},
      {"samples", n},
      {"render_s", render_s},
      {"msig_points", v},
      {"msig_kernel",
       "Euclidean rest-frame distance, sigma 0.04 m, cut at 3 sigma, rows normalised"},
      {"msig_kernel_entries", kernel.neighbour.size()},
      {"parts", o.parts}};

  DepthComparisonFeature::Options feature_options;
  const DepthComparisonFeature feature(train.samples, feature_options);
  TrainOptions options;
  options.num_trees = 1;
  options.max_depth = o.depth_depth;
  options.candidate_features = o.depth_candidates;
  options.candidate_thresholds = o.depth_thresholds;
  options.min_samples_split = 10;
  options.seed = o.seed;
  const int threads = core::DefaultThreadCount();
  result["tree_settings"] = {{"trees", 1},
                             {"max_depth", o.depth_depth},
                             {"candidate_features", o.depth_candidates},
                             {"candidate_thresholds", o.depth_thresholds},
                             {"min_samples_split", 10},
                             {"threads", threads}};

  const ShannonObjective parts_objective(parts, o.parts);
  const ClassHistogramLeaf parts_leaf(parts, o.parts);
  double cpu = 0.0, shannon_cpu_s = 0.0;
  TrainSummary shannon;
  if (o.run_shannon) {
    cpu = ProcessCpuSeconds();
    const auto shannon_forest = Train(feature, parts_objective, parts_leaf, n, options, &shannon);
    shannon_cpu_s = ProcessCpuSeconds() - cpu;
    result["model_sha256"]["shannon"] = ModelSha256(shannon_forest);
    result["shannon_train_s"] = shannon.elapsed_s;
    result["shannon_train_cpu_s"] = shannon_cpu_s;
    result["depth_feature_evals_per_cpu_s"] =
        static_cast<double>(shannon.feature_evaluations) / shannon_cpu_s;
    result["shannon_depth_reached"] = shannon.max_depth_reached;
    result["depth_feature_evaluations"] = shannon.feature_evaluations;
    result["depth_feature_evals_per_s_per_core"] =
        static_cast<double>(shannon.feature_evaluations) / shannon.elapsed_s / threads;
    core::Log(core::LogLevel::kInfo,
              core::StrCat("bench forest: shannon ", shannon.elapsed_s, " s"));
  }

  if (o.run_msig) {
    TrainSummary msig;
    const MsigObjective msig_objective(bins, kernel);
    const ClassHistogramLeaf bin_leaf(bins, v);
    cpu = ProcessCpuSeconds();
    const auto msig_forest = Train(feature, msig_objective, bin_leaf, n, options, &msig);
    const double msig_cpu_s = ProcessCpuSeconds() - cpu;
    result["model_sha256"]["msig"] = ModelSha256(msig_forest);
    result["msig_train_s"] = msig.elapsed_s;
    result["msig_train_cpu_s"] = msig_cpu_s;
    if (o.run_shannon) {
      result["msig_over_shannon_cpu"] = msig_cpu_s / shannon_cpu_s;
      result["msig_over_shannon"] = msig.elapsed_s / shannon.elapsed_s;
    }
    result["msig_depth_reached"] = msig.max_depth_reached;
    core::Log(core::LogLevel::kInfo, core::StrCat("bench forest: msig ", msig.elapsed_s, " s"));
  }

  if (!o.run_inference) return result;
  // Inference: inference_trees trees of depth up to 20 on parts, then whole 320 x 240 frames.
  TrainOptions inference_options = options;
  inference_options.num_trees = o.inference_trees;
  inference_options.max_depth = 20;
  inference_options.candidate_features = 50;
  TrainSummary inference_train;
  const auto forest =
      Train(feature, parts_objective, parts_leaf, n, inference_options, &inference_train);
  if (!o.save_model.empty()) {
    Forest<DepthComparisonFeature::Params> saved = forest;
    saved.metadata = core::Json({{"classes", o.parts},
                                 {"source", "posebench bench forest (procedural depth images)"}})
                         .dump();
    SaveForest(o.save_model, saved);
  }
  const DepthData test = MakeDepthData(o, 1000000, o.inference_frames, 0);
  double all_s = 0.0, fg_s = 0.0, all_cpu_s = 0.0;
  int64_t fg_pixels = 0;
  std::vector<float> out(static_cast<size_t>(kWidth * kHeight * o.parts));
  for (int i = 0; i < o.inference_frames; ++i) {
    DepthImageSamples frame;
    frame.depth_m.push_back(test.frames[static_cast<size_t>(i)].depth_m.view());
    DepthImageSamples foreground;
    foreground.depth_m.push_back(test.frames[static_cast<size_t>(i)].depth_m.view());
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const PixelSample px{0, static_cast<uint16_t>(x), static_cast<uint16_t>(y)};
        frame.pixels.push_back(px);
        if (test.frames[static_cast<size_t>(i)].primitive(x, y) >= 0)
          foreground.pixels.push_back(px);
      }
    fg_pixels += static_cast<int64_t>(foreground.pixels.size());
    start = core::SteadyClock::now();
    cpu = ProcessCpuSeconds();
    const DepthComparisonFeature all_feature(frame, feature_options);
    PredictAverage(forest, all_feature, static_cast<int64_t>(frame.pixels.size()), out);
    all_s += core::SecondsSince(start);
    all_cpu_s += ProcessCpuSeconds() - cpu;
    start = core::SteadyClock::now();
    const DepthComparisonFeature fg_feature(foreground, feature_options);
    PredictAverage(forest, fg_feature, static_cast<int64_t>(foreground.pixels.size()), out);
    fg_s += core::SecondsSince(start);
  }
  // The whole-image evaluator (depth_inference.h): every pixel, then surface pixels only.
  const DepthForestEvaluator evaluator(forest, feature_options);
  double image_all_s = 0.0, image_fg_s = 0.0;
  std::vector<float> reference(out.size());
  bool evaluator_matches = true;
  for (int i = 0; i < o.inference_frames; ++i) {
    const core::ImageView<const float> depth = test.frames[static_cast<size_t>(i)].depth_m.view();
    start = core::SteadyClock::now();
    evaluator.PredictAverage(depth, out, {.skip_background = false});
    image_all_s += core::SecondsSince(start);
    start = core::SteadyClock::now();
    evaluator.PredictAverage(depth, out, {.skip_background = true});
    image_fg_s += core::SecondsSince(start);
    if (i == 0) {
      DepthImageSamples frame;
      frame.depth_m.push_back(depth);
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
          frame.pixels.push_back({0, static_cast<uint16_t>(x), static_cast<uint16_t>(y)});
      const DepthComparisonFeature all_feature(frame, feature_options);
      PredictAverage(forest, all_feature, static_cast<int64_t>(frame.pixels.size()), reference);
      std::vector<float> every(out.size());
      evaluator.PredictAverage(depth, every, {.skip_background = false});
      evaluator_matches = every == reference;
    }
  }
  const double frame_pixels = static_cast<double>(kWidth) * kHeight * o.inference_frames;
  result["inference"] = {
      {"trees", o.inference_trees},
      {"depth_reached", inference_train.max_depth_reached},
      {"frames", o.inference_frames},
      {"threads", threads},
      {"generic_all_pixels_frames_per_s", o.inference_frames / all_s},
      {"generic_foreground_only_frames_per_s", o.inference_frames / fg_s},
      {"foreground_pixels_per_frame", static_cast<double>(fg_pixels) / o.inference_frames},
      {"all_pixels_frames_per_s", o.inference_frames / image_all_s},
      {"foreground_only_frames_per_s", o.inference_frames / image_fg_s},
      {"evaluator_equals_generic", evaluator_matches},
      {"notes",
       "generic_*: PredictAverage over a DepthComparisonFeature built per frame (pixel list); "
       "the others: DepthForestEvaluator on the depth image, every pixel (all_pixels) or only "
       "pixels with a surface, background left at zero (foreground_only, the Kinect pipeline "
       "after segmentation)"}};
  result["inference_pixels_per_s"] = frame_pixels / image_all_s;
  result["model_sha256"]["inference"] = ModelSha256(forest);
  return result;
}

// What the numbers compare and what each timer covers, written into the results.
core::Json BenchNotes() {
  return {
      {"comparison",
       "posebench_*, opencv_* and sklearn_* train forests on the same rows in the same run, with "
       "the same trees, max_depth, min_samples_split, candidate features per node and bootstrap "
       "(per tree, as many draws with replacement as there are samples), and are scored on the "
       "same test rows (*_accuracy)."},
      {"threads",
       "speedup_vs_opencv = opencv_train_s / posebench_train_s_1_thread: both on one thread "
       "(OpenCV's RTrees training is serial; it runs under cv::setNumThreads(1)); absent when "
       "dense-1-thread is skipped on more than one thread. speedup_vs_opencv_all_threads = "
       "opencv_train_s / posebench_train_s: posebench on posebench_threads against OpenCV on "
       "one, not like for like. speedup_vs_sklearn = sklearn_train_s / posebench_train_s: "
       "scikit-learn with n_jobs = posebench_threads, like for like."},
      {"split_search",
       "posebench scores at most posebench_thresholds_per_feature thresholds per candidate "
       "feature, 'at evenly spaced order statistics of a random subsample of responses' "
       "(ThresholdMode::kQuantiles): 'order statistics of a subsample of 4 * "
       "count responses (all of them when the node is small)' (ChooseThresholds, count = "
       "posebench_thresholds_per_feature), by Shannon information gain (ShannonObjective); each "
       "candidate feature is drawn on its own, so a node can draw one twice. OpenCV's RTrees "
       "draws its candidate features without repeats, sorts the node's values of each and "
       "scores every split between two distinct values (exhaustive), by the Gini index. "
       "scikit-learn (splitter 'best', criterion sklearn_criterion = 'entropy', Shannon as "
       "posebench) draws without repeats too, sorts and scores every split between distinct "
       "values (exhaustive). Nodes with fewer than min_samples_split samples become leaves in "
       "posebench and scikit-learn; OpenCV (setMinSampleCount) also leaves nodes with exactly "
       "that many."},
      {"timers",
       "posebench_train_s: Train() alone (TrainSummary::elapsed_s: per-tree bootstrap draws, "
       "split search, partitioning, leaf histograms) on a column-major copy of the rows made "
       "before the clock starts; making the data and that copy are not timed. opencv_train_s: "
       "RTrees::train() alone, all it does (copying what it needs from the TrainData, the "
       "bootstrap draws, the trees); cv::ml::TrainData::create over the same row-major rows "
       "runs before the clock starts. sklearn_train_s: RandomForestClassifier.fit() alone, "
       "timed with time.perf_counter inside the child python: scikit-learn's input checks and "
       "label encoding, joblib's threads and the trees; not python's start-up, the imports, "
       "writing and reading the arrays, or predict(). *_train_cpu_s: the process's CPU time "
       "over the same span, all its threads. Predictions for *_accuracy are not timed."},
      {"depth_images",
       "Procedural (depth_data.source: a ray-cast figure of ten capsules), not made by "
       "posebench's renderer."}};
}

}  // namespace

static std::string LoadAverage() {
  try {
    std::string text = core::ReadFileToString("/proc/loadavg");
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    return text;
  } catch (const core::Error&) {
    return "unknown";
  }
}

core::Json RunForestBenchmark(const BenchOptions& options) {
  // Other work on the machine slows every number here; the load average says how much there was.
  const std::string load_before = LoadAverage();
  core::Json result = options.run_dense ? DenseBenchmark(options) : core::Json::object();
  if (options.run_shannon || options.run_msig || options.run_inference) {
    core::Json depth = DepthBenchmark(options);
    core::Json hashes = result.value("model_sha256", core::Json::object());
    hashes.update(depth.value("model_sha256", core::Json::object()));
    result.update(depth);
    result["model_sha256"] = hashes;
  }
  result["load_average_before"] = load_before;
  result["load_average_after"] = LoadAverage();
  result["notes"] = BenchNotes();
  return result;
}

}  // namespace posebench::forest
