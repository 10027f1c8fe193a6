#include "forest/msig.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/error.h"
#include "forest/internal/x_log_x.h"
#include "forest/internal/x_log_x_array.h"

namespace posebench::forest {

double MsigWeightedEntropy(const double* histogram, const MetricSpaceKernel& kernel,
                           std::vector<double>& g, std::vector<int32_t>& touched) {
  touched.clear();
  double n = 0.0;
  for (int j = 0; j < kernel.num_points; ++j) {
    const double pi = histogram[j];
    if (pi == 0.0) continue;
    n += pi;
    // Scatter pi_j K_i,j to every row i that has j among its neighbours (Eq. 12, transposed).
    for (int32_t m = kernel.col_begin[static_cast<size_t>(j)];
         m < kernel.col_begin[static_cast<size_t>(j) + 1]; ++m) {
      const auto i = static_cast<size_t>(kernel.col_row[static_cast<size_t>(m)]);
      if (g[i] == 0.0) touched.push_back(static_cast<int32_t>(i));
      g[i] += pi * kernel.col_weight[static_cast<size_t>(m)];
    }
  }
  if (n <= 0.0) return 0.0;
  // N * H with g_i = raw_i / N: -sum raw_i ln(raw_i / N) = -sum raw_i ln raw_i + mass ln N, the
  // form the sweep below uses too.
  double sum_xlogx = 0.0, mass = 0.0;
  for (int32_t i : touched) {
    double& raw = g[static_cast<size_t>(i)];
    sum_xlogx += internal::PortableXLogX(raw);
    mass += raw;
    raw = 0.0;
  }
  return -sum_xlogx + mass * internal::PortableLog(n);
}

namespace {

// One occupied cell of a candidate's per-threshold-bin histograms: `count` samples in threshold
// bin `bin` whose discretised target is U' point `point`.
struct MsigBinEntry {
  uint32_t bin;
  int32_t point;
  double count;
};

// Per-thread scratch of the MSIG sweep. g, xlogx_left and xlogx_right (per U' row: the raw
// smoothed mass of the samples swept so far, Eq. 12 times N, and the x ln x of each side's raw
// mass, Eq. 14) are all zeros between sweeps; stamp[row] is the last (sweep, bin) that reached the
// row, from a counter that only grows, so it needs no reset.
struct MsigScratch {
  std::vector<double> g, xlogx_left, xlogx_right;
  std::vector<uint64_t> stamp;
  uint64_t next_stamp = 0;
  std::vector<int32_t> rows;            // Per (bin, row reached by the bin), bins in sweep order.
  std::vector<double> after, before;    // g of that row after / before the bin, then x ln x.
  std::vector<size_t> bin_end;          // Per bin: end of its rows.
  std::vector<double> bin_n, bin_mass;  // Per bin: its samples and smoothed mass.
  std::vector<size_t> begin;            // Per threshold bin: its first cell.
  std::vector<MsigBinEntry> cells;      // By bin, then first occurrence in the bin.
  std::vector<int32_t> sorted_points;   // The samples' U' points, by bin.
  std::vector<int32_t> point_count;     // Per U' point; zeros between sweeps.
  std::vector<int32_t> point_left;      // Per U' point; zeros between sweeps (MsigPointBound).
  std::vector<double> split, point_penalty;  // Per threshold (MsigSplitTerms, MsigPointBound).
  std::vector<double> point_best;  // Per threshold k: max over k2 >= k of split - point_penalty.
  double n_total = 0.0;
  std::vector<int32_t> bin_points;  // The distinct points of one bin.
  // The node of the last bounded call (its objective and samples) and its raw smoothed mass T
  // per U' row with 1 / T (zeros outside node_rows), which every candidate of the node shares;
  // left_mass is MsigGainBound's L per row, zeros between calls.
  uint64_t node_objective = 0;
  std::vector<uint32_t> node_samples;
  std::vector<double> node_total, node_inverse, left_mass;
  std::vector<int32_t> node_rows;

