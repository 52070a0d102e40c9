// softao — HBAO kernel, scalar reference path (any CPU).
#include <cstddef>

#include "hbao_internal.hpp"
#include "simd_scalar.hpp"

namespace softao::hbao_scalar {
using namespace simd_scalar;
#include "hbao_kernel.inl"
}  // namespace softao::hbao_scalar
