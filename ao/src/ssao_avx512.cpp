// softao — SSAO kernel, AVX-512 path, 16 lanes (this file alone is compiled with AVX-512).
#include <cstddef>

#include "simd_avx512.hpp"
#include "ssao_internal.hpp"

namespace softao::ssao_avx512 {
using namespace simd_avx512;
#include "ssao_kernel.inl"
}  // namespace softao::ssao_avx512
