// softao — upsample kernel interface shared by upsample.cpp and the two kernel translation units.
#pragma once
#include <cstddef>

namespace softao::upsample_detail {

// Weights below this (the bilinear weights alone sum to 1) count as "all weights vanished": the
// sample nearest in depth is taken instead of dividing by almost nothing.
inline constexpr float kMinWeightSum = 1e-4f;
// Work split, fixed so results do not depend on the thread count: bands of this many full rows.
inline constexpr int kRowsPerBand = 16;
// Per-column tables and scratch rows are padded to a multiple of this (the widest SIMD path), so
// every group of lanes can load whole vectors.
inline constexpr int kPadLanes = 16;

struct KernelParams {
  const float* depth = nullptr;          // full resolution, 0 / non-finite / negative = background
  const float* reduced_depth = nullptr;  // reduced, finite > 0 or exactly 0 (background)
  const float* reduced_ao = nullptr;     // reduced, in [0, 1]
  int width = 0;
  int height = 0;
  int padded_width = 0;  // width rounded up to kPadLanes
  int reduced_width = 0;
  int reduced_height = 0;
  // Per full-resolution column x (padded_width entries): the reduced columns left and right of
  // its centre (clamped at the edges) and the bilinear weight of the right one.
  const int* column_left = nullptr;
  const int* column_right = nullptr;
  const float* column_fx = nullptr;
  float scale_y = 1.0f;         // reduced_height / height
  float inv_tolerance = 10.0f;  // 1 / relative depth tolerance
};

// Floats of scratch one band needs: two expanded reduced rows of four planes each.
inline std::size_t scratch_floats(const KernelParams& p) {
  return 8 * static_cast<std::size_t>(p.padded_width);
}

}  // namespace softao::upsample_detail

namespace softao::upsample_scalar {
// Writes the full-resolution AO of rows [y_begin, y_end) into `out` (width floats per row);
// `scratch` holds scratch_floats(params) floats.
void upsample_rows(const upsample_detail::KernelParams& params, int y_begin, int y_end, float* out,
                   float* scratch);
}  // namespace softao::upsample_scalar

namespace softao::upsample_avx2 {
void upsample_rows(const upsample_detail::KernelParams& params, int y_begin, int y_end, float* out,
                   float* scratch);
}  // namespace softao::upsample_avx2

namespace softao::upsample_avx512 {
void upsample_rows(const upsample_detail::KernelParams& params, int y_begin, int y_end, float* out,
                   float* scratch);
}  // namespace softao::upsample_avx512
