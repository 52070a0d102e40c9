// softao — the reduced G-buffer for half- and quarter-resolution AO: one representative
// full-resolution pixel per block (see softao/resample.hpp). Plain scalar code: it reads each
// full-resolution depth once, a few percent of the cost of the AO pass it feeds.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "ao_common_internal.hpp"
#include "softao/resample.hpp"

namespace softao {
namespace {

constexpr const char* kPass = "downsample";
constexpr int kMaxFactor = 8;

}  // namespace

int reduced_extent(int extent, int factor) {
  if (extent <= 0 || factor <= 0) return 0;
  return (extent + factor - 1) / factor;
}

int reduced_block_begin(int index, int full_extent, int reduced_extent) {
  // Smallest x with x + 0.5 >= index * full / reduced, i.e. ceil((2 index full - reduced) /
  // (2 reduced)), in 64-bit integers (exact for every image size).
  const std::int64_t numerator = 2 * std::int64_t{index} * full_extent - reduced_extent;
  const std::int64_t denominator = 2 * std::int64_t{reduced_extent};
  if (numerator <= 0) return 0;  // only index 0: -reduced / (2 reduced) rounds up to 0
  return static_cast<int>((numerator + denominator - 1) / denominator);
}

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
  const int width = reduced_extent(full.width, factor);
  const int height = reduced_extent(full.height, factor);
  reduced.width = width;
  reduced.height = height;
  const std::size_t count = reduced.pixel_count();
  reduced.depth.resize(count);
  if (with_normals) {
    reduced.normal_x.resize(count);
    reduced.normal_y.resize(count);
    reduced.normal_z.resize(count);
  } else {
    reduced.normal_x.clear();
    reduced.normal_y.clear();
    reduced.normal_z.clear();
  }
  reduced.material.clear();
  reduced.fragments.clear();
  if (count == 0) return Status();

  std::vector<int> columns(static_cast<std::size_t>(width) + 1);
  for (int x = 0; x <= width; ++x) columns[x] = reduced_block_begin(x, full.width, width);
  const auto full_width = static_cast<std::size_t>(full.width);
  const auto out_width = static_cast<std::size_t>(width);
  // One index per reduced row: the split never depends on the thread count.
  context.pool().parallel_for(
      static_cast<std::size_t>(height), [&](std::size_t out_row, int /*worker*/) {
        const int y = static_cast<int>(out_row);
        const int y_begin = reduced_block_begin(y, full.height, height);
        const int y_end = reduced_block_begin(y + 1, full.height, height);
        for (int x = 0; x < width; ++x) {
          // The nearest foreground pixel; strict < keeps the first in scan order on ties.
          float nearest = std::numeric_limits<float>::infinity();
          std::size_t chosen = 0;
          bool found = false;
          for (int fy = y_begin; fy < y_end; ++fy) {
            const std::size_t row = static_cast<std::size_t>(fy) * full_width;
            for (int fx = columns[x]; fx < columns[x + 1]; ++fx) {
              const float z = full.depth[row + static_cast<std::size_t>(fx)];
              if (ao_detail::is_foreground_depth(z) && z < nearest) {
                nearest = z;
                chosen = row + static_cast<std::size_t>(fx);
                found = true;
              }
            }
          }
          const std::size_t o = out_row * out_width + static_cast<std::size_t>(x);
          reduced.depth[o] = found ? nearest : 0.0f;
          if (with_normals) {
            reduced.normal_x[o] = found ? full.normal_x[chosen] : 0.0f;
            reduced.normal_y[o] = found ? full.normal_y[chosen] : 0.0f;
            reduced.normal_z[o] = found ? full.normal_z[chosen] : 0.0f;
          }
        }
      });
  return Status();
}

float upsample_depth_tolerance(const Projection& full, int factor) {
  // Relative depth change per full-resolution pixel on a surface at 45 degrees to the eye ray.
  const double pixel = 2.0 * double{full.tan_half_fov_y} / std::max(full.height, 1);
  const double tolerance = kUpsampleFootprints * factor * pixel;
  return static_cast<float>(std::clamp(tolerance, 1e-6, double{kUpsampleMaxTolerance}));
}

}  // namespace softao
