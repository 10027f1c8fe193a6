// Micro-benchmarks of the skeleton pose priors: the vMF prior's energy (called per candidate move
// by a coordinate descent), its learning (Normalized Cut of N skeletons into K clusters) at the
// paper's training-set size, and the Gaussian pairwise baseline's energy.
#include <benchmark/benchmark.h>

#include "core/rng.h"
#include "fitting/gaussian_pairwise_prior.h"
#include "fitting/internal/test_skeletons.h"
#include "fitting/vmf_prior.h"

namespace posebench::fitting {
namespace {

std::vector<JointPositions> Skeletons(int n) {
  return internal::RandomTestSkeletons(n, 1, 0.6, 3);
}

VmfPriorOptions Clusters(int k) {
  VmfPriorOptions options;
  options.clusters = k;
  return options;
}

// Per iteration one Energy (19 bone directions, then K 57-value dot products); the counter
// reports the time per bone-cluster term.
void BM_VmfEnergy(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const VmfPosePrior prior = VmfPosePrior::Learn(Skeletons(1000), Clusters(k));
  core::Rng rng(2);
  const JointPositions s = internal::RandomTestSkeleton(false, 0.6, 1.0, rng);
  for (auto _ : state) benchmark::DoNotOptimize(prior.Energy(s));
  state.counters["per_term"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * k * kNumBones,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_VmfEnergy)->Arg(16)->Arg(100);

void BM_VmfLearn(benchmark::State& state) {
  const std::vector<JointPositions> skeletons = Skeletons(static_cast<int>(state.range(0)));
  const int k = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(VmfPosePrior::Learn(skeletons, Clusters(k)));
}
BENCHMARK(BM_VmfLearn)
    ->Args({3720, 16})
    ->Args({3720, 100})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

void BM_GaussianPairwiseEnergy(benchmark::State& state) {
  const GaussianPairwisePrior prior = GaussianPairwisePrior::Learn(Skeletons(1000));
  core::Rng rng(3);
  const JointPositions s = internal::RandomTestSkeleton(false, 0.6, 1.0, rng);
  for (auto _ : state) benchmark::DoNotOptimize(prior.Energy(s));
}
BENCHMARK(BM_GaussianPairwiseEnergy);

}  // namespace
}  // namespace posebench::fitting
