// softao — triangle setup and binning, scalar build of setup_kernel.inl.
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "setup.hpp"

namespace softao::raster::scalar {
#include "setup_kernel.inl"
}  // namespace softao::raster::scalar
