// softao — rasterizer kernels, avx2 build of tile_kernel.inl.
#include <bit>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "raster_internal.hpp"
#include "setup.hpp"
#include "simd_avx2.hpp"

namespace softao::raster {
namespace avx2 {
using namespace softao::simd_avx2;
#include "tile_kernel.inl"
}  // namespace avx2

const Kernels& avx2_kernels() {
  static const Kernels kernels{&avx2::setup_and_bin_chunk, &avx2::transform_vertices,
                               &avx2::face_attributes,     &avx2::raster_tile<false>,
                               &avx2::raster_tile<true>,   &avx2::resolve_reduced_row};
  return kernels;
}

}  // namespace softao::raster
