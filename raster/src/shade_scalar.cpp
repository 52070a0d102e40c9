// softao — shading kernel, scalar reference path (any CPU).
#include <cstddef>
#include <cstring>

#include "shade_internal.hpp"
#include "simd_scalar.hpp"

namespace softao::shade_scalar {
using namespace simd_scalar;
#include "shade_kernel.inl"
}  // namespace softao::shade_scalar
