// softao — screen-space ambient occlusion on the rasterizer's G-buffer.
//
// Every pass writes k_A in [0, 1] (1 = open) per pixel, 1 for background pixels, and never NaN.
// Each has a scalar reference kernel and an AVX2 kernel chosen by the Context; they agree within
// 1e-4 per pixel, and the output is bit-identical for any thread count.
#pragma once
#include <vector>

#include "softao/context.hpp"
#include "softao/gbuffer.hpp"

namespace softao {

// Horizon-based AO (Bavoil & Sainz 2008). Needs gbuffer.depth and face normals.
struct HbaoSettings {
  float radius = 1.0f;         // world units, > 0
  int directions = 8;          // [1, 64] image-space directions, rotated per pixel
  int steps = 6;               // [1, 64] steps per direction (fewer when R projects small)
  float angle_bias = 0.5236f;  // radians, [0, pi/2): tangent angle bias against self-occlusion
  float attenuation = 1.0f;    // W0 in W(r) = W0 (1 - r^2), [0, inf)
  float contrast = 1.0f;       // AO multiplier, [0, inf)
};

// Normal-oriented hemisphere SSAO (Crytek / Mittring, as refined by Chapman). Needs depth and
// normals.
struct SsaoSettings {
  float radius = 1.0f;      // world units, > 0
  int samples = 16;         // [1, 256] kernel size
  float bias = 0.0f;        // world units, [0, inf): constant depth bias; 0 = automatic, R / 40
  float slope_bias = 1.0f;  // pixels, [0, inf), 1 typical: plus the surface's depth change over
                            // this many pixels (snapping a sample to its pixel centre moves it
                            // up to 0.71 px, so 1 keeps a flat plane open up to ~84 degrees)
  float contrast = 1.0f;    // [0, inf): k_A = 1 - contrast * occluded / samples
};

// Unsharp masking of the depth buffer (Luft, Colditz & Deussen 2006). Needs depth only.
struct UnsharpSettings {
  float radius = 1.0f;    // world units, > 0; sigma = R projected at the median depth / 2, in
                          // [0.5, 32] pixels, taps +-ceil(3 sigma)
  float strength = 1.0f;  // [0, inf): k_A = 1 - strength * clamp(-dD / radius, 0, 1),
                          // dD = (G * D) - D (negative where the neighbours are closer)
};

Status compute_hbao(Context& context, const GBuffer& gbuffer, const Projection& projection,
                    const HbaoSettings& settings, std::vector<float>& ao);
Status compute_ssao(Context& context, const GBuffer& gbuffer, const Projection& projection,
                    const SsaoSettings& settings, std::vector<float>& ao);
Status compute_unsharp(Context& context, const GBuffer& gbuffer, const Projection& projection,
                       const UnsharpSettings& settings, std::vector<float>& ao);

}  // namespace softao
