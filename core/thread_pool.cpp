#include "core/thread_pool.h"

#include <atomic>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/error.h"

namespace posebench::core {
namespace {

thread_local bool t_inside_pool = false;
thread_local int t_thread_index = 0;

// Marks the current thread as running pool work for the lifetime of the guard.
class InsidePoolGuard {
 public:
  explicit InsidePoolGuard(int index)
      : previous_inside_(t_inside_pool), previous_index_(t_thread_index) {
    t_inside_pool = true;
    t_thread_index = index;
  }
  ~InsidePoolGuard() {
    t_inside_pool = previous_inside_;
    t_thread_index = previous_index_;
  }
  InsidePoolGuard(const InsidePoolGuard&) = delete;
  InsidePoolGuard& operator=(const InsidePoolGuard&) = delete;

 private:
  bool previous_inside_;
  int previous_index_;
};

}  // namespace

struct ThreadPool::Job {
  int64_t begin = 0;
  int64_t end = 0;
  int64_t chunk_size = 1;
  int64_t num_chunks = 0;
  const ChunkFunction* fn = nullptr;
  std::atomic<int64_t> next_chunk{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  int64_t error_chunk = -1;
  std::exception_ptr error;
};

ThreadPool::ThreadPool(int num_threads) {
  if (num_threads <= 0)
    num_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  workers_.reserve(static_cast<size_t>(num_threads - 1));
  for (int i = 1; i < num_threads; ++i) workers_.emplace_back([this, i] { WorkerLoop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (auto& worker : workers_) worker.join();
}

int ThreadPool::CurrentThreadIndex() {
  return t_thread_index;
}

void ThreadPool::RunChunks(Job& job) {
  while (true) {
    const int64_t chunk = job.next_chunk.fetch_add(1, std::memory_order_relaxed);
    if (chunk >= job.num_chunks) return;
    // Chunks are claimed in increasing order, so every chunk below a failed one has started.
    if (job.failed.load(std::memory_order_relaxed)) return;
    const int64_t b = job.begin + chunk * job.chunk_size;
    const int64_t e = std::min(job.end, b + job.chunk_size);
    try {
      (*job.fn)(chunk, b, e);
    } catch (...) {
      std::lock_guard lock(job.error_mutex);
      if (job.error_chunk < 0 || chunk < job.error_chunk) {
        job.error_chunk = chunk;
        job.error = std::current_exception();
      }
      job.failed.store(true, std::memory_order_relaxed);
    }
  }
}

void ThreadPool::WorkerLoop(int worker_index) {
  uint64_t seen_generation = 0;
  while (true) {
    Job* job = nullptr;
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [&] {
        return stopping_ || (job_ != nullptr && job_generation_ != seen_generation);
      });
      if (stopping_) return;
      seen_generation = job_generation_;
      job = job_;
      ++busy_workers_;
    }
    {
      InsidePoolGuard guard(worker_index);
      RunChunks(*job);
    }
    {
      std::lock_guard lock(mutex_);
      --busy_workers_;
    }
    work_done_.notify_all();
  }
}

void ThreadPool::ParallelForChunks(int64_t begin, int64_t end, int64_t chunk_size,
                                   const ChunkFunction& fn) {
  if (chunk_size <= 0) throw Error::Internal("ParallelForChunks: chunk_size must be positive");
  if (end <= begin) return;
  Job job;
  job.begin = begin;
  job.end = end;
  job.chunk_size = chunk_size;
  job.num_chunks = (end - begin + chunk_size - 1) / chunk_size;
  job.fn = &fn;

  if (t_inside_pool || workers_.empty() || job.num_chunks == 1) {
    // Nested or trivially small: run inline, in chunk order, with the same error semantics.
    InsidePoolGuard guard(t_inside_pool ? t_thread_index : 0);
    RunChunks(job);
  } else {
    std::lock_guard submit_lock(submit_mutex_);
    {
      std::lock_guard lock(mutex_);
      job_ = &job;
      ++job_generation_;
    }
    work_ready_.notify_all();
    {
      InsidePoolGuard guard(0);
      RunChunks(job);
    }
    std::unique_lock lock(mutex_);
    // Every chunk has been claimed; wait for the workers still running theirs.
    work_done_.wait(lock, [&] { return busy_workers_ == 0; });
    job_ = nullptr;
  }
  if (job.error) std::rethrow_exception(job.error);
}

namespace {

std::mutex g_default_pool_mutex;
std::unique_ptr<ThreadPool> g_default_pool;
int g_default_thread_count = 0;  // 0: not set explicitly.

int ThreadCountFromEnvironment() {
  if (const char* value = std::getenv("POSEBENCH_THREADS")) {
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (end != value && *end == '\0' && n > 0 && n <= 4096) return static_cast<int>(n);
    throw Error::BadInput("POSEBENCH_THREADS",
                          StrCat("expected a positive integer, got '", value, "'"));
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

int DefaultThreadCount() {
  std::lock_guard lock(g_default_pool_mutex);
  if (g_default_thread_count > 0) return g_default_thread_count;
  return ThreadCountFromEnvironment();
}

void SetDefaultThreadCount(int num_threads) {
  if (num_threads <= 0)
    throw Error::BadInput("--threads", StrCat("must be positive, got ", num_threads));
  std::lock_guard lock(g_default_pool_mutex);
  g_default_thread_count = num_threads;
  if (g_default_pool && g_default_pool->num_threads() != num_threads) g_default_pool.reset();
}

void ShutdownDefaultThreadPool() {
  std::unique_ptr<ThreadPool> pool;
  {
    std::lock_guard lock(g_default_pool_mutex);
    pool = std::move(g_default_pool);
  }
  pool.reset();  // Joins the workers outside the lock.
}

ThreadPool& DefaultThreadPool() {
  std::lock_guard lock(g_default_pool_mutex);
  if (!g_default_pool) {
    const int n =
        g_default_thread_count > 0 ? g_default_thread_count : ThreadCountFromEnvironment();
    g_default_pool = std::make_unique<ThreadPool>(n);
  }
  return *g_default_pool;
}

void ParallelFor(int64_t begin, int64_t end, int64_t chunk_size,
                 const std::function<void(int64_t, int64_t)>& fn) {
  DefaultThreadPool().ParallelForChunks(begin, end, chunk_size,
                                        [&fn](int64_t, int64_t b, int64_t e) { fn(b, e); });
}

}  // namespace posebench::core
