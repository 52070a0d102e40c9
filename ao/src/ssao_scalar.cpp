// softao — SSAO kernel, scalar reference path (any CPU).
#include <cstddef>

#include "simd_scalar.hpp"
#include "ssao_internal.hpp"

namespace softao::ssao_scalar {
using namespace simd_scalar;
#include "ssao_kernel.inl"
}  // namespace softao::ssao_scalar
