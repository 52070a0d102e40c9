// softao — depth-aware AO upsample kernel, AVX-512 path, 16 lanes (this file alone is compiled
// with AVX-512).
#include <cmath>
#include <cstddef>

#include "simd_avx512.hpp"
#include "upsample_internal.hpp"

namespace softao::upsample_avx512 {
using namespace simd_avx512;
#include "upsample_kernel.inl"
}  // namespace softao::upsample_avx512
