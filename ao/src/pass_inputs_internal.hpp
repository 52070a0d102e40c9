// softao — what every screen-space AO kernel reads: the G-buffer planes and the image
// geometry. Each pass's KernelParams extends it. Only data here: this header is compiled into
// the per-ISA kernel translation units, where an inline function could be emitted with AVX
// instructions and picked by the linker for the scalar build too.
#pragma once

namespace softao::ao_detail {

struct PassInputs {
  const float* depth = nullptr;     // linear depth, 0 / non-finite / negative = background
  const float* normal_x = nullptr;  // view-space face normal, planar
  const float* normal_y = nullptr;
  const float* normal_z = nullptr;
  int width = 0;
  int height = 0;
  float two_over_width = 0.0f;   // 2 / W: pixel centre to NDC x
  float two_over_height = 0.0f;  // 2 / H
  float tan_half_fov_x = 1.0f;
  float tan_half_fov_y = 1.0f;
};

}  // namespace softao::ao_detail
