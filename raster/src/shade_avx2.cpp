// softao — shading kernel, AVX2 path (this file alone is compiled with -mavx2 -mfma).
#include <cstddef>
#include <cstring>

#include "shade_internal.hpp"
#include "simd_avx2.hpp"

namespace softao::shade_avx2 {
using namespace simd_avx2;
#include "shade_kernel.inl"
}  // namespace softao::shade_avx2
