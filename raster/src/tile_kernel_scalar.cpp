// softao — rasterizer kernels, scalar build of tile_kernel.inl.
#include <bit>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "raster_internal.hpp"
#include "setup.hpp"
#include "simd_scalar.hpp"

namespace softao::raster {
namespace scalar {
using namespace softao::simd_scalar;
#include "tile_kernel.inl"
}  // namespace scalar

const Kernels& scalar_kernels() {
  static const Kernels kernels{&scalar::setup_and_bin_chunk, &scalar::transform_vertices,
                               &scalar::face_attributes,     &scalar::raster_tile<false>,
                               &scalar::raster_tile<true>,   &scalar::resolve_reduced_row};
  return kernels;
}

}  // namespace softao::raster
