// softao — reduced-resolution AO: shrink the G-buffer, run a pass on it, and upsample the AO
// term back with a depth-aware (joint bilateral) filter. Renderer::render runs these for
// AoSettings::resolution != kFull (taking the reduced G-buffer straight from the rasterizer's
// visibility buffer, Rasterizer::resolve_reduced); they are public for tests and embedders with
// their own G-buffers. The reduction's geometry (reduced_extent, reduced_block_begin) is in
// softao/gbuffer.hpp.
#pragma once
#include <vector>

#include "softao/context.hpp"
#include "softao/gbuffer.hpp"

namespace softao {

// The projection of the reduced image: the same frustum at the reduced size.
Projection reduced_projection(const Projection& full, int reduced_width, int reduced_height);

// One representative full-resolution pixel per block: the nearest foreground one (smallest
// depth; ties go to the first in scan order), so a thin occluder anywhere in the block survives
// and depth and normal always come from the same real pixel. Background (0, NaN, Inf,
// negative) is chosen only when the whole block is background. Normals are copied when
// `with_normals` (the full G-buffer must have them). factor in [1, 8].
Status downsample_gbuffer(Context& context, const GBuffer& full, int factor, bool with_normals,
                          GBuffer& reduced);

// The upsample's relative depth tolerance for a reduction by `factor`: kUpsampleFootprints times
// the relative depth change of a 45-degree surface across one reduced pixel, 2 f tan_half_fov_y
// / H (so full bilinear support up to ~70 degrees), at most kUpsampleMaxTolerance so a depth
// jump of more than 10 % never blends, whatever the image size. 0.0062 at 1080p, fov 45, f = 2.
inline constexpr double kUpsampleFootprints = 4.0;
inline constexpr float kUpsampleMaxTolerance = 0.1f;
float upsample_depth_tolerance(const Projection& full, int factor);

// Full-resolution AO from `reduced_ao` (one value per pixel of `reduced`, the output of
// downsample_gbuffer on `full`). Per full-resolution pixel with depth z, the four reduced pixels
// around its centre get the bilinear weight times the depth weight
//   (1 - t^2)^2 for t = |z_i - z| / (tolerance * z) < 1, else 0,
// normalised. When the weights sum to (nearly) 0 (the pixel lies across a depth jump from all
// four, e.g. within f/2 pixels outside a silhouette) the value of the reduced sample nearest in
// depth among the 4x4 around it is taken, and 1 when all of those are background. Background pixels
// get 1; values are in [0, 1]. Threaded over rows (bit-identical for any thread count); scalar and
// AVX2 agree.
Status upsample_ao(Context& context, const GBuffer& reduced, const std::vector<float>& reduced_ao,
                   const GBuffer& full, std::vector<float>& ao, float tolerance);

}  // namespace softao
