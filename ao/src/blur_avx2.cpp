// softao — Blur kernel, AVX2 path (this file alone is compiled with -mavx2 -mfma).
#include <cstddef>

#include "blur_internal.hpp"
#include "simd_avx2.hpp"

namespace softao::blur_avx2 {
using namespace simd_avx2;
#include "blur_kernel.inl"
}  // namespace softao::blur_avx2
