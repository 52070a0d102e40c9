// softao — the frame pipeline: transform -> raster -> AO -> blur -> shade, as one library call.
// The `softao` command, the viewer and embedders all render through Renderer::render.
//
// Only what the requested outputs need is computed: no normals resolved when neither AO nor
// shading reads them, no AO pass for --ao none, no shading unless a shaded image is wanted.
// The AO term never depends on which other outputs were requested.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "softao/ao.hpp"
#include "softao/blur.hpp"
#include "softao/camera.hpp"
#include "softao/context.hpp"
#include "softao/gbuffer.hpp"
#include "softao/image.hpp"
#include "softao/rasterizer.hpp"
#include "softao/resample.hpp"
#include "softao/scene.hpp"
#include "softao/shade.hpp"

namespace softao {

// kBaked shows per-vertex AO (Mesh::vertex_ao, e.g. from `softao bake`), interpolated at each
// pixel's visible point; it runs through the RayTracedAo hook (softao::make_embree_baked_ao).
enum class AoMode { kNone, kSsao, kHbao, kUnsharp, kRaytrace, kBaked };

// The resolution the screen-space AO pass and its blur run at (see softao/resample.hpp).
enum class AoResolution { kFull, kHalf, kQuarter };

// 1, 2 or 4: the reduction factor per axis.
int ao_resolution_factor(AoResolution resolution);

struct AoSettings {
  AoMode mode = AoMode::kHbao;
  float radius = 1.0f;  // world units, shared by every mode
  HbaoSettings hbao;    // hbao.radius is overwritten by `radius`
  SsaoSettings ssao;    // likewise
  UnsharpSettings unsharp;
  int raytrace_samples = 64;  // rays per pixel for kRaytrace
  // kHalf / kQuarter run HBAO, SSAO or unsharp masking and the blur on a G-buffer of
  // ceil(W/f) x ceil(H/f) (f = 2 / 4; the nearest pixel of each block), with the blur radius
  // scaled to ceil(radius / f), then upsample to W x H by bilinear x depth-similarity weights.
  // The pass costs ~1/f^2, plus a downsample and an upsample (~3-7 ms each at 1080p, timed in
  // ao_ms); detail narrower than about f pixels is smoothed. Sponza 1080p, HBAO 8x6 + bilateral:
  // AO + blur 4x cheaper at half with MAE 0.0891 (full 0.0894), 12x at quarter with 0.0894.
  // SSAO and unsharp lose accuracy (docs/ao.md). Ray-traced and baked AO ignore it.
  AoResolution resolution = AoResolution::kFull;
};

// What the caller wants back. Depth is always available in the result.
struct FrameOutputs {
  bool shaded = false;
  bool ao = false;
  bool normals = false;
};

struct FrameSettings {
  int width = 1920;
  int height = 1080;
  Camera camera;
  AoSettings ao;
  BlurSettings blur;
  ShadeSettings shade;
  FrameOutputs outputs;
};

struct FrameTimings {
  // transform + bin + raster + resolve; with a reduced AoResolution also the reduced G-buffer,
  // which the rasterizer builds from its visibility buffer (inside the tile tasks when the factor
  // divides both image sides).
  double raster_ms = 0.0;
  // With a reduced AoResolution ao_ms includes the upsample (also given on its own below) and
  // blur_ms is the blur of the reduced buffer.
  double ao_ms = 0.0;
  double blur_ms = 0.0;
  double ao_upsample_ms = 0.0;  // reduced AoResolution only (part of ao_ms)
  double shade_ms = 0.0;
  double frame_ms = 0.0;  // everything from the loaded scene to finished buffers
  RasterStats raster;
};

// Library-owned frame buffers, reused between frames.
struct FrameResult {
  GBuffer gbuffer;
  Projection projection;
  std::vector<float> ao;          // k_A after the blur, width × height (1 with AoMode::kNone)
  std::vector<std::uint8_t> rgb;  // shaded image, 3 bytes per pixel, when outputs.shaded
};

// Hook for the ray-traced reference (implemented by the optional Embree target).
class RayTracedAo {
 public:
  virtual ~RayTracedAo() = default;
  // One-off preparation (BVH build) for `scene`; timed as prepare_ms.
  virtual Status prepare(const Scene& scene) = 0;
  virtual Status compute(const Scene& scene, const Camera& camera, const GBuffer& gbuffer,
                         const Projection& projection, float radius, int samples,
                         std::vector<float>& ao) = 0;
};

class Renderer {
 public:
  explicit Renderer(Context& context);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Required for AoMode::kRaytrace (and kBaked, with a baked-AO implementation); not owned.
  void set_ray_traced_ao(RayTracedAo* raytracer) { raytracer_ = raytracer; }

  // Validates the settings (naming the culprit) and renders one frame into `result`.
  // When `shaded_target` has data, the shaded image is written there (caller-owned) instead of
  // result.rgb.
  Status render(const Scene& scene, const FrameSettings& settings, FrameResult& result,
                FrameTimings& timings, ImageView<std::uint8_t> shaded_target = {});

  Context& context() { return context_; }

 private:
  Context& context_;
  Rasterizer rasterizer_;
  RayTracedAo* raytracer_ = nullptr;
  std::vector<float> blur_scratch_;
  // Reduced-resolution AO (AoResolution != kFull), reused between frames.
  GBuffer reduced_gbuffer_;
  std::vector<float> reduced_ao_;
};

// Settings checks shared by the CLI and the library; messages name the flag.
Status validate(const FrameSettings& settings);

}  // namespace softao
