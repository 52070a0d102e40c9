#include "softao/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "fp_mode.hpp"

namespace softao {

namespace {

// How long a thread spins on a condition before it sleeps: longer than the serial gaps between
// a frame's parallel_for calls (a few microseconds to tens), far shorter than a frame.
constexpr auto kSpin = std::chrono::microseconds(100);

inline void cpu_relax() {
#if defined(__SSE2__)
  _mm_pause();
#endif
}

// Spins until done() or kSpin has passed; returns done().
template <class Done>
bool spin_until(Done done) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (done()) return true;
      cpu_relax();
    }
    if (std::chrono::steady_clock::now() - start > kSpin) return done();
    std::this_thread::yield();  // lets an oversubscribed core run the threads with work
  }
}

}  // namespace

ThreadPool::ThreadPool(int total_threads) {
  const int workers = std::max(total_threads, 1) - 1;
  workers_.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i) workers_.emplace_back([this, i] { worker_main(i + 1); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::run_indices(int worker) {
  std::atomic_ref<std::size_t> next(next_index_);
  for (;;) {
    const std::size_t index = next.fetch_add(1, std::memory_order_relaxed);
    if (index >= job_count_) return;
    (*job_)(index, worker);
  }
}

void ThreadPool::worker_main(int worker) {
  const ScopedFlushDenormals fp_mode;  // for the worker's whole life
  unsigned seen_generation = 0;
  for (;;) {
    spin_until([&] { return generation_.load(std::memory_order_relaxed) != seen_generation; });
    {
      // Taken even after a successful spin: the job's fields were written under the mutex.
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_.load() != seen_generation; });
      if (stopping_) return;
      seen_generation = generation_.load();
    }
    run_indices(worker);
    if (busy_workers_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      // The caller checks busy_workers_ under the mutex before it waits, so the notification
      // cannot fall between its check and its wait.
      std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_one();
    }
  }
}

void ThreadPool::parallel_for(std::size_t count, const std::function<void(std::size_t, int)>& fn) {
  if (count == 0) return;
  const ScopedFlushDenormals fp_mode;  // the caller computes too; its mode is restored on return
  if (workers_.empty() || count == 1) {
    for (std::size_t i = 0; i < count; ++i) fn(i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    job_count_ = count;
    next_index_ = 0;
    busy_workers_.store(static_cast<int>(workers_.size()));
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  run_indices(0);
  spin_until([&] { return busy_workers_.load(std::memory_order_acquire) == 0; });
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_workers_.load() == 0; });
  job_ = nullptr;
}

}  // namespace softao
