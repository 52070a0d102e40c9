// softao — normal-oriented hemisphere SSAO (Crytek / Mittring, Chapman): setup and dispatch.
#include <cmath>
#include <numbers>

#include "ao_common_internal.hpp"
#include "softao/ao.hpp"
#include "ssao_internal.hpp"

namespace softao {
namespace {

constexpr const char* kPass = "ssao";
// Automatic constant bias as a fraction of R: small enough not to hide real creases, large
// enough to absorb float error in the reconstructed positions.
constexpr float kAutoBiasPerRadius = 1.0f / 40.0f;

Status check_settings(const SsaoSettings& s) {
  if (Status st = ao_detail::check_radius(kPass, s.radius); !st) return st;
  if (Status st =
          ao_detail::check_int_range(kPass, "samples", s.samples, 1, ssao_detail::kMaxSamples);
      !st) {
    return st;
  }
  if (Status st = ao_detail::check_non_negative(kPass, "bias", s.bias); !st) return st;
  if (Status st = ao_detail::check_non_negative(kPass, "slope_bias", s.slope_bias); !st) return st;
  return ao_detail::check_non_negative(kPass, "contrast", s.contrast);
}

// Kernel point i of n: a cosine-weighted hemisphere direction from the Halton (2, 3) point i+1
// (the cosine weight makes the occluded fraction estimate the (n.w)-weighted integral of the
// contract), at length lerp(0.1, 1, (i/n)^2) so more points lie near P (Chapman).
void fill_kernel(ssao_detail::KernelParams& p) {
  const int n = p.samples;
  for (int i = 0; i < n; ++i) {
    const double u1 =
        static_cast<double>(noise::radical_inverse(static_cast<std::uint32_t>(i + 1), 2));
    const double u2 =
        static_cast<double>(noise::radical_inverse(static_cast<std::uint32_t>(i + 1), 3));
    const double sin_polar = std::sqrt(u1);
    const double azimuth = 2.0 * std::numbers::pi * u2;
    const double t = static_cast<double>(i) / n;
    const double length = 0.1 + 0.9 * t * t;
    p.kernel_x[i] = static_cast<float>(length * sin_polar * std::cos(azimuth));
    p.kernel_y[i] = static_cast<float>(length * sin_polar * std::sin(azimuth));
    p.kernel_z[i] = static_cast<float>(length * std::sqrt(1.0 - u1));
  }
}

// 4x4 tile of rotation vectors around the normal; hash streams 64.. keep them independent of
// HBAO's (0..31).
void fill_noise(ssao_detail::KernelParams& p) {
  for (int tile_y = 0; tile_y < noise::kTileSize; ++tile_y) {
    for (int lane = 0; lane < noise::kMaxLanes; ++lane) {
      const auto i = static_cast<std::uint32_t>(noise::tile_index(lane, tile_y));
      const double angle = 2.0 * std::numbers::pi * static_cast<double>(noise::uniform(64 + i));
      p.noise_cos[tile_y][lane] = static_cast<float>(std::cos(angle));
      p.noise_sin[tile_y][lane] = static_cast<float>(std::sin(angle));
    }
  }
}

ssao_detail::KernelParams make_params(const GBuffer& gbuffer, const Projection& projection,
                                      const SsaoSettings& s) {
  ssao_detail::KernelParams p;
  static_cast<ao_detail::PassInputs&>(p) = ao_detail::pass_inputs(gbuffer, projection);
  const auto w = static_cast<float>(gbuffer.width);
  const auto h = static_cast<float>(gbuffer.height);
  p.half_width = 0.5f * w;
  p.half_height = 0.5f * h;
  p.pixel_size_at_depth1 = 2.0f * projection.tan_half_fov_y / h;
  p.radius = s.radius;
  p.constant_bias = s.bias > 0.0f ? s.bias : s.radius * kAutoBiasPerRadius;
  p.slope_bias = s.slope_bias;
  p.scale = s.contrast / static_cast<float>(s.samples);
  p.samples = s.samples;
  fill_kernel(p);
  fill_noise(p);
  return p;
}

}  // namespace

Status compute_ssao(Context& context, const GBuffer& gbuffer, const Projection& projection,
                    const SsaoSettings& settings, std::vector<float>& ao) {
  if (Status st = check_settings(settings); !st) return st;
  if (Status st = ao_detail::begin_pass(kPass, gbuffer, projection, ao); !st) return st;
  if (gbuffer.pixel_count() == 0) return Status();

  const ssao_detail::KernelParams params = make_params(gbuffer, projection, settings);
  const auto kernel = ao_detail::pick_kernel(context.simd(), &ssao_scalar::ssao_row,
                                             &ssao_avx2::ssao_row, &ssao_avx512::ssao_row);
  ao_detail::run_rows(context, gbuffer.width, gbuffer.height, kernel, params, ao.data());
  return Status();
}

}  // namespace softao
