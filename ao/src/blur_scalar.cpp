// softao — Blur kernel, scalar reference path (any CPU).
#include <cstddef>

#include "blur_internal.hpp"
#include "simd_scalar.hpp"

namespace softao::blur_scalar {
using namespace simd_scalar;
#include "blur_kernel.inl"
}  // namespace softao::blur_scalar
