// softao — the reduced G-buffer for half- and quarter-resolution AO: one representative
// full-resolution pixel per block (see softao/resample.hpp). Checks, block tables and dispatch;
// the per-row kernel is downsample_kernel.inl.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "ao_common_internal.hpp"
#include "downsample_internal.hpp"
#include "softao/resample.hpp"

namespace softao {
namespace {

constexpr const char* kPass = "downsample";
constexpr int kMaxFactor = 8;

}  // namespace

Projection reduced_projection(const Projection& full, int reduced_width, int reduced_height) {
  Projection p = full;  // the same frustum: tan_half_fov_x/y, near and far
  p.width = reduced_width;
  p.height = reduced_height;
  return p;
}

Status downsample_gbuffer(Context& context, const GBuffer& full, int factor, bool with_normals,
                          GBuffer& reduced) {
  if (Status st = ao_detail::check_int_range(kPass, "factor", factor, 1, kMaxFactor); !st) {
    return st;
  }
  if (Status st = ao_detail::check_gbuffer(kPass, full, with_normals); !st) return st;
  resize_reduced_gbuffer(full.width, full.height, factor, with_normals, reduced);
  const int width = reduced.width, height = reduced.height;
  if (reduced.pixel_count() == 0) return Status();

  std::vector<int> columns;
  const bool aligned = reduced_block_table(full.width, width, factor, columns);
  downsample_detail::KernelParams params;
  params.depth = full.depth.data();
  params.out_depth = reduced.depth.data();
  if (with_normals) {
    params.normal = full.normal.data();
    params.out_normal = reduced.normal.data();
  }
  params.full_width = full.width;
  params.width = width;
  params.factor = factor;
  params.columns = columns.data();
  params.aligned_columns = aligned;
  const auto kernel =
      ao_detail::pick_kernel(context.simd(), &downsample_scalar::downsample_row,
                             &downsample_avx2::downsample_row, &downsample_avx512::downsample_row);
  // One index per reduced row: the split never depends on the thread count.
  context.pool().parallel_for(static_cast<std::size_t>(height), [&](std::size_t row, int) {
    const int y = static_cast<int>(row);
    kernel(params, y, reduced_block_begin(y, full.height, height),
           reduced_block_begin(y + 1, full.height, height));
  });
  return Status();
}

float upsample_depth_tolerance(const Projection& full, int factor) {
  // Relative depth change per full-resolution pixel on a surface at 45 degrees to the eye ray.
  const double pixel = 2.0 * static_cast<double>(full.tan_half_fov_y) / std::max(full.height, 1);
  const double tolerance = kUpsampleFootprints * factor * pixel;
  return static_cast<float>(
      std::clamp(tolerance, 1e-6, static_cast<double>(kUpsampleMaxTolerance)));
}

}  // namespace softao
