// softao — SSAO kernel, AVX2 path (this file alone is compiled with -mavx2 -mfma).
#include <cstddef>

#include "simd_avx2.hpp"
#include "ssao_internal.hpp"

namespace softao::ssao_avx2 {
using namespace simd_avx2;
#include "ssao_kernel.inl"
}  // namespace softao::ssao_avx2
