// softao — the execution context: the thread pool and the SIMD path, owned by the caller.
// There are no hidden globals; every renderer, AO pass and tool takes a Context&.
#pragma once
#include <memory>
#include <string_view>

#include "softao/status.hpp"
#include "softao/thread_pool.hpp"

namespace softao {

enum class SimdRequest { kAuto, kAvx2, kScalar };
enum class SimdPath { kScalar, kAvx2 };

std::string_view to_string(SimdPath path);

// True when this CPU and OS support AVX2 and FMA (CPUID + XGETBV), checked once.
bool cpu_has_avx2();
// Number of hardware threads (at least 1).
int hardware_threads();

struct ContextOptions {
  int threads = 0;                        // total compute threads incl. the caller; 0 = hardware
  SimdRequest simd = SimdRequest::kAuto;  // kAvx2 on a CPU without it is an error
};

class Context {
 public:
  // Fails with a clear message for threads < 0 or an unsupported SIMD request.
  static Status create(const ContextOptions& options, std::unique_ptr<Context>& out);

  int threads() const { return pool_.size(); }
  SimdPath simd() const { return simd_; }
  ThreadPool& pool() { return pool_; }

 private:
  Context(int threads, SimdPath simd) : pool_(threads), simd_(simd) {}
  ThreadPool pool_;
  SimdPath simd_;
};

}  // namespace softao
