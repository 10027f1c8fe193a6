#include "fitting/normalized_cut.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <Eigen/Eigenvalues>
#include <Spectra/SymEigsSolver.h>

#include "core/error.h"
#include "core/strings.h"

namespace posebench::fitting {
namespace {

constexpr std::string_view kWhere = "NormalizedCut";

// D^-1/2 W D^-1/2 - z0 z0ᵀ as a Spectra operator: the normalised affinity with its known top
// eigenvector z0 = D^1/2 1 / |D^1/2 1| (eigenvalue 1) deflated. Without the deflation a graph of
// nearly disconnected parts has a (numerically) repeated eigenvalue 1, which Lanczos resolves
// unreliably; with it the wanted eigenvector is simply the top one.
class DeflatedOp {
 public:
  using Scalar = double;

  DeflatedOp(const Eigen::MatrixXd& normalized, const Eigen::VectorXd& top)
      : normalized_(normalized), top_(top) {}

  Eigen::Index rows() const { return normalized_.rows(); }
  Eigen::Index cols() const { return normalized_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, normalized_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, normalized_.rows());
    y.noalias() = normalized_ * x;
    y -= top_ * top_.dot(x);
  }

 private:
  const Eigen::MatrixXd& normalized_;
  const Eigen::VectorXd& top_;
};

// The best two-way cut of one cluster: `first` holds the nodes with y at or below the threshold.
struct TwoWayCut {
  double ncut = 0.0;
  std::vector<int> first;
  std::vector<int> second;
  bool fallback = false;
};

struct Cluster {
  std::vector<int> nodes;  // Ascending.
  std::optional<TwoWayCut> cut;
};

class Partitioner {
 public:
  Partitioner(const Eigen::MatrixXd& affinity, const NormalizedCutOptions& options,
              NormalizedCutSummary& summary)
      : affinity_(affinity), options_(options), summary_(summary) {}

  // Shi & Malik §3: the relaxed indicator y of (D - W) y = λ D y's second-smallest λ, thresholded
  // at options.candidate_splits evenly spaced values; the smallest Ncut wins.
  TwoWayCut BestCut(const std::vector<int>& nodes) {
    const auto n = static_cast<Eigen::Index>(nodes.size());
    Eigen::MatrixXd normalized(n, n);
    for (Eigen::Index q = 0; q < n; ++q)
      for (Eigen::Index p = 0; p < n; ++p)
        normalized(p, q) = affinity_(nodes[static_cast<size_t>(p)], nodes[static_cast<size_t>(q)]);
    const Eigen::VectorXd degree = normalized.rowwise().sum();
    Eigen::VectorXd inv_sqrt_degree(n);
    for (Eigen::Index i = 0; i < n; ++i)
      inv_sqrt_degree[i] = degree[i] > 0.0 ? 1.0 / std::sqrt(degree[i]) : 0.0;
    for (Eigen::Index q = 0; q < n; ++q)
      for (Eigen::Index p = 0; p < n; ++p)
        normalized(p, q) *= inv_sqrt_degree[p] * inv_sqrt_degree[q];
    Eigen::VectorXd top = degree.cwiseSqrt();
    const double top_norm = top.norm();
    if (top_norm > 0.0) top /= top_norm;

    const Eigen::VectorXd z = SecondEigenvector(normalized, top);
    const Eigen::VectorXd y = inv_sqrt_degree.cwiseProduct(z);

    // Nodes in ascending y, ties by node order: every threshold cut is a prefix.
    std::vector<int> order(nodes.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return y[a] < y[b]; });
    const double y_min = y[order.front()];
    const double y_max = y[order.back()];
    std::vector<size_t> prefixes;
    if (y_max > y_min) {
      size_t prefix = 0;
      const int splits = options_.candidate_splits;
      for (int c = 1; c <= splits; ++c) {
        const double threshold = y_min + (y_max - y_min) * c / (splits + 1);
        while (prefix < order.size() && y[order[prefix]] <= threshold) ++prefix;
        if (prefix > 0 && prefix < order.size() && (prefixes.empty() || prefixes.back() != prefix))
          prefixes.push_back(prefix);
      }
    }
    TwoWayCut cut;
    if (prefixes.empty()) {
      // The eigenvector does not separate the cluster (e.g. identical nodes): halve it.
      std::iota(order.begin(), order.end(), 0);
      prefixes.push_back(order.size() / 2);
      cut.fallback = true;
    }
    const auto [ncut, prefix] = SmallestNcut(nodes, order, degree, prefixes);
    cut.ncut = ncut;
    for (size_t i = 0; i < order.size(); ++i)
      (i < prefix ? cut.first : cut.second).push_back(nodes[static_cast<size_t>(order[i])]);
    std::sort(cut.first.begin(), cut.first.end());
    std::sort(cut.second.begin(), cut.second.end());
    return cut;
  }

