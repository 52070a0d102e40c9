// softao — blur kernel interface shared by blur.cpp and the two kernel translation units.
#pragma once

namespace softao::blur_detail {

inline constexpr int kMaxRadius = 64;
// Work split, fixed so results do not depend on the thread count: the x pass takes bands of
// kRowsPerBand rows, the y pass tiles of kTileColumns x kTileRows pixels (kTileColumns is a
// multiple of 8, so groups never straddle tiles).
inline constexpr int kRowsPerBand = 8;
inline constexpr int kTileColumns = 64;
inline constexpr int kTileRows = 64;

struct KernelParams {
  const float* depth = nullptr;  // linear depth, 0 / non-finite / negative = background
  int width = 0;
  int height = 0;
  int radius = 0;                      // taps -radius..radius
  float sharpness = 0.0f;              // 0 = plain Gaussian
  float depth_scale = 0.0f;            // sqrt(sharpness * log2 e)
  float spatial[kMaxRadius + 1] = {};  // exp(-i^2 / (2 sigma^2)), i = 0..radius
};

}  // namespace softao::blur_detail

namespace softao::blur_scalar {
// Rows [y_begin, y_end) of the horizontal pass: out = blur_x(in).
void blur_rows_x(const blur_detail::KernelParams& params, const float* in, float* out, int y_begin,
                 int y_end);
// The tile [x_begin, x_end) x [y_begin, y_end) of the vertical pass: out = blur_y(in);
// x_begin is a multiple of 8.
void blur_tile_y(const blur_detail::KernelParams& params, const float* in, float* out, int x_begin,
                 int x_end, int y_begin, int y_end);
}  // namespace softao::blur_scalar

namespace softao::blur_avx2 {
void blur_rows_x(const blur_detail::KernelParams& params, const float* in, float* out, int y_begin,
                 int y_end);
void blur_tile_y(const blur_detail::KernelParams& params, const float* in, float* out, int x_begin,
                 int x_end, int y_begin, int y_end);
}  // namespace softao::blur_avx2

namespace softao::blur_avx512 {
void blur_rows_x(const blur_detail::KernelParams& params, const float* in, float* out, int y_begin,
                 int y_end);
void blur_tile_y(const blur_detail::KernelParams& params, const float* in, float* out, int x_begin,
                 int x_end, int y_begin, int y_end);
}  // namespace softao::blur_avx512
