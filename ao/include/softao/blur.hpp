// softao — separable denoising filters for the AO term.
#pragma once
#include <vector>

#include "softao/context.hpp"
#include "softao/gbuffer.hpp"

namespace softao {

enum class BlurMode { kNone, kGaussian, kBilateral };

struct BlurSettings {
  BlurMode mode = BlurMode::kBilateral;
  int radius = 4;            // taps each side, [0, 64]; sigma = radius / 2 pixels
  float sharpness = 100.0f;  // bilateral depth weight exp(-sharpness * ((z_i - z_c) / z_c)^2)
};

// Filters `ao` in place (x pass then y pass). Background pixels pass through and are never
// sampled. `scratch` is reused between calls.
Status blur_ao(Context& context, const GBuffer& gbuffer, const BlurSettings& settings,
               std::vector<float>& ao, std::vector<float>& scratch);

}  // namespace softao
