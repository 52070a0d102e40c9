// softao — the ray-traced reference AO (Embree 3), the ground truth the screen-space modes are
// measured against. See docs/reference_ao.md.
//
// It estimates CONTRACT.md's k_A exactly: for each covered pixel a primary ray through the pixel
// centre finds the visible point p and its geometric normal n (turned to face the eye); then
// `samples` cosine-weighted rays over the hemisphere of n test for geometry within `radius`;
// k_A = the unoccluded fraction. All geometry occludes, whatever its back-face culling.
//
//   prepare(scene)  builds the BVH once (all instances flattened in world space); timed by the
//                   caller as prepare_ms, not frame time. compute() needs a prepared scene.
//   compute(...)    threads over rows on the Context's pool; each pixel's sample sequence depends
//                   only on its pixel index, so the result is bit-identical for any thread count.
//
// Only available when the build found Embree (SOFTAO_HAVE_EMBREE is defined by the target).
#pragma once
#include <cstdint>
#include <memory>

#include "softao/context.hpp"
#include "softao/frame.hpp"

namespace softao {

// Counts from the last prepare(), for stats and tests.
struct RayTraceSceneInfo {
  std::uint64_t triangles = 0;          // triangles handed to Embree
  std::uint64_t triangles_dropped = 0;  // triangles with a non-finite world vertex, left out
  Bounds bounds;                        // world bounds of the flattened triangles
};

// A reference AO bound to `context` (its thread count sizes the Embree device too). The context
// must outlive the returned object.
std::unique_ptr<RayTracedAo> make_embree_ao(Context& context);

// The counts of `ao`'s last successful prepare(); `ao` must come from make_embree_ao.
RayTraceSceneInfo ray_trace_scene_info(const RayTracedAo& ao);

// The self-intersection offset used for a hemisphere ray from a point at `eye_distance` from the
// eye in a scene whose bounds have half-diagonal `scene_radius` (documented in reference_ao.md).
double ray_trace_offset(double eye_distance, double scene_radius);

}  // namespace softao
