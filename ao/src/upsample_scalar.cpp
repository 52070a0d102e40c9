// softao — depth-aware AO upsample kernel, scalar reference path (any CPU).
#include <cmath>
#include <cstddef>

#include "simd_scalar.hpp"
#include "upsample_internal.hpp"

namespace softao::upsample_scalar {
using namespace simd_scalar;
#include "upsample_kernel.inl"
}  // namespace softao::upsample_scalar
