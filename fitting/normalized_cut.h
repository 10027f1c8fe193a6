// Normalized Cut graph partitioning (Shi & Malik, "Normalized cuts and image segmentation") into a
// requested number of clusters by recursive two-way cuts. Used to divide the training skeletons
// before the per-cluster pose prior of "Regularity Guaranteed Human Pose Correction" is learned
// (vmf_prior.h), but it takes any symmetric non-negative affinity matrix.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace posebench::fitting {

struct NormalizedCutOptions {
  // The number of clusters K; 1 <= K <= number of nodes.
  int clusters = 16;
  // Each two-way cut thresholds the relaxed indicator y at this many evenly spaced values
  // strictly between min y and max y and keeps the one with the smallest Ncut (Shi & Malik §3.1).
  int candidate_splits = 64;
  // Subgraphs with fewer nodes are solved with Eigen's dense SelfAdjointEigenSolver; larger ones
  // with Spectra's Lanczos solver (the two largest eigenvalues of D^-1/2 W D^-1/2).
  int dense_solver_below = 20;
  // Spectra's convergence tolerance and iteration limit; a subgraph on which Spectra does not
  // converge is solved densely instead.
  double eigen_tolerance = 1e-10;
  int eigen_max_iterations = 1000;
};

struct NormalizedCutSummary {
  // Cluster of each node, 0..clusters-1, numbered in the order of each cluster's smallest node.
  std::vector<int> labels;
  int clusters = 0;
  // Nodes per cluster, indexed by label.
  std::vector<int> cluster_sizes;
  // The Ncut value (Shi & Malik Eq. 2, in [0, 2]) of each two-way cut, in the order performed.
  std::vector<double> cut_values;
  // Two-way cuts whose eigenvector did not separate the subgraph (all thresholds left a side
  // empty), which were halved in node order instead.
  int fallback_splits = 0;
  // Eigenproblems solved by Spectra and by the dense solver.
  int spectra_solves = 0;
  int dense_solves = 0;
};

// Partitions the graph of `affinity` (n x n, symmetric, non-negative, finite; the diagonal counts
// towards the degrees) into options.clusters clusters. Starting from one cluster of all nodes, it
// repeatedly performs the two-way cut with the smallest Ncut value among the current clusters'
// best cuts, until there are K clusters. A two-way cut of subgraph A solves the relaxed problem
// (D - W) y = λ D y for the eigenvector of the second-smallest λ, computed as D^-1/2 z with z the
// eigenvector of the second-largest eigenvalue of D^-1/2 W D^-1/2. Deterministic: no random
// numbers beyond Spectra's fixed-seed start vector; ties go to the smaller node index. Bad-input
// Error for a non-square, asymmetric, negative or non-finite matrix, or fewer nodes than clusters.
NormalizedCutSummary NormalizedCut(const Eigen::MatrixXd& affinity,
                                   const NormalizedCutOptions& options = {});

}  // namespace posebench::fitting
