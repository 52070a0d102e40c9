// softao — separable Gaussian / bilateral blur of the AO term: setup and dispatch.
#include <algorithm>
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
  // exp(-S d^2) = 2^-(d sqrt(S log2 e))^2: the kernel squares one scaled difference per tap.
  p.depth_scale =
      static_cast<float>(std::sqrt(static_cast<double>(p.sharpness) * 1.4426950408889634));
  // sigma = radius / 2: the outermost taps still weigh exp(-2) ~ 0.14.
  const double sigma = 0.5 * s.radius;
  for (int i = 0; i <= s.radius; ++i) {
    p.spatial[i] = static_cast<float>(std::exp(-(i * i) / (2.0 * sigma * sigma)));
  }
  return p;
}

using RowsKernel = void (*)(const blur_detail::KernelParams&, const float*, float*, int, int);
using TileKernel = void (*)(const blur_detail::KernelParams&, const float*, float*, int, int, int,
                            int);

std::size_t blocks(int extent, int block) {
  return static_cast<std::size_t>((extent + block - 1) / block);
}

void run_x_pass(Context& context, const blur_detail::KernelParams& p, RowsKernel kernel,
                const float* in, float* out) {
  using blur_detail::kRowsPerBand;
  context.pool().parallel_for(blocks(p.height, kRowsPerBand), [&](std::size_t band, int) {
    const int y_begin = static_cast<int>(band) * kRowsPerBand;
    kernel(p, in, out, y_begin, std::min(y_begin + kRowsPerBand, p.height));
  });
}

void run_y_pass(Context& context, const blur_detail::KernelParams& p, TileKernel kernel,
                const float* in, float* out) {
  using blur_detail::kTileColumns;
  using blur_detail::kTileRows;
  const std::size_t columns = blocks(p.width, kTileColumns);
  context.pool().parallel_for(columns * blocks(p.height, kTileRows), [&](std::size_t tile, int) {
    const int x_begin = static_cast<int>(tile % columns) * kTileColumns;
    const int y_begin = static_cast<int>(tile / columns) * kTileRows;
    kernel(p, in, out, x_begin, std::min(x_begin + kTileColumns, p.width), y_begin,
           std::min(y_begin + kTileRows, p.height));
  });
}

}  // namespace

Status blur_ao(Context& context, const GBuffer& gbuffer, const BlurSettings& settings,
               std::vector<float>& ao, std::vector<float>& scratch) {
  if (Status st = check_inputs(gbuffer, settings, ao); !st) return st;
  if (settings.mode == BlurMode::kNone || settings.radius == 0 || ao.empty()) return Status();

  const blur_detail::KernelParams params = make_params(gbuffer, settings);
  scratch.resize(ao.size());
  const SimdPath path = context.simd();
  run_x_pass(context, params,
             ao_detail::pick_kernel(path, &blur_scalar::blur_rows_x, &blur_avx2::blur_rows_x,
                                    &blur_avx512::blur_rows_x),
             ao.data(), scratch.data());
  run_y_pass(context, params,
             ao_detail::pick_kernel(path, &blur_scalar::blur_tile_y, &blur_avx2::blur_tile_y,
                                    &blur_avx512::blur_tile_y),
             scratch.data(), ao.data());
  return Status();
}

}  // namespace softao