 private:
  // The eigenvector of the largest eigenvalue of normalized - top topᵀ.
  Eigen::VectorXd SecondEigenvector(const Eigen::MatrixXd& normalized, const Eigen::VectorXd& top) {
    const Eigen::Index n = normalized.rows();
    if (n >= std::max(options_.dense_solver_below, 3)) {
      DeflatedOp op(normalized, top);
      const auto ncv = static_cast<Eigen::Index>(std::min<Eigen::Index>(n, 24));
      Spectra::SymEigsSolver<DeflatedOp> solver(op, 1, ncv);
      solver.init();
      solver.compute(Spectra::SortRule::LargestAlge, options_.eigen_max_iterations,
                     options_.eigen_tolerance);
      if (solver.info() == Spectra::CompInfo::Successful) {
        ++summary_.spectra_solves;
        return solver.eigenvectors().col(0);
      }
    }
    ++summary_.dense_solves;
    const Eigen::MatrixXd deflated = normalized - top * top.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(deflated);
    if (solver.info() != Eigen::Success)
      throw core::Error::Internal("NormalizedCut: the dense eigensolver did not converge");
    return solver.eigenvectors().col(n - 1);  // Eigenvalues ascend.
  }

  // Shi & Malik Eq. 2, Ncut(A, B) = cut(A, B) / assoc(A, V) + cut(A, B) / assoc(B, V), for A the
  // first `prefix` nodes of `order`, at each of the ascending `prefixes`; the smallest value and
  // its prefix (the first on ties). assoc(A, A) grows by one row per node moved into A.
  std::pair<double, size_t> SmallestNcut(const std::vector<int>& nodes,
                                         const std::vector<int>& order,
                                         const Eigen::VectorXd& degree,
                                         const std::vector<size_t>& prefixes) const {
    const double volume = degree.sum();
    double volume_a = 0.0;
    double assoc_aa = 0.0;
    size_t in_a = 0;
    double best = std::numeric_limits<double>::infinity();
    size_t best_prefix = prefixes.front();
    for (const size_t prefix : prefixes) {
      for (; in_a < prefix; ++in_a) {
        const int i = order[in_a];
        const auto column = affinity_.col(nodes[static_cast<size_t>(i)]);
        double to_a = 0.0;
        for (size_t k = 0; k < in_a; ++k) to_a += column[nodes[static_cast<size_t>(order[k])]];
        assoc_aa += 2.0 * to_a + column[nodes[static_cast<size_t>(i)]];
        volume_a += degree[i];
      }
      const double cut = std::max(volume_a - assoc_aa, 0.0);
      const double volume_b = volume - volume_a;
      // A side without any affinity (isolated nodes) is disconnected: it contributes 0.
      const double ncut =
          (volume_a > 0.0 ? cut / volume_a : 0.0) + (volume_b > 0.0 ? cut / volume_b : 0.0);
      if (ncut < best) {
        best = ncut;
        best_prefix = prefix;
      }
    }
    return {best, best_prefix};
  }

  const Eigen::MatrixXd& affinity_;
  const NormalizedCutOptions& options_;
  NormalizedCutSummary& summary_;
};

