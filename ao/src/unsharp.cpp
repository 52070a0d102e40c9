// softao — unsharp masking of the depth buffer (Luft, Colditz & Deussen 2006).
//
// dD = (G * D) - D with G a normalised Gaussian over foreground pixels only (background is
// excluded from the convolution by weighting with the foreground mask m and dividing by
// G * m). Where dD < 0 the neighbours are closer than the pixel (it sits in a crease or behind
// a nearby occluder) and it is darkened: k_A = 1 - strength * clamp(-dD / R, 0, 1).
// One sigma for the whole image: the radius projected at the median foreground depth, so the
// filter is a plain separable Gaussian (a per-pixel sigma would not separate).
#include <algorithm>
#include <cmath>

#include "ao_common_internal.hpp"
#include "softao/ao.hpp"

namespace softao {
namespace {

constexpr const char* kPass = "unsharp";
// sigma = R_px(median depth) / 2: the kernel's +-2 sigma then spans +-R there.
constexpr float kSigmaPerRadiusPixel = 0.5f;
// Bounds on sigma in pixels: below 0.5 px the filter is the identity, above 32 px (193 taps per
// pass) it costs more than every other AO mode while adding nothing a smaller R would not.
constexpr float kMinSigma = 0.5f;
constexpr float kMaxSigma = 32.0f;

Status check_settings(const UnsharpSettings& s) {
  if (Status st = ao_detail::check_radius(kPass, s.radius); !st) return st;
  return ao_detail::check_non_negative(kPass, "strength", s.strength);
}

float median_foreground_depth(const Plane<float>& depth) {
  std::vector<float> foreground;
  foreground.reserve(depth.size());
  for (float z : depth) {
    if (ao_detail::is_foreground_depth(z)) foreground.push_back(z);
  }
  if (foreground.empty()) return 0.0f;
  auto middle = foreground.begin() + static_cast<std::ptrdiff_t>(foreground.size() / 2);
  std::nth_element(foreground.begin(), middle, foreground.end());
  return *middle;
}

std::vector<float> gaussian_weights(float sigma) {
  const int taps = static_cast<int>(std::ceil(3.0f * sigma));
  std::vector<float> weights(static_cast<std::size_t>(taps) + 1);
  for (int i = 0; i <= taps; ++i) {
    weights[static_cast<std::size_t>(i)] =
        static_cast<float>(std::exp(-(i * i) / (2.0 * static_cast<double>(sigma * sigma))));
  }
  return weights;
}

}  // namespace

Status compute_unsharp(Context& context, const GBuffer& gbuffer, const Projection& projection,
                       const UnsharpSettings& settings, std::vector<float>& ao) {
  if (Status st = check_settings(settings); !st) return st;
  if (Status st = ao_detail::check_gbuffer(kPass, gbuffer, false); !st) return st;
  if (Status st = ao_detail::check_projection(kPass, gbuffer, projection); !st) return st;
  ao.assign(gbuffer.pixel_count(), 1.0f);
  const float median = median_foreground_depth(gbuffer.depth);
  if (median <= 0.0f) return Status();  // no foreground at all

  const float focal_pixels = 0.5f * static_cast<float>(gbuffer.height) / projection.tan_half_fov_y;
  const float radius_pixels = std::min(settings.radius * focal_pixels / median, 1e6f);
  const float sigma = std::clamp(kSigmaPerRadiusPixel * radius_pixels, kMinSigma, kMaxSigma);
  const std::vector<float> weights = gaussian_weights(sigma);
  const int taps = static_cast<int>(weights.size()) - 1;

  const int width = gbuffer.width;
  const int height = gbuffer.height;
  const auto at = [width](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  };
  const Plane<float>& depth = gbuffer.depth;
  const std::size_t n = gbuffer.pixel_count();
  // m D and m as planes, so both passes are branch-free multiply-adds.
  std::vector<float> masked_depth(n), mask(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool foreground = ao_detail::is_foreground_depth(depth[i]);
    masked_depth[i] = foreground ? depth[i] : 0.0f;
    mask[i] = foreground ? 1.0f : 0.0f;
  }
  // Horizontal pass: G_x * (m D) and G_x * m, off-image taps skipped; one tap offset at a time
  // over the whole row, so the inner loop runs over contiguous memory.
  std::vector<float> sum_x(n, 0.0f), mass_x(n, 0.0f);
  context.pool().parallel_for(static_cast<std::size_t>(height), [&](std::size_t row, int) {
    const std::size_t first = at(0, static_cast<int>(row));
    float* sum = sum_x.data() + first;
    float* mass = mass_x.data() + first;
    const float* depth_row = masked_depth.data() + first;
    const float* mask_row = mask.data() + first;
    for (int offset = -taps; offset <= taps; ++offset) {
      const float w = weights[static_cast<std::size_t>(std::abs(offset))];
      const int lo = std::max(0, -offset);
      const int hi = std::min(width, width - offset);
      for (int x = lo; x < hi; ++x) {
        sum[x] += w * depth_row[x + offset];
        mass[x] += w * mask_row[x + offset];
      }
    }
  });
  // Vertical pass, a whole row at a time (sequential memory), then the mapping.
  const float inv_radius = 1.0f / settings.radius;
  float* out = ao.data();
  context.pool().parallel_for(static_cast<std::size_t>(height), [&](std::size_t row, int) {
    const int y = static_cast<int>(row);
    std::vector<float> sum(static_cast<std::size_t>(width), 0.0f);
    std::vector<float> mass(static_cast<std::size_t>(width), 0.0f);
    const int lo = std::max(0, y - taps);
    const int hi = std::min(height - 1, y + taps);
    for (int ty = lo; ty <= hi; ++ty) {
      const float w = weights[static_cast<std::size_t>(std::abs(ty - y))];
      const float* sum_row = sum_x.data() + at(0, ty);
      const float* mass_row = mass_x.data() + at(0, ty);
      for (std::size_t x = 0; x < sum.size(); ++x) {
        sum[x] += w * sum_row[x];
        mass[x] += w * mass_row[x];
      }
    }
    for (int x = 0; x < width; ++x) {
      const float z = depth[at(x, y)];
      if (!ao_detail::is_foreground_depth(z)) continue;  // stays 1
      // mass > 0: the pixel itself is foreground
      const float blurred = sum[static_cast<std::size_t>(x)] / mass[static_cast<std::size_t>(x)];
      const float darkening = std::clamp((z - blurred) * inv_radius, 0.0f, 1.0f);
      out[at(x, y)] = std::clamp(1.0f - settings.strength * darkening, 0.0f, 1.0f);
    }
  });
  return Status();
}

}  // namespace softao
