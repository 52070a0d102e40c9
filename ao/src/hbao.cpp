// softao — horizon-based ambient occlusion (Bavoil & Sainz 2008): setup and dispatch.
#include <cmath>
#include <numbers>

#include "ao_common_internal.hpp"
#include "hbao_internal.hpp"
#include "softao/ao.hpp"

namespace softao {
namespace {

constexpr const char* kPass = "hbao";

Status check_settings(const HbaoSettings& s) {
  if (Status st = ao_detail::check_radius(kPass, s.radius); !st) return st;
  if (Status st = ao_detail::check_int_range(kPass, "directions", s.directions, 1,
                                             hbao_detail::kMaxDirections);
      !st) {
    return st;
  }
  if (Status st = ao_detail::check_int_range(kPass, "steps", s.steps, 1, 64); !st) return st;
  if (!std::isfinite(s.angle_bias) || s.angle_bias < 0.0f ||
      s.angle_bias >= std::numbers::pi_v<float> / 2) {
    return Status::error(std::string(kPass) + ": angle_bias " + ao_detail::describe(s.angle_bias) +
                         " is outside [0, pi/2)");
  }
  if (Status st = ao_detail::check_non_negative(kPass, "attenuation", s.attenuation); !st) {
    return st;
  }
  return ao_detail::check_non_negative(kPass, "contrast", s.contrast);
}

void fill_noise(hbao_detail::KernelParams& p) {
  const double two_pi = 2.0 * std::numbers::pi;
  for (int tile_y = 0; tile_y < noise::kTileSize; ++tile_y) {
    for (int lane = 0; lane < noise::kMaxLanes; ++lane) {
      const int i = noise::tile_index(lane, tile_y);
      const auto k = static_cast<std::uint32_t>(2 * i);
      const double phi = static_cast<double>(noise::uniform(k)) * two_pi / p.directions;
      p.noise_cos[tile_y][lane] = static_cast<float>(std::cos(phi));
      p.noise_sin[tile_y][lane] = static_cast<float>(std::sin(phi));
      p.noise_jitter[tile_y][lane] = noise::uniform(k + 1);
    }
  }
}

hbao_detail::KernelParams make_params(const GBuffer& gbuffer, const Projection& projection,
                                      const HbaoSettings& s) {
  hbao_detail::KernelParams p;
  static_cast<ao_detail::PassInputs&>(p) = ao_detail::pass_inputs(gbuffer, projection);
  const auto w = static_cast<float>(gbuffer.width);
  const auto h = static_cast<float>(gbuffer.height);
  p.ray_step_x = 2.0f * projection.tan_half_fov_x / w;
  p.ray_step_y = -2.0f * projection.tan_half_fov_y / h;  // image y runs down, view y up
  p.ray_origin_x = (0.5f * p.two_over_width - 1.0f) * projection.tan_half_fov_x;
  p.ray_origin_y = (1.0f - 0.5f * p.two_over_height) * projection.tan_half_fov_y;
  p.focal_pixels = 0.5f * h / projection.tan_half_fov_y;
  p.radius = s.radius;
  p.radius_squared = s.radius * s.radius;
  p.inv_radius_squared = 1.0f / p.radius_squared;
  p.sin_bias = std::sin(s.angle_bias);
  p.cos_bias = std::cos(s.angle_bias);
  p.scale = s.contrast * s.attenuation / static_cast<float>(s.directions);
  p.directions = s.directions;
  p.steps = s.steps;
  for (int d = 0; d < s.directions; ++d) {
    const double angle = 2.0 * std::numbers::pi * d / s.directions;
    p.direction_cos[d] = static_cast<float>(std::cos(angle));
    p.direction_sin[d] = static_cast<float>(std::sin(angle));
  }
  fill_noise(p);
  return p;
}

}  // namespace

Status compute_hbao(Context& context, const GBuffer& gbuffer, const Projection& projection,
                    const HbaoSettings& settings, std::vector<float>& ao) {
  if (Status st = check_settings(settings); !st) return st;
  if (Status st = ao_detail::begin_pass(kPass, gbuffer, projection, ao); !st) return st;
  if (gbuffer.pixel_count() == 0) return Status();

  const hbao_detail::KernelParams params = make_params(gbuffer, projection, settings);
  const auto kernel = ao_detail::pick_kernel(context.simd(), &hbao_scalar::hbao_row,
                                             &hbao_avx2::hbao_row, &hbao_avx512::hbao_row);
  ao_detail::run_rows(context, gbuffer.width, gbuffer.height, kernel, params, ao.data());
  return Status();
}

}  // namespace softao