void CheckInputs(const Eigen::MatrixXd& affinity, const NormalizedCutOptions& options) {
  if (affinity.rows() != affinity.cols())
    throw core::Error::BadInput(
        core::StrCat(kWhere, ": affinity"),
        core::StrCat("must be square, got ", affinity.rows(), " x ", affinity.cols()));
  const Eigen::Index n = affinity.rows();
  if (options.clusters < 1)
    throw core::Error::BadInput(core::StrCat(kWhere, ": clusters"), "must be at least 1");
  if (n < options.clusters)
    throw core::Error::BadInput(
        core::StrCat(kWhere, ": affinity"),
        core::StrCat("has ", n, " nodes, fewer than the ", options.clusters, " clusters"));
  if (options.candidate_splits < 1)
    throw core::Error::BadInput(core::StrCat(kWhere, ": candidate_splits"), "must be at least 1");
  if (!(options.eigen_tolerance > 0.0) || options.eigen_max_iterations < 1)
    throw core::Error::BadInput(core::StrCat(kWhere, ": eigen_tolerance, eigen_max_iterations"),
                                "must be positive");
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i <= j; ++i) {
      const double a = affinity(i, j);
      const double b = affinity(j, i);
      if (!std::isfinite(a) || !std::isfinite(b) || a < 0.0 || b < 0.0)
        throw core::Error::BadInput(core::StrCat(kWhere, ": affinity(", i, ", ", j, ")"),
                                    "must be finite and non-negative");
      if (std::abs(a - b) > 1e-12 * std::max({1.0, a, b}))
        throw core::Error::BadInput(core::StrCat(kWhere, ": affinity(", i, ", ", j, ")"),
                                    "must equal affinity(j, i): the matrix is not symmetric");
    }
  }
}

}  // namespace

NormalizedCutSummary NormalizedCut(const Eigen::MatrixXd& affinity,
                                   const NormalizedCutOptions& options) {
  CheckInputs(affinity, options);
  NormalizedCutSummary summary;
  Partitioner partitioner(affinity, options, summary);
  std::vector<Cluster> clusters(1);
  clusters[0].nodes.resize(static_cast<size_t>(affinity.rows()));
  std::iota(clusters[0].nodes.begin(), clusters[0].nodes.end(), 0);

  while (static_cast<int>(clusters.size()) < options.clusters) {
    // The cluster whose best cut has the smallest Ncut; ties to the cluster with the smaller
    // first node. Clusters of one node cannot be cut; n >= K guarantees a cuttable one.
    size_t chosen = clusters.size();
    for (size_t c = 0; c < clusters.size(); ++c) {
      Cluster& cluster = clusters[c];
      if (cluster.nodes.size() < 2) continue;
      if (!cluster.cut) cluster.cut = partitioner.BestCut(cluster.nodes);
      if (chosen == clusters.size() || cluster.cut->ncut < clusters[chosen].cut->ncut ||
          (cluster.cut->ncut == clusters[chosen].cut->ncut &&
           cluster.nodes.front() < clusters[chosen].nodes.front()))
        chosen = c;
    }
    POSEBENCH_CHECK(chosen < clusters.size());
    TwoWayCut cut = std::move(*clusters[chosen].cut);
    summary.cut_values.push_back(cut.ncut);
    if (cut.fallback) ++summary.fallback_splits;
    clusters[chosen] = Cluster{std::move(cut.first), std::nullopt};
    clusters.push_back(Cluster{std::move(cut.second), std::nullopt});
  }

  std::sort(clusters.begin(), clusters.end(),
            [](const Cluster& a, const Cluster& b) { return a.nodes.front() < b.nodes.front(); });
  summary.clusters = static_cast<int>(clusters.size());
  summary.labels.assign(static_cast<size_t>(affinity.rows()), 0);
  for (size_t c = 0; c < clusters.size(); ++c) {
    summary.cluster_sizes.push_back(static_cast<int>(clusters[c].nodes.size()));
    for (const int node : clusters[c].nodes)
      summary.labels[static_cast<size_t>(node)] = static_cast<int>(c);
  }
  return summary;
}

}  // namespace posebench::fitting
