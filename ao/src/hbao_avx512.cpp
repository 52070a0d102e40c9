// softao — HBAO kernel, AVX-512 path, 16 lanes (this file alone is compiled with AVX-512).
#include <cstddef>

#include "hbao_internal.hpp"
#include "simd_avx512.hpp"

namespace softao::hbao_avx512 {
using namespace simd_avx512;
#include "hbao_kernel.inl"
}  // namespace softao::hbao_avx512
