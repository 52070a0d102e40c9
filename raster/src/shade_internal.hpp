// softao — shading kernel interface shared by shade.cpp and the two kernel translation units.
#pragma once
#include <cstddef>
#include <cstdint>

#include "softao/gbuffer.hpp"

namespace softao::shade_detail {

inline constexpr int kSrgbTableSize = 4096;  // linear [0, 1] in 4096 steps, 4097 entries
inline constexpr int kRowsPerBand = 8;       // fixed work split (thread-count independent)
// Integer shininess up to this is evaluated by repeated squaring, exactly x^n up to rounding.
inline constexpr int kMaxIntegerShininess = 1 << 16;

struct KernelParams {
  const std::uint32_t* normal = nullptr;  // normal codes (softao/gbuffer.hpp)
  const float* ao = nullptr;              // may be null: k_A = 1
  const std::uint16_t* material = nullptr;
  int width = 0;
  int height = 0;
  // Per material base colour (linear), material_count entries, at least one.
  const float* base_r = nullptr;
  const float* base_g = nullptr;
  const float* base_b = nullptr;
  int material_count = 0;  // ids >= this (kNoMaterial included) are background
  float light[3] = {};     // unit vector towards the light, view space
  float light_color[3] = {};
  float ambient[3] = {};
  float specular = 0.0f;
  float shininess = 0.0f;
  int shininess_integer = -1;  // shininess when an integer in [0, kMaxIntegerShininess], else -1
  // Eye ray through pixel (x, y): (((x + 0.5) inv_w - 1) sx, (1 - (y + 0.5) inv_h) sy, -1).
  float sx = 1.0f, sy = 1.0f, inv_w = 0.0f, inv_h = 0.0f;
  const std::int32_t* srgb = nullptr;  // kSrgbTableSize + 1 entries, 8-bit sRGB
  std::int32_t background = 0;         // packed r | g << 8 | b << 16
  std::uint8_t* out = nullptr;         // RGB rows
  std::size_t out_stride = 0;          // bytes
};

}  // namespace softao::shade_detail

namespace softao::shade_scalar {
// Shades rows [y_begin, y_end).
void shade_rows(const shade_detail::KernelParams& params, int y_begin, int y_end);
}  // namespace softao::shade_scalar

namespace softao::shade_avx2 {
void shade_rows(const shade_detail::KernelParams& params, int y_begin, int y_end);
}  // namespace softao::shade_avx2
