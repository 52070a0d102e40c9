// softao — floating-point mode guard: FTZ + DAZ for the duration of a scope, restoring the
// caller's MXCSR afterwards. Every pool worker and the calling thread run kernels in this mode,
// so denormals neither slow a kernel down nor make results depend on which thread ran them.
#pragma once
#include <xmmintrin.h>

namespace softao {

class ScopedFlushDenormals {
 public:
  ScopedFlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFtz | kDaz); }
  ~ScopedFlushDenormals() { _mm_setcsr(saved_); }
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

 private:
  static constexpr unsigned kFtz = 0x8000;  // flush-to-zero
  static constexpr unsigned kDaz = 0x0040;  // denormals-are-zero
  unsigned saved_;
};

}  // namespace softao
