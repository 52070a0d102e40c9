// softao — reduced G-buffer downsample kernel, reference path: the same algorithm on emulated
// 8-lane vectors.
#include <cstddef>
#include <cstdint>

#include "downsample_internal.hpp"
#include "simd_scalar.hpp"

namespace softao::downsample_scalar {
using namespace simd_scalar;
#include "downsample_kernel.inl"
}  // namespace softao::downsample_scalar
