// softao — depth-aware upsample of a reduced-resolution AO term: checks and dispatch.
#include <algorithm>
#include <cmath>
#include <string>

#include "ao_common_internal.hpp"
#include "softao/resample.hpp"
#include "upsample_internal.hpp"

namespace softao {
namespace {

constexpr const char* kPass = "upsample";

Status check_inputs(const GBuffer& reduced, const std::vector<float>& reduced_ao,
                    const GBuffer& full, float tolerance) {
  if (Status st = ao_detail::check_gbuffer(kPass, full, false); !st) return st;
  if (Status st = ao_detail::check_gbuffer(kPass, reduced, false); !st) return st;
  if (!(tolerance > 0.0f) || !std::isfinite(tolerance)) {
    return Status::error(std::string(kPass) + ": tolerance " + ao_detail::describe(tolerance) +
                         " must be finite and > 0");
  }
  const bool empty_pair = full.pixel_count() == 0 && reduced.pixel_count() == 0;
  if (!empty_pair && (reduced.width < 1 || reduced.height < 1 || reduced.width > full.width ||
                      reduced.height > full.height)) {
    return Status::error(std::string(kPass) + ": reduced size " + std::to_string(reduced.width) +
                         "x" + std::to_string(reduced.height) + " does not fit the full size " +
                         std::to_string(full.width) + "x" + std::to_string(full.height));
  }
  if (reduced_ao.size() != reduced.pixel_count()) {
    return Status::error(std::string(kPass) + ": reduced AO holds " +
                         std::to_string(reduced_ao.size()) + " values for " +
                         std::to_string(reduced.pixel_count()) + " pixels");
  }
  return Status();
}

}  // namespace

Status upsample_ao(Context& context, const GBuffer& reduced, const std::vector<float>& reduced_ao,
                   const GBuffer& full, std::vector<float>& ao, float tolerance) {
  if (Status st = check_inputs(reduced, reduced_ao, full, tolerance); !st) return st;
  ao.resize(full.pixel_count());
  if (full.pixel_count() == 0) return Status();

  upsample_detail::KernelParams params;
  params.depth = full.depth.data();
  params.reduced_depth = reduced.depth.data();
  params.reduced_ao = reduced_ao.data();
  params.width = full.width;
  params.height = full.height;
  const int pad = upsample_detail::kPadLanes;
  params.padded_width = (full.width + pad - 1) / pad * pad;
  params.reduced_width = reduced.width;
  params.reduced_height = reduced.height;
  params.scale_y = static_cast<float>(reduced.height) / static_cast<float>(full.height);
  params.inv_tolerance = 1.0f / tolerance;

  // Per column, once: reduced u = (x + 0.5) * scale - 0.5 puts reduced centre X at u = X.
  const auto padded = static_cast<std::size_t>(params.padded_width);
  std::vector<int> left(padded), right(padded);
  std::vector<float> fx(padded);
  const float scale_x = static_cast<float>(reduced.width) / static_cast<float>(full.width);
  const int last = reduced.width - 1;
  for (std::size_t x = 0; x < padded; ++x) {
    const float u = (static_cast<float>(x) + 0.5f) * scale_x - 0.5f;
    const float u0 = std::floor(u);
    const int column = static_cast<int>(u0);
    left[x] = std::clamp(column, 0, last);
    right[x] = std::clamp(column + 1, 0, last);
    fx[x] = u - u0;
  }
  params.column_left = left.data();
  params.column_right = right.data();
  params.column_fx = fx.data();

  const auto kernel =
      ao_detail::pick_kernel(context.simd(), &upsample_scalar::upsample_rows,
                             &upsample_avx2::upsample_rows, &upsample_avx512::upsample_rows);
  const std::size_t per_worker = upsample_detail::scratch_floats(params);
  std::vector<float> scratch(per_worker * static_cast<std::size_t>(context.threads()));
  float* out = ao.data();
  const int band = upsample_detail::kRowsPerBand;
  // Fixed bands of rows: the split, and so the result, never depends on the thread count.
  context.pool().parallel_for(static_cast<std::size_t>((full.height + band - 1) / band),
                              [&](std::size_t index, int worker) {
                                const int y_begin = static_cast<int>(index) * band;
                                kernel(
                                    params, y_begin, std::min(y_begin + band, full.height), out,
                                    scratch.data() + per_worker * static_cast<std::size_t>(worker));
                              });
  return Status();
}

}  // namespace softao
