// softao — triangle setup and binning, avx512 build of setup_kernel.inl.
#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "setup.hpp"

namespace softao::raster::avx512 {
#include "setup_kernel.inl"
}  // namespace softao::raster::avx512
