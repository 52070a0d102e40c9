// softao — blur kernel interface shared by blur.cpp and the two kernel translation units.
#pragma once

namespace softao::blur_detail {

inline constexpr int kMaxRadius = 64;

struct KernelParams {
  const float* depth = nullptr;  // linear depth, 0 / non-finite / negative = background
  int width = 0;
  int height = 0;
  int radius = 0;                      // taps -radius..radius
  float sharpness = 0.0f;              // 0 = plain Gaussian
  float spatial[kMaxRadius + 1] = {};  // exp(-i^2 / (2 sigma^2)), i = 0..radius
};

}  // namespace softao::blur_detail

namespace softao::blur_scalar {
// One row of the horizontal pass: out = blur_x(in) for row y.
void blur_row_x(const blur_detail::KernelParams& params, const float* in, float* out, int y);
// One row of the vertical pass: out = blur_y(in) for row y.
void blur_row_y(const blur_detail::KernelParams& params, const float* in, float* out, int y);
}  // namespace softao::blur_scalar

namespace softao::blur_avx2 {
void blur_row_x(const blur_detail::KernelParams& params, const float* in, float* out, int y);
void blur_row_y(const blur_detail::KernelParams& params, const float* in, float* out, int y);
}  // namespace softao::blur_avx2
