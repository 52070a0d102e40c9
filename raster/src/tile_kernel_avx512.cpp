// softao — rasterizer kernels, avx512 build of tile_kernel.inl.
#include <bit>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "raster_internal.hpp"
#include "setup.hpp"
#include "simd_avx512.hpp"

namespace softao::raster {
namespace avx512 {
using namespace softao::simd_avx512;
#include "tile_kernel.inl"
}  // namespace avx512

const Kernels& avx512_kernels() {
  static const Kernels kernels{&avx512::setup_and_bin_chunk, &avx512::transform_vertices,
                               &avx512::face_attributes,     &avx512::raster_tile<false>,
                               &avx512::raster_tile<true>,   &avx512::resolve_reduced_row};
  return kernels;
}

}  // namespace softao::raster
