// softao — Blur kernel, AVX-512 path, 16 lanes (this file alone is compiled with AVX-512).
#include <cstddef>

#include "blur_internal.hpp"
#include "simd_avx512.hpp"

namespace softao::blur_avx512 {
using namespace simd_avx512;
#include "blur_kernel.inl"
}  // namespace softao::blur_avx512
