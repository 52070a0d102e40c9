// softao — reduced G-buffer downsample kernel, AVX2 path (this file alone is compiled with -mavx2
// -mfma).
#include <cstddef>
#include <cstdint>

#include "downsample_internal.hpp"
#include "simd_avx2.hpp"

namespace softao::downsample_avx2 {
using namespace simd_avx2;
#include "downsample_kernel.inl"
}  // namespace softao::downsample_avx2
