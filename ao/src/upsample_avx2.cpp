// softao — depth-aware AO upsample kernel, AVX2 path (this file alone is compiled with -mavx2
// -mfma).
#include <cmath>
#include <cstddef>

#include "simd_avx2.hpp"
#include "upsample_internal.hpp"

namespace softao::upsample_avx2 {
using namespace simd_avx2;
#include "upsample_kernel.inl"
}  // namespace softao::upsample_avx2
