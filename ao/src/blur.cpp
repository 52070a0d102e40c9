// softao — separable Gaussian / bilateral blur of the AO term: setup and dispatch.
#include <cmath>

#include "ao_common_internal.hpp"
#include "blur_internal.hpp"
#include "softao/blur.hpp"

namespace softao {
namespace {

constexpr const char* kPass = "blur";

Status check_inputs(const GBuffer& gbuffer, const BlurSettings& s, const std::vector<float>& ao) {
  if (s.mode != BlurMode::kNone && s.mode != BlurMode::kGaussian &&
      s.mode != BlurMode::kBilateral) {
    return Status::error(std::string(kPass) + ": mode " + std::to_string(static_cast<int>(s.mode)) +
                         " is unknown");
  }
  if (Status st = ao_detail::check_int_range(kPass, "radius", s.radius, 0, blur_detail::kMaxRadius);
      !st) {
    return st;
  }
  if (Status st = ao_detail::check_non_negative(kPass, "sharpness", s.sharpness); !st) return st;
  if (Status st = ao_detail::check_gbuffer(kPass, gbuffer, false); !st) return st;
  if (ao.size() != gbuffer.pixel_count()) {
    return Status::error(std::string(kPass) + ": AO buffer holds " + std::to_string(ao.size()) +
                         " values for " + std::to_string(gbuffer.pixel_count()) + " pixels");
  }
  return Status();
}

blur_detail::KernelParams make_params(const GBuffer& gbuffer, const BlurSettings& s) {
  blur_detail::KernelParams p;
  p.depth = gbuffer.depth.data();
  p.width = gbuffer.width;
  p.height = gbuffer.height;
  p.radius = s.radius;
  p.sharpness = s.mode == BlurMode::kBilateral ? s.sharpness : 0.0f;
  // sigma = radius / 2: the outermost taps still weigh exp(-2) ~ 0.14.
  const double sigma = 0.5 * s.radius;
  for (int i = 0; i <= s.radius; ++i) {
    p.spatial[i] = static_cast<float>(std::exp(-(i * i) / (2.0 * sigma * sigma)));
  }
  return p;
}

using RowKernel = void (*)(const blur_detail::KernelParams&, const float*, float*, int);

void run_pass(Context& context, const blur_detail::KernelParams& params, RowKernel kernel,
              const float* in, float* out) {
  context.pool().parallel_for(
      static_cast<std::size_t>(params.height),
      [&](std::size_t row, int /*worker*/) { kernel(params, in, out, static_cast<int>(row)); });
}

}  // namespace

Status blur_ao(Context& context, const GBuffer& gbuffer, const BlurSettings& settings,
               std::vector<float>& ao, std::vector<float>& scratch) {
  if (Status st = check_inputs(gbuffer, settings, ao); !st) return st;
  if (settings.mode == BlurMode::kNone || settings.radius == 0 || ao.empty()) return Status();

  const blur_detail::KernelParams params = make_params(gbuffer, settings);
  scratch.resize(ao.size());
  const bool avx2 = context.simd() == SimdPath::kAvx2;
  const RowKernel row_x = avx2 ? &blur_avx2::blur_row_x : &blur_scalar::blur_row_x;
  const RowKernel row_y = avx2 ? &blur_avx2::blur_row_y : &blur_scalar::blur_row_y;
  run_pass(context, params, row_x, ao.data(), scratch.data());
  run_pass(context, params, row_y, scratch.data(), ao.data());
  return Status();
}

}  // namespace softao
