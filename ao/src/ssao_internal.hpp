// softao — SSAO kernel interface shared by ssao.cpp and the two kernel translation units.
#pragma once
#include "noise_internal.hpp"
#include "pass_inputs_internal.hpp"

namespace softao::ssao_detail {

inline constexpr int kMaxSamples = 256;

struct KernelParams : ao_detail::PassInputs {
  float half_width = 0.0f;  // W / 2: NDC to pixels
  float half_height = 0.0f;
  float pixel_size_at_depth1 = 0.0f;  // 2 tan_half_fov_y / H: a pixel's world size at depth 1
  float radius = 0.0f;
  float constant_bias = 0.0f;  // world units
  float slope_bias = 0.0f;     // pixels of depth slope added to the bias
  float scale = 0.0f;          // contrast / samples
  int samples = 1;
  // Kernel points in tangent space (+Z = the normal), already scaled to the unit radius.
  float kernel_x[kMaxSamples] = {};
  float kernel_y[kMaxSamples] = {};
  float kernel_z[kMaxSamples] = {};
  // 4x4 tile of rotation vectors (cos, sin, 0) per row class (y & 3), lane l at x & 3 == l & 3.
  float noise_cos[noise::kTileSize][noise::kMaxLanes] = {};
  float noise_sin[noise::kTileSize][noise::kMaxLanes] = {};
};

}  // namespace softao::ssao_detail

namespace softao::ssao_scalar {
void ssao_row(const ssao_detail::KernelParams& params, int y, float* out_row);
}  // namespace softao::ssao_scalar

namespace softao::ssao_avx2 {
void ssao_row(const ssao_detail::KernelParams& params, int y, float* out_row);
}  // namespace softao::ssao_avx2

namespace softao::ssao_avx512 {
void ssao_row(const ssao_detail::KernelParams& params, int y, float* out_row);
}  // namespace softao::ssao_avx512