  void Reserve(size_t v) {
    if (g.size() < v) {
      g.resize(v, 0.0);
      xlogx_left.resize(v, 0.0);
      xlogx_right.resize(v, 0.0);
      stamp.resize(v, 0);
      point_count.resize(v, 0);
      point_left.resize(v, 0);
      node_total.resize(v, 0.0);
      node_inverse.resize(v, 0.0);
      left_mass.resize(v, 0.0);
    }
  }
};

// S += sum over bin q's rows of (x ln x new - old), in two interleaved partial sums (a fixed
// order, so the result does not depend on the machine); `xlogx` keeps each row's current value.
inline double AddBinDelta(const int32_t* rows, const double* fresh, size_t from, size_t end,
                          double* xlogx) {
  double d0 = 0.0, d1 = 0.0;
  size_t r = from;
  for (; r + 1 < end; r += 2) {
    const int32_t a = rows[r], b = rows[r + 1];
    d0 += fresh[r] - xlogx[a];
    xlogx[a] = fresh[r];
    d1 += fresh[r + 1] - xlogx[b];
    xlogx[b] = fresh[r + 1];
  }
  if (r < end) {
    const int32_t a = rows[r];
    d0 += fresh[r] - xlogx[a];
    xlogx[a] = fresh[r];
  }
  return d0 + d1;
}

// Upper bounds on a candidate's gains, so that a candidate which cannot beat the best gain found
// so far skips the exact sweep: the point bound needs the cells alone, the row bound one pass
// over their kernel columns with the node's T, shared by the node's candidates. With the node's raw
// mass T = L + R per U' row (left and right sides), Eq. 14 gives
//   N * gain = m_L ln(N / N_L) + m_R ln(N / N_R) - sum_r T_r H_b(L_r / T_r),
// m the smoothed masses and H_b the binary entropy in nats. The sum (the mixing penalty) has two
// lower bounds that need no logarithm per row: H_b is concave and L_r / T_r is a weighted mean of
// the points' left fractions, so the penalty is at least sum_j c_j pi_j H_b(pi^L_j / pi_j) over
// the U' points j (c_j the kernel column's sum; smoothing only mixes more); and H_b(p) >=
// 4 ln 2 p (1 - p) makes it at least 4 ln 2 sum_r L_r R_r / T_r. A bound is only ever compared
// with a margin far above the rounding of either side, so pruning changes no choice.

// s.split[k] = m_L ln(N / N_L) + m_R ln(N / N_R) for threshold k < T (bins 0..k on the left),
// -inf where a side is empty; ln of the integer counts from the x ln x table.
void MsigSplitTerms(MsigScratch& s, size_t num_bins) {
  const double* table = internal::XLogXTable();
  auto ln_count = [table](double n) {
    const auto c = static_cast<int64_t>(n);
    return internal::XLogXOfCount(c, table) / n;
  };
  double n_total = 0.0, mass_total = 0.0;
  for (size_t b = 0; b < num_bins; ++b) {
    n_total += s.bin_n[b];
    mass_total += s.bin_mass[b];
  }
  s.n_total = n_total;
  s.split.resize(num_bins);
  const double log_n = n_total > 0.0 ? ln_count(n_total) : 0.0;
  double n_left = 0.0, mass_left = 0.0;
  for (size_t b = 0; b + 1 < num_bins; ++b) {
    n_left += s.bin_n[b];
    mass_left += s.bin_mass[b];
    const double n_right = n_total - n_left;
    s.split[b] = n_left <= 0.0 || n_right <= 0.0
                     ? -std::numeric_limits<double>::infinity()
                     : mass_left * (log_n - ln_count(n_left)) +
                           (mass_total - mass_left) * (log_n - ln_count(n_right));
  }
}

// The per-point bound: s.point_penalty[k] = sum_j c_j (f(pi_j) - f(pi^L_j) - f(pi_j - pi^L_j)),
// f = x ln x of the integer counts, after bins 0..k; returns the best gain per sample it allows.
// O(cells), from the cells alone.
double MsigPointBound(const MetricSpaceKernel& k, const MsigBinEntry* cells, size_t num_bins,
                      MsigScratch& s) {
  const double* table = internal::XLogXTable();
  int32_t* total = s.point_count.data();  // Zeros between sweeps.
  int32_t* left = s.point_left.data();
  const size_t num_cells = s.begin[num_bins];
  for (size_t c = 0; c < num_cells; ++c)
    total[cells[c].point] += static_cast<int32_t>(cells[c].count);
  s.point_penalty.resize(num_bins);
  double penalty = 0.0, best = -std::numeric_limits<double>::infinity();
  size_t c = 0;
  for (size_t b = 0; b + 1 < num_bins; ++b) {
    for (; c < s.begin[b + 1]; ++c) {
      const int32_t j = cells[c].point;
      const int64_t all = total[j], l0 = left[j], l1 = l0 + static_cast<int64_t>(cells[c].count);
      penalty += k.col_sum[static_cast<size_t>(j)] *
                 ((internal::XLogXOfCount(l0, table) + internal::XLogXOfCount(all - l0, table)) -
                  (internal::XLogXOfCount(l1, table) + internal::XLogXOfCount(all - l1, table)));
      left[j] = static_cast<int32_t>(l1);
    }
    s.point_penalty[b] = penalty;
    best = std::max(best, s.split[b] - penalty);
  }
  for (size_t q = 0; q < num_cells; ++q) {
    total[cells[q].point] = 0;
    left[cells[q].point] = 0;
  }
  return best / s.n_total;
}

// Makes s.node_total the raw smoothed mass T of the node whose samples these are (Eq. 12 times
// N), unless it is that already: the node's candidates come one after another on a thread.
void CacheNodeTotal(const MetricSpaceKernel& k, uint64_t objective,
                    std::span<const uint32_t> samples, const MsigBinEntry* cells, size_t num_cells,
                    MsigScratch& s) {
  if (s.node_objective == objective && s.node_samples.size() == samples.size() &&
      std::equal(samples.begin(), samples.end(), s.node_samples.begin()))
    return;
  double* total = s.node_total.data();
  double* inverse = s.node_inverse.data();
  for (int32_t r : s.node_rows) total[r] = inverse[r] = 0.0;
  s.node_rows.clear();
  s.node_objective = objective;
  s.node_samples.assign(samples.begin(), samples.end());
  for (size_t c = 0; c < num_cells; ++c) {
    const auto j = static_cast<size_t>(cells[c].point);
    for (auto m = static_cast<size_t>(k.col_begin[j]); m < static_cast<size_t>(k.col_begin[j + 1]);
         ++m) {
      const int32_t row = k.col_row[m];
      if (total[row] == 0.0) s.node_rows.push_back(row);
      total[row] += cells[c].count * k.col_weight[m];
    }
  }
  for (int32_t r : s.node_rows) inverse[r] = total[r] > 0.0 ? 1.0 / total[r] : 0.0;
}

// Whether both penalty bounds keep every threshold's gain per sample below `floor`. The cross
// sum sum_r L_r R_r / T_r after each bin comes from the node's T (CacheNodeTotal) in one pass
// over the cells: adding d to L_r changes L_r (T_r - L_r) / T_r by d (T_r - 2 L_r - d) / T_r. The
// pass stops at the first threshold whose bound reaches the floor, or where no later threshold
// can reach it even with the point bound alone (s.point_best, from the last threshold down).
bool MsigGainBoundBelow(const MetricSpaceKernel& k, const MsigBinEntry* cells, size_t num_bins,
                        double floor, MsigScratch& s) {
  constexpr double kFourLn2 = 4.0 * 0.6931471805599453094;
  const double* total = s.node_total.data();
  const double* inverse = s.node_inverse.data();
  double* left = s.left_mass.data();
  s.point_best.resize(num_bins);
  double later = -std::numeric_limits<double>::infinity();
  for (size_t b = num_bins - 1; b-- > 0;)
    s.point_best[b] = later = std::max(later, s.split[b] - s.point_penalty[b]);
  double cross = 0.0;
  bool below = true;
  size_t c = 0;
  for (size_t b = 0; b + 1 < num_bins; ++b) {
    if (s.point_best[b] / s.n_total < floor) break;
    double p0 = 0.0, p1 = 0.0;  // Two chains, so the adds overlap.
    for (; c < s.begin[b + 1]; ++c) {
      const auto j = static_cast<size_t>(cells[c].point);
      const double count = cells[c].count;
      const auto m1 = static_cast<size_t>(k.col_begin[j + 1]);
      auto m = static_cast<size_t>(k.col_begin[j]);
      // One row after the other: a column may list a row twice.
      for (; m + 1 < m1; m += 2) {
        const int32_t r0 = k.col_row[m];
        const double d0 = count * k.col_weight[m], l0 = left[r0];
        p0 += d0 * (total[r0] - 2.0 * l0 - d0) * inverse[r0];
        left[r0] = l0 + d0;
        const int32_t r1 = k.col_row[m + 1];
        const double d1 = count * k.col_weight[m + 1], l1 = left[r1];
        p1 += d1 * (total[r1] - 2.0 * l1 - d1) * inverse[r1];
        left[r1] = l1 + d1;
      }
      if (m < m1) {
        const int32_t r0 = k.col_row[m];
        const double d0 = count * k.col_weight[m], l0 = left[r0];
        p0 += d0 * (total[r0] - 2.0 * l0 - d0) * inverse[r0];
        left[r0] = l0 + d0;
      }
    }
    cross += p0 + p1;
    if ((s.split[b] - std::max(s.point_penalty[b], kFourLn2 * cross)) / s.n_total >= floor) {
      below = false;
      break;
    }
  }
  for (int32_t r : s.node_rows) left[r] = 0.0;  // Every row the node's cells reach.
  return below;
}

// One pass over the threshold bins 0..T adds each bin's cells to g (Eq. 12 transposed: a cell
// reaches only its kernel column's rows) and records, per bin, the rows it reached with their g
// before and after it. The left side after bin k is then g after k; the right side is what the
// later bins add, T_r - g_r before bin k + 1, with T = g after the last bin. So one scatter serves
// both sides (T_r >= g_r in IEEE arithmetic, since only non-negative terms are added, and a row
// no later bin reaches gives exactly 0). Each side's N * H (Eq. 14 with g = raw / N: -sum raw ln
// raw + mass ln N) is built up from empty, the left from bin 0 on and the right from bin T down,
// so neither subtracts entropy sums (no cancellation); each bin costs the rows its cells reach.
// The x ln x go through contiguous arrays (PortableXLogXInPlace, on the CPU's widest vectors:
// PortableXLogX is branch-free IEEE arithmetic, so every lane computes what the scalar code would).
void SweepBothSides(const MetricSpaceKernel& k, bool distinct_columns, const MsigBinEntry* cells,
                    size_t num_bins, std::span<double> left, std::span<double> right,
                    MsigScratch& s) {
  double* g = s.g.data();
  uint64_t* stamp = s.stamp.data();
  int32_t* rows = s.rows.data();  // Sized by the caller for every cell's column.
  double* after = s.after.data();
  double* before = s.before.data();
  s.bin_end.resize(num_bins);
  size_t total = 0;
  for (size_t b = 0; b < num_bins; ++b) {
    const size_t from = total;
    if (distinct_columns && s.begin[b + 1] == s.begin[b] + 1) {
      // A bin of one cell reaches each row of its column once: the same rows, g before and g
      // after as the general loop below, without its first-reach test.
      const auto j = static_cast<size_t>(cells[s.begin[b]].point);
      const double count = cells[s.begin[b]].count;
      const auto m0 = static_cast<size_t>(k.col_begin[j]);
      const auto m1 = static_cast<size_t>(k.col_begin[j + 1]);
      for (size_t m = m0; m < m1; ++m, ++total) {
        const int32_t row = k.col_row[m];
        rows[total] = row;
        const double old = g[row];
        before[total] = old;
        const double fresh = old + count * k.col_weight[m];
        g[row] = fresh;
        after[total] = fresh;
      }
      s.bin_end[b] = total;
      continue;
    }
    const uint64_t tag = ++s.next_stamp;
    for (size_t c = s.begin[b]; c < s.begin[b + 1]; ++c) {
      const auto j = static_cast<size_t>(cells[c].point);
      const double count = cells[c].count;
      const auto m1 = static_cast<size_t>(k.col_begin[j + 1]);
      for (auto m = static_cast<size_t>(k.col_begin[j]); m < m1; ++m) {
        const int32_t row = k.col_row[m];
        rows[total] = row;  // Kept only the first time this bin reaches the row.
        before[total] = g[row];
        total += stamp[row] != tag;
        stamp[row] = tag;
        g[row] += count * k.col_weight[m];
      }
    }
    s.bin_end[b] = total;
    // The rows' g after this bin (later bins change g, not this copy).
    for (size_t r = from; r < total; ++r) after[r] = g[rows[r]];
  }
  const size_t t = num_bins - 1;
  // g is now T, the whole node. The right side before bin b reaches a row: T_r - g_r before b.
  for (size_t r = 0; r < total; ++r) before[r] = g[rows[r]] - before[r];
  internal::PortableXLogXInPlace(after, total);
  internal::PortableXLogXInPlace(before, total);
  // Left after bins 0..q, q < T.
  double sum = 0.0, n = 0.0, mass = 0.0;
  for (size_t q = 0; q < t; ++q) {
    sum +=
        AddBinDelta(rows, after, q == 0 ? 0 : s.bin_end[q - 1], s.bin_end[q], s.xlogx_left.data());
    n += s.bin_n[q];
    mass += s.bin_mass[q];
    left[q] = n > 0.0 ? -sum + mass * internal::PortableLog(n) : 0.0;
  }
  // Right: taking back bin q (q = T, ..., 1) leaves bins q..T, right of threshold q - 1; bin 0
  // last gives the whole node, right[T].
  sum = 0.0, n = 0.0, mass = 0.0;
  for (size_t q = t + 1; q-- > 0;) {
    sum += AddBinDelta(rows, before, q == 0 ? 0 : s.bin_end[q - 1], s.bin_end[q],
                       s.xlogx_right.data());
    n += s.bin_n[q];
    mass += s.bin_mass[q];
    right[q == 0 ? t : q - 1] = n > 0.0 ? -sum + mass * internal::PortableLog(n) : 0.0;
  }
  double* xl = s.xlogx_left.data();
  double* xr = s.xlogx_right.data();
  for (size_t i = 0; i < total; ++i) {
    g[rows[i]] = 0.0;
    xl[rows[i]] = 0.0;
    xr[rows[i]] = 0.0;
  }
}

// A number no other objective of this process has: what the per-thread node cache is keyed on
// (another objective's targets or kernel may live at the same addresses later).
uint64_t NextObjectiveId() {
  static std::atomic<uint64_t> next{0};
  return ++next;
}

}  // namespace

MsigObjective::MsigObjective(std::span<const int32_t> bins, const MetricSpaceKernel& kernel)
    : bins_(bins), kernel_(&kernel), id_(NextObjectiveId()) {
  for (int32_t b : bins)
    if (b < 0 || b >= kernel.num_points)
      throw core::Error::BadInput("forest.msig_bins", "bin outside the discretisation");
  // Whether no kernel column lists a row twice (FromRows allows repeated neighbours).
  std::vector<int32_t> last(static_cast<size_t>(kernel.num_points), -1);
  for (int32_t j = 0; j < kernel.num_points && distinct_columns_; ++j) {
    for (int32_t m = kernel.col_begin[static_cast<size_t>(j)];
         m < kernel.col_begin[static_cast<size_t>(j) + 1]; ++m) {
      int32_t& seen = last[static_cast<size_t>(kernel.col_row[static_cast<size_t>(m)])];
      if (seen == j) distinct_columns_ = false;
      seen = j;
    }
  }
}

bool MsigObjective::SweepSamples(std::span<const uint32_t> samples,
                                 std::span<const uint32_t> sample_bins, size_t num_bins,
                                 std::span<double> left, std::span<double> right,
                                 double prune_below) const {
  thread_local MsigScratch s;
  s.Reserve(static_cast<size_t>(kernel_->num_points));
  // The samples' U' points grouped by threshold bin (counting sort, stable), then each bin's
  // distinct points with their counts: the occupied cells, O(n) with no sort and no V-sized pass.
  // The samples are taken as four consecutive quarters side by side, each with its own counts and
  // fill positions (quarter q's samples of a bin go after those of quarters < q, so the order is
  // the same as one pass): neighbouring samples often fall in one bin, and four independent
  // counters keep their increments from chaining through one memory location.
  const size_t n = samples.size();
  const size_t quarter = n / 4;
  s.begin.assign(num_bins + 1, 0);
  thread_local std::vector<size_t> fill;
  fill.assign(4 * num_bins, 0);
  size_t* f = fill.data();
  for (size_t i = 0; i < quarter; ++i) {
    ++f[sample_bins[i]];
    ++f[num_bins + sample_bins[quarter + i]];
    ++f[2 * num_bins + sample_bins[2 * quarter + i]];
    ++f[3 * num_bins + sample_bins[3 * quarter + i]];
  }
  for (size_t i = 4 * quarter; i < n; ++i) ++f[3 * num_bins + sample_bins[i]];
  // Counts to fill positions: bin by bin, quarter by quarter.
  size_t at = 0;
  for (size_t bin = 0; bin < num_bins; ++bin) {
    s.begin[bin] = at;
    for (size_t q = 0; q < 4; ++q) {
      const size_t count = f[q * num_bins + bin];
      f[q * num_bins + bin] = at;
      at += count;
    }
  }
  s.begin[num_bins] = at;
  s.sorted_points.resize(n);
  s.bin_points.resize(static_cast<size_t>(kernel_->num_points));
  int32_t* sorted = s.sorted_points.data();
  for (size_t i = 0; i < quarter; ++i) {
    sorted[f[sample_bins[i]]++] = bins_[samples[i]];
    sorted[f[num_bins + sample_bins[quarter + i]]++] = bins_[samples[quarter + i]];
    sorted[f[2 * num_bins + sample_bins[2 * quarter + i]]++] = bins_[samples[2 * quarter + i]];
    sorted[f[3 * num_bins + sample_bins[3 * quarter + i]]++] = bins_[samples[3 * quarter + i]];
  }
  for (size_t i = 4 * quarter; i < n; ++i)
    sorted[f[3 * num_bins + sample_bins[i]]++] = bins_[samples[i]];
  s.cells.clear();
  s.bin_n.resize(num_bins);
  s.bin_mass.resize(num_bins);
  int32_t* point_count = s.point_count.data();
  size_t reach = 0;  // Every cell's kernel column: what one side can reach at most.
  for (size_t b = 0; b < num_bins; ++b) {
    const size_t first_cell = s.cells.size();
    // Each point's count in the bin, in order of first occurrence. Neighbouring samples often
    // share a point, so runs are counted in a register before they touch point_count.
    size_t distinct = 0;
    int32_t last = -1, run = 0;
    for (size_t i = s.begin[b]; i < s.begin[b + 1]; ++i) {
      const int32_t p = s.sorted_points[i];
      if (p == last) {
        ++run;
        continue;
      }
      if (run > 0) {
        if (point_count[last] == 0) s.bin_points[distinct++] = last;
        point_count[last] += run;
      }
      last = p;
      run = 1;
    }
    if (run > 0) {
      if (point_count[last] == 0) s.bin_points[distinct++] = last;
      point_count[last] += run;
    }
    double bin_n = 0.0, bin_mass = 0.0;  // The bin's samples and smoothed mass.
    for (size_t q = 0; q < distinct; ++q) {
      const int32_t p = s.bin_points[q];
      const auto count = static_cast<double>(point_count[p]);
      s.cells.push_back({static_cast<uint32_t>(b), p, count});
      bin_n += count;
      bin_mass += count * kernel_->col_sum[static_cast<size_t>(p)];
      point_count[p] = 0;
      reach += static_cast<size_t>(kernel_->col_begin[static_cast<size_t>(p) + 1] -
                                   kernel_->col_begin[static_cast<size_t>(p)]);
    }
    s.bin_n[b] = bin_n;
    s.bin_mass[b] = bin_mass;
    s.begin[b] = first_cell;  // From here on: the first cell of bin b.
  }
  s.begin[num_bins] = s.cells.size();
  if (s.rows.size() < reach) {
    s.rows.resize(reach);
    s.after.resize(reach);
    s.before.resize(reach);
  }
  double floor = -std::numeric_limits<double>::infinity();
  if (prune_below > floor) {
    floor = prune_below - 1e-9 * (1.0 + std::abs(prune_below));
    MsigSplitTerms(s, num_bins);
    if (MsigPointBound(*kernel_, s.cells.data(), num_bins, s) < floor) return false;
    CacheNodeTotal(*kernel_, id_, samples, s.cells.data(), s.cells.size(), s);
    if (MsigGainBoundBelow(*kernel_, s.cells.data(), num_bins, floor, s)) return false;
  }
  SweepBothSides(*kernel_, distinct_columns_, s.cells.data(), num_bins, left, right, s);
  return true;
}

double MsigObjective::WeightedImpurity(const double* stats, int /*mode*/) const {
  thread_local std::vector<double> g;
  thread_local std::vector<int32_t> touched;
  if (g.size() < static_cast<size_t>(kernel_->num_points))
    g.assign(static_cast<size_t>(kernel_->num_points), 0.0);
  return MsigWeightedEntropy(stats, *kernel_, g, touched);
}

}  // namespace posebench::forest
