// softao — input checks shared by the AO passes and the blur.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pass_inputs_internal.hpp"
#include "softao/context.hpp"
#include "softao/gbuffer.hpp"
#include "softao/status.hpp"

namespace softao::ao_detail {

// The variant of a kernel for the context's SIMD path, picked once per pass.
template <class Kernel>
Kernel pick_kernel(SimdPath path, Kernel scalar, Kernel avx2, Kernel avx512) {
  switch (path) {
    case SimdPath::kAvx512:
      return avx512;
    case SimdPath::kAvx2:
      return avx2;
    case SimdPath::kScalar:
      break;
  }
  return scalar;
}

// Runs a per-row AO kernel, kernel(params, y, out + y * width), over every row on the pool. One
// index per row: the split never depends on the thread count, so neither do the results.
template <class Params>
void run_rows(Context& context, int width, int height,
              void (*kernel)(const Params& params, int y, float* out_row), const Params& params,
              float* out) {
  const auto stride = static_cast<std::size_t>(width);
  context.pool().parallel_for(static_cast<std::size_t>(height), [&](std::size_t row, int) {
    kernel(params, static_cast<int>(row), out + row * stride);
  });
}

inline bool is_foreground_depth(float depth) {
  return std::isfinite(depth) && depth > 0.0f;
}

inline std::string describe(float value) {
  return std::to_string(value);
}

// The G-buffer's depth plane matches its size, the size fits 32-bit sample indices, and (when
// asked) the normal planes are there.
inline Status check_gbuffer(const char* pass, const GBuffer& gbuffer, bool need_normals) {
  const std::string who = std::string(pass) + ": ";
  if (gbuffer.width < 0 || gbuffer.height < 0) {
    return Status::error(who + "G-buffer size " + std::to_string(gbuffer.width) + "x" +
                         std::to_string(gbuffer.height) + " is negative");
  }
  if (gbuffer.pixel_count() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    return Status::error(who + "G-buffer " + std::to_string(gbuffer.width) + "x" +
                         std::to_string(gbuffer.height) + " has more than 2^31-1 pixels");
  }
  if (gbuffer.depth.size() != gbuffer.pixel_count()) {
    return Status::error(who + "G-buffer depth holds " + std::to_string(gbuffer.depth.size()) +
                         " values for " + std::to_string(gbuffer.pixel_count()) + " pixels");
  }
  if (need_normals && gbuffer.pixel_count() > 0 && !gbuffer.has_normals()) {
    return Status::error(who + "G-buffer normals are missing (resolve GBufferChannels::normals)");
  }
  return Status();
}

inline Status check_projection(const char* pass, const GBuffer& gbuffer,
                               const Projection& projection) {
  const std::string who = std::string(pass) + ": ";
  if (projection.width != gbuffer.width || projection.height != gbuffer.height) {
    return Status::error(who + "projection size " + std::to_string(projection.width) + "x" +
                         std::to_string(projection.height) + " differs from the G-buffer's " +
                         std::to_string(gbuffer.width) + "x" + std::to_string(gbuffer.height));
  }
  const auto positive = [](float v) { return std::isfinite(v) && v > 0.0f; };
  if (!positive(projection.tan_half_fov_x) || !positive(projection.tan_half_fov_y)) {
    return Status::error(who + "projection tan_half_fov " + describe(projection.tan_half_fov_x) +
                         ", " + describe(projection.tan_half_fov_y) + " must be finite and > 0");
  }
  return Status();
}

inline Status check_radius(const char* pass, float radius) {
  if (!std::isfinite(radius) || radius <= 0.0f) {
    return Status::error(std::string(pass) + ": radius " + describe(radius) +
                         " must be finite and > 0");
  }
  return Status();
}

inline Status check_non_negative(const char* pass, const char* name, float value) {
  if (!std::isfinite(value) || value < 0.0f) {
    return Status::error(std::string(pass) + ": " + name + " " + describe(value) +
                         " must be finite and >= 0");
  }
  return Status();
}

inline Status check_int_range(const char* pass, const char* name, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    return Status::error(std::string(pass) + ": " + name + " " + std::to_string(value) +
                         " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return Status();
}

// The start shared by the screen-space passes that need normals: G-buffer and projection
// checked, and every pixel of `ao` open (1) until the kernel writes it.
inline Status begin_pass(const char* pass, const GBuffer& gbuffer, const Projection& projection,
                         std::vector<float>& ao) {
  if (Status st = check_gbuffer(pass, gbuffer, true); !st) return st;
  if (Status st = check_projection(pass, gbuffer, projection); !st) return st;
  ao.assign(gbuffer.pixel_count(), 1.0f);
  return Status();
}

// The G-buffer planes and image geometry every kernel reads.
inline PassInputs pass_inputs(const GBuffer& gbuffer, const Projection& projection) {
  PassInputs in;
  in.depth = gbuffer.depth.data();
  in.normal = gbuffer.normal.data();
  in.width = gbuffer.width;
  in.height = gbuffer.height;
  in.two_over_width = 2.0f / static_cast<float>(gbuffer.width);
  in.two_over_height = 2.0f / static_cast<float>(gbuffer.height);
  in.tan_half_fov_x = projection.tan_half_fov_x;
  in.tan_half_fov_y = projection.tan_half_fov_y;
  return in;
}

}  // namespace softao::ao_detail
