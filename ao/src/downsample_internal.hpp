// softao — downsample kernel interface shared by downsample.cpp and the kernel translation units.
#pragma once
#include <cstddef>
#include <cstdint>

#include "softao/gbuffer.hpp"

namespace softao::downsample_detail {

struct KernelParams {
  const float* depth = nullptr;           // full resolution
  const std::uint32_t* normal = nullptr;  // full-resolution normal codes, or null
  float* out_depth = nullptr;             // reduced, width floats per row
  std::uint32_t* out_normal = nullptr;    // reduced, when normal is set
  int full_width = 0;
  int width = 0;  // reduced
  int factor = 1;
  const int* columns = nullptr;  // width + 1 block begins (reduced_block_begin)
  // columns[x] == factor * x for every x (the full width is a multiple of the factor): whole
  // groups of lanes then read contiguous full-resolution pixels.
  bool aligned_columns = false;
};

}  // namespace softao::downsample_detail

// Writes reduced row y, whose blocks span full rows [y_begin, y_end).
namespace softao::downsample_scalar {
void downsample_row(const downsample_detail::KernelParams& params, int y, int y_begin, int y_end);
}  // namespace softao::downsample_scalar

namespace softao::downsample_avx2 {
void downsample_row(const downsample_detail::KernelParams& params, int y, int y_begin, int y_end);
}  // namespace softao::downsample_avx2

namespace softao::downsample_avx512 {
void downsample_row(const downsample_detail::KernelParams& params, int y, int y_begin, int y_end);
}  // namespace softao::downsample_avx512
