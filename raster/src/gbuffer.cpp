// softao — the geometry of reduced G-buffers (see softao/gbuffer.hpp).
#include <cstdint>
#include <vector>

#include "softao/gbuffer.hpp"

namespace softao {

int reduced_extent(int extent, int factor) {
  if (extent <= 0 || factor <= 0) return 0;
  return (extent + factor - 1) / factor;
}

int reduced_block_begin(int index, int full_extent, int reduced_extent) {
  // Smallest x with x + 0.5 >= index * full / reduced, i.e. ceil((2 index full - reduced) /
  // (2 reduced)), in 64-bit integers (exact for every image size).
  const std::int64_t numerator = 2 * std::int64_t{index} * full_extent - reduced_extent;
  const std::int64_t denominator = 2 * std::int64_t{reduced_extent};
  if (numerator <= 0) return 0;  // only index 0: -reduced / (2 reduced) rounds up to 0
  return static_cast<int>((numerator + denominator - 1) / denominator);
}

bool reduced_block_table(int full_extent, int reduced_extent, int factor,
                         std::vector<int>& begins) {
  begins.resize(static_cast<std::size_t>(reduced_extent < 0 ? 0 : reduced_extent) + 1);
  bool aligned = true;
  for (int i = 0; i <= reduced_extent; ++i) {
    begins[i] = reduced_block_begin(i, full_extent, reduced_extent);
    aligned = aligned && begins[i] == factor * i;
  }
  return aligned;
}

void resize_reduced_gbuffer(int width, int height, int factor, bool with_normals,
                            GBuffer& reduced) {
  reduced.width = reduced_extent(width, factor);
  reduced.height = reduced_extent(height, factor);
  const std::size_t n = reduced.pixel_count();
  reduced.depth.resize(n);
  if (with_normals) {
    reduced.normal_x.resize(n);
    reduced.normal_y.resize(n);
    reduced.normal_z.resize(n);
  } else {
    reduced.normal_x.clear();
    reduced.normal_y.clear();
    reduced.normal_z.clear();
  }
  reduced.material.clear();
  reduced.fragments.clear();
}

}  // namespace softao
