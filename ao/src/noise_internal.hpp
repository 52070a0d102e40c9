// softao — small deterministic noise shared by the screen-space AO passes.
//
// Everything here is integer hashing, so the pattern is identical on every CPU, SIMD path and
// thread count. The tile is 4x4 pixels, indexed i = (x & 3) + 4 * (y & 3) in image coordinates
// (y = 0 top), the same definition the llvmpipe peer uses, so both render the same samples.
#pragma once
#include <cstdint>

namespace softao::noise {

inline constexpr int kTileSize = 4;  // the noise repeats every 4 pixels in x and y
inline constexpr int kTilePixels = kTileSize * kTileSize;
// Per-lane noise rows are laid out for the widest SIMD path (AVX-512, 16 lanes); narrower paths
// read the first 8. Lane l of a group whose first x is a multiple of 8 sits at x & 3 == l & 3.
inline constexpr int kMaxLanes = 16;

// Chris Wellons' "lowbias32" integer hash: full avalanche, cheap, no tables.
constexpr std::uint32_t lowbias32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Uniform in [0, 1): the top 24 bits of the k-th hash (exactly representable as a float).
constexpr float uniform(std::uint32_t k) {
  return static_cast<float>(lowbias32(0x9E3779B9u + k) >> 8) * (1.0f / 16777216.0f);
}

// Tile index of pixel (x, y), x and y >= 0.
constexpr int tile_index(int x, int y) {
  return (x & 3) + kTileSize * (y & 3);
}

// Radical inverse of i in base `base` (van der Corput); Halton points for the SSAO kernel.
inline float radical_inverse(std::uint32_t i, std::uint32_t base) {
  double inv_base = 1.0 / base;
  double factor = inv_base;
  double result = 0.0;
  while (i > 0) {
    result += (i % base) * factor;
    i /= base;
    factor *= inv_base;
  }
  return static_cast<float>(result);
}

}  // namespace softao::noise
