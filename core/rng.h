// Deterministic random numbers. The stream for item k of stream s under seed S is a pure function
// of (S, s, k): Rng::ForItem(S, s, k). Key streams by what is being generated (frame, tree, node),
// never by thread, and results cannot depend on thread count or scheduling.
//
// The generator is PCG32 (O'Neill 2014, XSH-RR output on a 64-bit LCG); seeds are mixed with
// SplitMix64. Distributions are implemented here, not taken from <random>, whose distributions are
// implementation-defined and so differ between standard libraries.
#pragma once

#include <cstdint>
#include <iterator>
#include <limits>
#include <utility>

namespace posebench::core {

// SplitMix64 finaliser: a bijective 64-bit mix.
constexpr uint64_t Mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Combines two keys into one; order matters.
constexpr uint64_t HashCombine(uint64_t a, uint64_t b) {
  return Mix64(a ^ Mix64(b + 0x632BE59BD9B4E019ull));
}

// Every stream id of the project, so that modules drawing from the same seed never share a stream.
// Add new ones here; keep the values distinct and stable (changing one changes every dataset or
// model drawn from it).
enum class RngStream : uint64_t {
  kTest = 0,
  kSceneFrame = 1,
  kSensorNoise = 2,
  kPoseSampler = 3,
  kForestTree = 4,
  kForestNode = 5,
  kBootstrap = 6,
  kPixelSampler = 7,
  kTexture = 8,
  kEstimatorSimulator = 9,
  kProceduralPose = 10,      // bodymodels' procedural poses, per pose (item)
  kForestLeaf = 100,         // leaf models' own draws (reservoir sampling), per (tree, node)
  kForestCandidate = 101,    // split candidates' feature parameters, per (tree, node, candidate)
  kBenchForestDense = 110,   // bench forest: the dense synthetic classification set
  kBenchForestFigure = 111,  // bench forest: the depth figures
  kBenchForestPixel = 112,   // bench forest: the sampled pixels of each figure
  kOrientationKMeans = 120,  // stereo orientation clusters: the seed of each k-means restart
};

class Rng {
 public:
  using result_type = uint32_t;

  // The stream for `item` of `stream` under `seed`.
  static Rng ForItem(uint64_t seed, uint64_t stream, uint64_t item);
  static Rng ForItem(uint64_t seed, RngStream stream, uint64_t item) {
    return ForItem(seed, static_cast<uint64_t>(stream), item);
  }

  explicit Rng(uint64_t seed, uint64_t sequence = 0);
  // Seeded exactly as O'Neill's pcg32_srandom_r(initstate, initseq), without mixing the seed; for
  // checking the generator against the reference implementation's published output.
  static Rng FromPcgReferenceSeed(uint64_t initstate, uint64_t initseq);

  uint32_t NextU32() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + increment_;
    const auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  uint64_t NextU64() { return (uint64_t{NextU32()} << 32) | NextU32(); }

  // UniformRandomBitGenerator, for code that needs one (prefer the methods below).
  static constexpr uint32_t min() { return 0; }
  static constexpr uint32_t max() { return std::numeric_limits<uint32_t>::max(); }
  uint32_t operator()() { return NextU32(); }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  // Uniform in [0, 1) with 24 random bits.
  float UniformFloat() { return static_cast<float>(NextU32() >> 8) * 0x1.0p-24f; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n), unbiased (Lemire 2019); n must be > 0.
  uint32_t UniformInt(uint32_t n);
  // Uniform integer in [lo, hi], both inclusive; lo <= hi.
  int64_t UniformInt(int64_t lo, int64_t hi);
  // True with probability p.
  bool Bernoulli(double p) { return Uniform() < p; }
  // Standard normal N(0, 1), Marsaglia's polar method.
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  // Fisher-Yates shuffle of [first, last).
  template <typename RandomIt>
  void Shuffle(RandomIt first, RandomIt last) {
    const auto n = static_cast<int64_t>(std::distance(first, last));
    for (int64_t i = n - 1; i > 0; --i) {
      const auto j = static_cast<int64_t>(UniformInt(static_cast<uint32_t>(i + 1)));
      using std::swap;
      swap(first[i], first[j]);
    }
  }

 private:
  uint64_t state_ = 0;
  uint64_t increment_ = 1;
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace posebench::core
