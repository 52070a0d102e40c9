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

void resize_gbuffer(int width, int height, const GBufferChannels& channels, GBuffer& g) {
  g.width = width;
  g.height = height;
  const std::size_t n = g.pixel_count();
  g.depth.resize(n);
  // A plane that is not asked for is emptied, so has_normals() and friends tell the truth.
  const auto size = [n](bool wanted, auto& plane) {
    if (wanted) {
      plane.resize(n);
    } else {
      plane.clear();
    }
  };
  size(channels.normals, g.normal);
  size(channels.materials, g.material);
  size(channels.fragments, g.fragments);
}

void resize_reduced_gbuffer(int width, int height, int factor, bool with_normals,
                            GBuffer& reduced) {
  GBufferChannels channels;
  channels.normals = with_normals;
  resize_gbuffer(reduced_extent(width, factor), reduced_extent(height, factor), channels, reduced);
}

}  // namespace softao
