// softao — the tile-binned rasterizer: scene + camera -> G-buffer.
//
// Pipeline per frame, every stage on the Context's thread pool:
//   1. transform  — per instance, view × world composed in double, vertices to view space (float)
//   2. setup/bin  — per fixed-size chunk of triangles (the split never depends on the thread
//                   count): near/far and guard-band clipping, back-face culling, snapping to
//                   8-bit sub-pixel fixed point, then binning into 64×64 tiles
//   3. raster     — per tile: its pieces nearest first (hierarchical Z then hides what lies
//                   behind), 8×8 blocks with trivial accept/reject, 8-pixel rows with exact
//                   integer edge functions (top-left rule) and an early reverse depth test on 1/w
//   4. resolve    — per tile, right after its raster step while it is in cache: linear depth,
//                   and only the requested channels (normals, materials); on request, after
//                   the frame, also a reduced G-buffer for half/quarter-resolution passes
// Results are bit-identical for any thread count and for the scalar and AVX2 paths.
#pragma once
#include <cstdint>
#include <memory>

#include "softao/camera.hpp"
#include "softao/context.hpp"
#include "softao/gbuffer.hpp"
#include "softao/scene.hpp"

namespace softao {

// Largest image side accepted (the fixed-point guard band is sized for it).
inline constexpr int kMaxImageSide = 16384;

struct RasterStats {
  std::uint64_t triangles_in = 0;          // triangles submitted (over instances)
  std::uint64_t triangles_rasterized = 0;  // binned pieces after culling and clipping
  std::uint64_t triangles_dropped = 0;     // degenerate or non-finite
  std::uint64_t triangles_culled = 0;      // back-facing or outside the view
  std::uint64_t tile_pieces = 0;           // (piece, tile) pairs binned
  std::uint64_t tile_pieces_hidden = 0;    // of those, skipped whole by the hierarchical Z
  std::uint64_t tiles_nearest_first = 0;   // tiles whose pieces overlapped enough to be sorted
  double transform_ms = 0.0;
  double bin_ms = 0.0;      // setup + clipping + binning
  double raster_ms = 0.0;   // tile rasterization, each tile's resolve included
  double resolve_ms = 0.0;  // sizing the G-buffer planes the tiles resolve into
  double total_ms() const { return transform_ms + bin_ms + raster_ms + resolve_ms; }
};

Projection make_projection(const Camera& camera, int width, int height);

class Rasterizer {
 public:
  explicit Rasterizer(Context& context);
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  // Renders `scene` from `camera` into `out` (resized as needed; buffers are reused between
  // frames). Fails for a bad size or camera, naming it.
  // With channels.reduced_factor > 1 it also fills `reduced` as resolve_reduced would (inside the
  // tile tasks, while each tile is in cache, when the factor is 2 or 4 and divides both sides).
  Status render(const Scene& scene, const Camera& camera, int width, int height,
                const GBufferChannels& channels, GBuffer& out, RasterStats& stats,
                GBuffer* reduced = nullptr);

  // The reduced G-buffer (see gbuffer.hpp) of the frame last rendered, taken straight from the
  // visibility buffer: per factor × factor block the nearest foreground pixel's depth and, with
  // `with_normals`, its face normal, bit-identical to reducing the full G-buffer (ao's
  // downsample_gbuffer) but without resolving full-resolution normals for it. Materials and
  // fragments stay empty. factor in [1, 8]; fails before any render().
  Status resolve_reduced(int factor, bool with_normals, GBuffer& reduced);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softao
