// softao — the geometry of reduced G-buffers (see softao/gbuffer.hpp).
#include <cstdint>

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

}  // namespace softao
