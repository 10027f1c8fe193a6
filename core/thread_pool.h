// A persistent thread pool with deterministic chunking. Work over [begin, end) is cut into chunks
// of a fixed size that depends only on the range and the chunk size, never on the thread count, so
// a computation that writes per-chunk results (or per-item results) is identical for any number of
// threads. Chunks are claimed dynamically, so which thread runs a chunk is unspecified: key RNG
// streams and scratch results by item or chunk index, not by thread.
//
// A ParallelFor issued from inside a running ParallelFor (nested) runs inline on the calling
// thread.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace posebench::core {

class ThreadPool {
 public:
  // fn(chunk_index, chunk_begin, chunk_end).
  using ChunkFunction = std::function<void(int64_t, int64_t, int64_t)>;

  // A pool running work on num_threads threads in total: the caller plus num_threads - 1 workers.
  // num_threads <= 0 means the machine's hardware concurrency.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls fn for every chunk [b, e) of [begin, end) of chunk_size items (the last may be shorter)
  // and returns when all are done. If any chunk throws, the exception of the lowest-numbered
  // failing chunk is rethrown here after all started chunks finished; later chunks are skipped.
  void ParallelForChunks(int64_t begin, int64_t end, int64_t chunk_size, const ChunkFunction& fn);

  // Index of the calling thread within the pool that is running it: 0 for the thread that called
  // ParallelForChunks, 1..num_threads-1 for workers. For per-thread scratch memory only.
  static int CurrentThreadIndex();

 private:
  struct Job;
  void WorkerLoop(int worker_index);
  static void RunChunks(Job& job);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable work_done_;
  std::mutex submit_mutex_;  // One job at a time.
  Job* job_ = nullptr;
  uint64_t job_generation_ = 0;
  int busy_workers_ = 0;
  bool stopping_ = false;
};

// The process-wide pool used by ParallelFor. Its size is DefaultThreadCount().
ThreadPool& DefaultThreadPool();
// Threads of the default pool: SetDefaultThreadCount if called, else $POSEBENCH_THREADS, else the
// hardware concurrency.
int DefaultThreadCount();
// Sets the default pool's size; recreates the pool if it already exists. Not thread-safe with
// respect to concurrently running ParallelFor calls.
void SetDefaultThreadCount(int num_threads);

// Joins and destroys the default pool (a later ParallelFor creates a new one). Call it at the end
// of main: libraries with per-thread state (OpenSSL's error queue, which every thread that hashes
// gets) free it when a thread exits, but only until their atexit cleanup has run, and that runs
// before the static pool's destructor would join the workers; LeakSanitizer then reports the
// workers' state as leaked.
void ShutdownDefaultThreadPool();

// fn(b, e) for every chunk of [begin, end) on the default pool.
void ParallelFor(int64_t begin, int64_t end, int64_t chunk_size,
                 const std::function<void(int64_t, int64_t)>& fn);

// Deterministic reduction: map(b, e) -> T per chunk, then the chunk results are folded with
// reduce(acc, value) in chunk order, starting from init. Same result for any thread count.
template <typename T, typename Map, typename Reduce>
T ParallelReduce(int64_t begin, int64_t end, int64_t chunk_size, T init, const Map& map,
                 const Reduce& reduce) {
  if (end <= begin) return init;
  const int64_t num_chunks = (end - begin + chunk_size - 1) / chunk_size;
  std::vector<T> partial(static_cast<size_t>(num_chunks), init);
  DefaultThreadPool().ParallelForChunks(begin, end, chunk_size,
                                        [&](int64_t chunk, int64_t b, int64_t e) {
                                          partial[static_cast<size_t>(chunk)] = map(b, e);
                                        });
  T result = std::move(init);
  for (auto& value : partial) result = reduce(std::move(result), std::move(value));
  return result;
}

}  // namespace posebench::core
