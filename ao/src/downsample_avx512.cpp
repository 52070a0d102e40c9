// softao — reduced G-buffer downsample kernel, AVX-512 path (this file alone is compiled with
// -mavx512f/bw/dq/vl).
#include <cstddef>
#include <cstdint>

#include "downsample_internal.hpp"
#include "simd_avx512.hpp"

namespace softao::downsample_avx512 {
using namespace simd_avx512;
#include "downsample_kernel.inl"
}  // namespace softao::downsample_avx512
