// softao — the execution context: the thread pool and the SIMD path, owned by the caller.
// There are no hidden globals; every renderer, AO pass and tool takes a Context&.
#pragma once
#include <memory>
#include <string_view>

#include "softao/status.hpp"
#include "softao/thread_pool.hpp"

namespace softao {

// kAuto is the contract's `--simd auto`: AVX2 where the CPU has it, else scalar (the contract's
// stats report only those two for auto). AVX-512 is opt-in with kAvx512.
enum class SimdRequest { kAuto, kAvx2, kScalar, kAvx512 };
// kAvx512 runs the AO passes and the blur 16 lanes wide; the raster and shade kernels, written
// around 8-pixel block rows, run their AVX2 variant on it.
enum class SimdPath { kScalar, kAvx2, kAvx512 };

std::string_view to_string(SimdPath path);

// True when this CPU and OS support AVX2 and FMA (CPUID + XGETBV), checked once.
bool cpu_has_avx2();
// True when this CPU and OS also support AVX-512 F/BW/DQ/VL (ZMM and mask state saved).
bool cpu_has_avx512();
// Number of hardware threads (at least 1).
int hardware_threads();

struct ContextOptions {
  int threads = 0;                        // total compute threads incl. the caller; 0 = hardware
  SimdRequest simd = SimdRequest::kAuto;  // kAvx2/kAvx512 on a CPU without it: an error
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
