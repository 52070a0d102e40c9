// softao — per-vertex ambient occlusion with Embree 3: baking it (`softao bake`) and showing it
// (`--ao baked`). See docs/sweep.md ("Baking").
//
//   bake_vertex_ao()        for every vertex of every instance, k_A by cosine-weighted hemisphere
//                           rays (the reference estimator of raytrace.hpp, at a vertex instead of
//                           a pixel); returns a scene with one world-space mesh per instance.
//   make_embree_baked_ao()  a RayTracedAo for AoMode::kBaked: each pixel's primary ray finds the
//                           visible triangle and its barycentrics, and k_A is the vertex AO
//                           interpolated there (exact on the triangle, so perspective-correct).
//
// Only available when the build found Embree (SOFTAO_HAVE_EMBREE is defined by the target).
#pragma once
#include <cstdint>
#include <functional>
#include <memory>

#include "softao/context.hpp"
#include "softao/frame.hpp"
#include "softao/scene.hpp"

namespace softao {

struct BakeSettings {
  float radius = 1.0f;  // world units, > 0: occluders farther than this do not count
  int samples = 256;    // [1, 65536] rays per vertex
};

// Called on the calling thread between batches: vertices done so far of `total`.
using BakeProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;

struct BakeInfo {
  std::uint64_t vertices = 0;  // vertices baked (over instances)
  std::uint64_t rays = 0;      // hemisphere rays cast
  std::uint64_t isolated = 0;  // vertices no triangle uses (given k_A = 1, no rays)
  double build_ms = 0.0;       // BVH build
};

// Bakes `scene` (which must validate) into `out`: out.instances[i] draws out.meshes[i], the
// world-space copy of instance i's mesh (identity transform; winding flipped for mirrored
// instances so front faces stay front), with vertex_ao filled. Materials and cameras are copied.
//
// Per vertex: n = the area-weighted sum of the world-space face normals of the triangles using
// it (their front sides); the rays start slightly above the vertex along n and nudged towards
// the interior of those triangles (so that walls meeting at a concave corner are hit, and a
// convex corner does not start inside its own solid). Each vertex's sample sequence depends only
// on its global index, so the result is bit-identical for any thread count.
Status bake_vertex_ao(Context& context, const Scene& scene, const BakeSettings& settings,
                      const BakeProgress& progress, Scene& out, BakeInfo* info = nullptr);

// The `--ao baked` pass bound to `context` (which must outlive it). prepare() fails when no mesh
// carries vertex_ao, or one has a vertex_ao of the wrong length; meshes without it show k_A = 1.
std::unique_ptr<RayTracedAo> make_embree_baked_ao(Context& context);

}  // namespace softao
