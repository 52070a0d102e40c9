// softao — Blinn-Phong shading of the G-buffer.
#include "softao/shade.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace softao {

namespace {

constexpr int kSrgbTableSize = 4096;

// Linear [0, 1] -> 8-bit sRGB, tabulated once.
const std::array<std::uint8_t, kSrgbTableSize + 1>& srgb_table() {
  static const auto table = [] {
    std::array<std::uint8_t, kSrgbTableSize + 1> t{};
    for (int i = 0; i <= kSrgbTableSize; ++i) {
      const double c = static_cast<double>(i) / kSrgbTableSize;
      const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
      t[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
    }
    return t;
  }();
  return table;
}

std::uint8_t encode(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);  // NaN-safe: clamp of NaN is NaN, caught below
  if (!(c >= 0.0f)) return 0;
  return srgb_table()[static_cast<std::size_t>(c * kSrgbTableSize + 0.5f)];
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
  const glm::vec3 light = glm::normalize(settings.light_dir_view);
  const float sx = projection.tan_half_fov_x, sy = projection.tan_half_fov_y;
  const float inv_w = 2.0f / static_cast<float>(g.width), inv_h = 2.0f / static_cast<float>(g.height);
  const std::uint8_t background[3] = {encode(settings.background.r), encode(settings.background.g),
                                      encode(settings.background.b)};
  context.pool().parallel_for(static_cast<std::size_t>(g.height), [&](std::size_t yy, int) {
    const int y = static_cast<int>(yy);
    std::uint8_t* row = out.row(y);
    const float ray_y = (1.0f - (static_cast<float>(y) + 0.5f) * inv_h) * sy;
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      std::uint8_t* px = row + 3 * x;
      const std::uint16_t m = g.material[i];
      if (m == kNoMaterial || m >= scene.materials.size()) {
        px[0] = background[0];
        px[1] = background[1];
        px[2] = background[2];
        continue;
      }
      const glm::vec3 normal(g.normal_x[i], g.normal_y[i], g.normal_z[i]);
      // The eye ray through the pixel centre; the view vector is its reverse.
      const glm::vec3 ray(((static_cast<float>(x) + 0.5f) * inv_w - 1.0f) * sx, ray_y, -1.0f);
      const glm::vec3 to_eye = -glm::normalize(ray);
      const glm::vec3 half = glm::normalize(light + to_eye);
      const float diffuse = std::max(glm::dot(normal, light), 0.0f);
      const float specular = diffuse > 0.0f
          ? settings.specular * std::pow(std::max(glm::dot(normal, half), 0.0f), settings.shininess)
          : 0.0f;
      const float k_a = ao ? ao[i] : 1.0f;
      const glm::vec3 base(scene.materials[m].base_color);
      const glm::vec3 c = base * (settings.ambient * k_a + settings.light_color * diffuse) +
                          settings.light_color * specular;
      px[0] = encode(c.r);
      px[1] = encode(c.g);
      px[2] = encode(c.b);
    }
  });
  return {};
}

}  // namespace softao
