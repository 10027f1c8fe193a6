#include "core/thread_pool.h"

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"

namespace posebench::core {
namespace {

TEST(ThreadPool, VisitsEveryItemExactlyOnce) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    std::vector<std::atomic<int>> visits(1001);
    pool.ParallelForChunks(0, 1001, 10, [&](int64_t, int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) visits[static_cast<size_t>(i)].fetch_add(1);
    });
    for (const auto& v : visits) ASSERT_EQ(v.load(), 1) << threads << " threads";
  }
}

TEST(ThreadPool, ChunksDependOnlyOnRangeAndChunkSize) {
  for (int threads : {1, 3}) {
    ThreadPool pool(threads);
    std::vector<std::pair<int64_t, int64_t>> chunks(4);
    pool.ParallelForChunks(5, 19, 4, [&](int64_t chunk, int64_t b, int64_t e) {
      chunks[static_cast<size_t>(chunk)] = {b, e};
    });
    EXPECT_EQ(chunks,
              (std::vector<std::pair<int64_t, int64_t>>{{5, 9}, {9, 13}, {13, 17}, {17, 19}}));
  }
}

TEST(ThreadPool, RethrowsTheLowestFailingChunk) {
  ThreadPool pool(2);
  for (int trial = 0; trial < 20; ++trial) {
    try {
      pool.ParallelForChunks(0, 100, 1, [](int64_t chunk, int64_t, int64_t) {
        if (chunk == 37 || chunk == 60) throw std::runtime_error(std::to_string(chunk));
      });
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "37");
    }
  }
  // The pool is still usable after a failure.
  std::atomic<int> count{0};
  pool.ParallelForChunks(0, 10, 1, [&](int64_t, int64_t, int64_t) { ++count; });
  EXPECT_EQ(count.load(), 10);
}

TEST(ThreadPool, NestedCallsRunInline) {
  ThreadPool pool(2);
  std::vector<std::atomic<int>> visits(100);
  pool.ParallelForChunks(0, 10, 1, [&](int64_t, int64_t b, int64_t) {
    pool.ParallelForChunks(0, 10, 3, [&](int64_t, int64_t ib, int64_t ie) {
      for (int64_t i = ib; i < ie; ++i) visits[static_cast<size_t>(b * 10 + i)].fetch_add(1);
    });
  });
  for (const auto& v : visits) ASSERT_EQ(v.load(), 1);
}

TEST(ThreadPool, ThreadIndicesStayInRange) {
  ThreadPool pool(3);
  std::atomic<bool> out_of_range{false};
  pool.ParallelForChunks(0, 1000, 1, [&](int64_t, int64_t, int64_t) {
    const int index = ThreadPool::CurrentThreadIndex();
    if (index < 0 || index >= 3) out_of_range = true;
  });
  EXPECT_FALSE(out_of_range.load());
}

TEST(ParallelReduce, FloatingPointSumIsIdenticalForAnyThreadCount) {
  auto sum_with = [](int threads) {
    SetDefaultThreadCount(threads);
    return ParallelReduce(
        0, 100000, 1000, 0.0,
        [](int64_t b, int64_t e) {
          double s = 0.0;
          for (int64_t i = b; i < e; ++i)
            s += Rng::ForItem(9, RngStream::kTest, static_cast<uint64_t>(i)).Normal();
          return s;
        },
        [](double a, double b) { return a + b; });
  };
  const double one = sum_with(1);
  EXPECT_EQ(one, sum_with(2));
  EXPECT_EQ(one, sum_with(4));
  EXPECT_TRUE(std::isfinite(one));
}

}  // namespace
}  // namespace posebench::core

namespace posebench::core {
namespace {

TEST(DefaultThreadPool, ShutdownJoinsAndALaterParallelForStartsAFreshPool) {
  std::atomic<int64_t> sum = 0;
  ParallelFor(0, 100, 7, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) sum += i;
  });
  ShutdownDefaultThreadPool();
  ShutdownDefaultThreadPool();  // Twice is fine.
  ParallelFor(0, 100, 7, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) sum += i;
  });
  EXPECT_EQ(sum.load(), 2 * 4950);
  EXPECT_EQ(DefaultThreadPool().num_threads(), DefaultThreadCount());
}

}  // namespace
}  // namespace posebench::core
