// softao — a persistent thread pool, created once per Context and reused by every stage.
//
// parallel_for(count, fn) runs fn(index, worker) for index in [0, count) with dynamic scheduling:
// workers take indices from a shared atomic counter, so the calling thread (worker 0) takes part
// and load balances. Results stay deterministic as long as each index writes only its own output;
// the work split never depends on the thread count. Every worker — the caller included, for the
// duration of the call — runs with FTZ/DAZ set, so denormals cannot slow a kernel down nor change
// a result between threads; the caller's floating-point mode is restored afterwards.
//
// Between jobs a worker spins for up to 100 us (kSpin, thread_pool.cpp) before it sleeps, and the
// caller spins as long for the workers to finish: a frame's stages are dispatched microseconds
// apart, and waking a sleeping thread cost ~40 us per parallel_for on the 2-core VMs
// (benchmarks/NOTES.md).
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace softao {

class ThreadPool {
 public:
  // total_threads counts the calling thread: total_threads - 1 workers are started.
  explicit ThreadPool(int total_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // Blocks until all `count` indices ran. fn(index, worker) with worker in [0, size()).
  // Not reentrant: fn must not call parallel_for on the same pool.
  void parallel_for(std::size_t count, const std::function<void(std::size_t, int)>& fn);

 private:
  void worker_main(int worker);
  void run_indices(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t, int)>* job_ = nullptr;
  std::size_t job_count_ = 0;
  std::size_t next_index_ = 0;  // guarded by an atomic_ref in run_indices
  // generation_ is advanced under mutex_, busy_workers_ is counted down by the workers without
  // it; the workers' and the caller's spins read both without it.
  std::atomic<unsigned> generation_{0};
  std::atomic<int> busy_workers_{0};
  bool stopping_ = false;
};

}  // namespace softao
