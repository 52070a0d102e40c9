// softao — Blinn-Phong shading of the G-buffer: one directional light plus ambient; the ambient
// term is multiplied by the AO term. Background pixels get the background colour.
#pragma once
#include <cstdint>

#include "softao/context.hpp"
#include "softao/gbuffer.hpp"
#include "softao/image.hpp"
#include "softao/scene.hpp"

namespace softao {

struct ShadeSettings {
  glm::vec3 light_dir_view{-0.35f, 0.75f, 0.55f};  // towards the light, view space (normalised)
  glm::vec3 light_color{0.35f};
  glm::vec3 ambient{0.40f};  // times k_A: the AO stays clearly visible
  float specular = 0.08f;
  float shininess = 32.0f;
  glm::vec3 background{0.62f, 0.70f, 0.80f};
};

// Needs gbuffer normals and materials. ao may be null (k_A = 1 everywhere). Writes 8-bit sRGB
// RGB into `out` (width×height, stride in bytes >= 3 × width).
Status shade(Context& context, const GBuffer& gbuffer, const Projection& projection,
             const Scene& scene, const float* ao, const ShadeSettings& settings,
             ImageView<std::uint8_t> out);

}  // namespace softao
