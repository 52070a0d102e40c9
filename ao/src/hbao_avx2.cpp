// softao — HBAO kernel, AVX2 path (this file alone is compiled with -mavx2 -mfma).
#include <cstddef>

#include "hbao_internal.hpp"
#include "simd_avx2.hpp"

namespace softao::hbao_avx2 {
using namespace simd_avx2;
#include "hbao_kernel.inl"
}  // namespace softao::hbao_avx2
