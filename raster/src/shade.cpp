// softao — Blinn-Phong shading of the G-buffer: validation, tables and dispatch; the per-pixel
// work is the 8-lane kernel in shade_kernel.inl.
#include "softao/shade.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "shade_internal.hpp"

namespace softao {

namespace {

using shade_detail::kSrgbTableSize;

// Linear [0, 1] in kSrgbTableSize steps -> 8-bit sRGB, tabulated once.
const std::array<std::int32_t, kSrgbTableSize + 1>& srgb_table() {
  static const auto table = [] {
    std::array<std::int32_t, kSrgbTableSize + 1> t{};
    for (int i = 0; i <= kSrgbTableSize; ++i) {
      const double c = static_cast<double>(i) / kSrgbTableSize;
      const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
      t[static_cast<std::size_t>(i)] =
          static_cast<std::int32_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
    }
    return t;
  }();
  return table;
}

std::int32_t encode(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  if (!(c >= 0.0f)) return 0;  // NaN
  return srgb_table()[static_cast<std::size_t>(c * kSrgbTableSize + 0.5f)];
}

int integer_shininess(float shininess) {
  const bool integer = shininess >= 0.0f &&
                       shininess <= static_cast<float>(shade_detail::kMaxIntegerShininess) &&
                       std::floor(shininess) == shininess;
  return integer ? static_cast<int>(shininess) : -1;
}

}  // namespace

Status shade(Context& context, const GBuffer& g, const Projection& projection, const Scene& scene,
             const float* ao, const ShadeSettings& settings, ImageView<std::uint8_t> out) {
  const std::size_t n = g.pixel_count();
  if (!g.has_normals() || g.material.size() != n) {
    return Status::error("shade: the G-buffer lacks normals or materials");
  }
  if (out.data == nullptr || out.width != g.width || out.height != g.height ||
      out.stride < static_cast<std::size_t>(3 * g.width)) {
    return Status::error("shade: the target image does not match the G-buffer size");
  }
  // Base colours as planar tables for the kernel's gathers; one dummy entry if there are none.
  const std::size_t materials = std::min<std::size_t>(scene.materials.size(), kNoMaterial);
  std::vector<float> base_r(std::max<std::size_t>(materials, 1), 0.0f);
  std::vector<float> base_g(base_r.size(), 0.0f), base_b(base_r.size(), 0.0f);
  for (std::size_t m = 0; m < materials; ++m) {
    base_r[m] = scene.materials[m].base_color.r;
    base_g[m] = scene.materials[m].base_color.g;
    base_b[m] = scene.materials[m].base_color.b;
  }

  shade_detail::KernelParams p;
  p.normal = g.normal.data();
  p.ao = ao;
  p.material = g.material.data();
  p.width = g.width;
  p.height = g.height;
  p.base_r = base_r.data();
  p.base_g = base_g.data();
  p.base_b = base_b.data();
  p.material_count = static_cast<int>(materials);
  const glm::vec3 light = glm::normalize(settings.light_dir_view);
  for (int c = 0; c < 3; ++c) {
    p.light[c] = light[c];
    p.light_color[c] = settings.light_color[c];
    p.ambient[c] = settings.ambient[c];
  }
  p.specular = settings.specular;
  p.shininess = settings.shininess;
  p.shininess_integer = integer_shininess(settings.shininess);
  p.sx = projection.tan_half_fov_x;
  p.sy = projection.tan_half_fov_y;
  p.inv_w = 2.0f / static_cast<float>(g.width);
  p.inv_h = 2.0f / static_cast<float>(g.height);
  p.srgb = srgb_table().data();
  p.background = encode(settings.background.r) | (encode(settings.background.g) << 8) |
                 (encode(settings.background.b) << 16);
  p.out = out.data;
  p.out_stride = out.stride;

  const auto kernel =
      context.simd() == SimdPath::kScalar ? &shade_scalar::shade_rows : &shade_avx2::shade_rows;
  using shade_detail::kRowsPerBand;
  const auto bands = static_cast<std::size_t>((g.height + kRowsPerBand - 1) / kRowsPerBand);
  context.pool().parallel_for(bands, [&](std::size_t band, int) {
    const int y_begin = static_cast<int>(band) * kRowsPerBand;
    kernel(p, y_begin, std::min(y_begin + kRowsPerBand, g.height));
  });
  return {};
}

}  // namespace softao
