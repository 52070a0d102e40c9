// softao — what every screen-space AO kernel reads: the G-buffer planes and the image
// geometry. Each pass's KernelParams extends it. Only data here: this header is compiled into
// the per-ISA kernel translation units, where an inline function could be emitted with AVX
// instructions and picked by the linker for the scalar build too.
#pragma once
#include <cstdint>

#include "softao/gbuffer.hpp"

namespace softao::ao_detail {

struct PassInputs {
  const float* depth = nullptr;           // linear depth, 0 / non-finite / negative = background
  const std::uint32_t* normal = nullptr;  // view-space face normal codes (softao/gbuffer.hpp)
  int width = 0;
  int height = 0;
  float two_over_width = 0.0f;   // 2 / W: pixel centre to NDC x
  float two_over_height = 0.0f;  // 2 / H
  float tan_half_fov_x = 1.0f;
  float tan_half_fov_y = 1.0f;
};

}  // namespace softao::ao_detail
