// softao — HBAO kernel interface shared by hbao.cpp and the two kernel translation units.
#pragma once
#include "noise_internal.hpp"
#include "pass_inputs_internal.hpp"

namespace softao::hbao_detail {

inline constexpr int kMaxDirections = 64;
// A projected radius is capped here: every sample is off any image long before, and the cap
// keeps sample positions finite for absurd radii or depths near zero.
inline constexpr float kMaxRadiusPixels = 1e9f;

// Everything the kernel needs, precomputed once per call (no transcendentals in the kernel).
struct KernelParams : ao_detail::PassInputs {
  float ray_step_x = 0.0f;    // change of the eye ray (z = -1) per pixel along image +x
  float ray_step_y = 0.0f;    // ... per pixel along image +y (y down), so negative
  float ray_origin_x = 0.0f;  // eye ray x at pixel column 0's centre: ray_x(q) = q*step + origin
  float ray_origin_y = 0.0f;
  float focal_pixels = 0.0f;  // pixels spanned by one world unit at depth 1: (H/2) / tan
  float radius = 0.0f;
  float radius_squared = 0.0f;
  float inv_radius_squared = 0.0f;
  float sin_bias = 0.0f;
  float cos_bias = 1.0f;
  float scale = 0.0f;  // contrast * attenuation / directions
  int directions = 1;
  int steps = 1;
  float direction_cos[kMaxDirections] = {};  // base direction 2*pi*d/Nd, image coordinates
  float direction_sin[kMaxDirections] = {};
  // The 4x4 noise tile laid out per row class (y & 3) for 8 lanes whose first x is a multiple
  // of 8, so lane l sits at x & 3 == l & 3.
  float noise_cos[noise::kTileSize][noise::kMaxLanes] = {};  // cos of the per-pixel rotation phi
  float noise_sin[noise::kTileSize][noise::kMaxLanes] = {};
  float noise_jitter[noise::kTileSize][noise::kMaxLanes] = {};  // first-step jitter in [0, 1)
};

}  // namespace softao::hbao_detail

namespace softao::hbao_scalar {
// Writes k_A for row y (width floats at out_row).
void hbao_row(const hbao_detail::KernelParams& params, int y, float* out_row);
}  // namespace softao::hbao_scalar

namespace softao::hbao_avx2 {
void hbao_row(const hbao_detail::KernelParams& params, int y, float* out_row);
}  // namespace softao::hbao_avx2

namespace softao::hbao_avx512 {
void hbao_row(const hbao_detail::KernelParams& params, int y, float* out_row);
}  // namespace softao::hbao_avx512
