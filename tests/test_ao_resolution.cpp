// Half- and quarter-resolution AO (AoSettings::resolution): the reduced G-buffer geometry, the
// depth-aware upsample, and the whole Renderer pipeline on scenes built in code: a facing plane
// stays open, box-on-floor and Cornell results stay close to full resolution, occlusion does not
// bleed across a silhouette, odd sizes and broken depth stay in [0, 1], and the SIMD paths and
// thread counts agree. Also the --ao-resolution flag of the CLI.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "softao/ao.hpp"
#include "softao/blur.hpp"
#include "softao/frame.hpp"
#include "softao/rasterizer.hpp"
#include "softao/resample.hpp"
#include "test_util.hpp"

namespace softao {
namespace {

using test::same_bits;

constexpr AoResolution kReduced[] = {AoResolution::kHalf, AoResolution::kQuarter};

// A double-sided quad p0 p1 p2 p3 (in order around its edge) as two triangles of one mesh.
void add_quad(Scene& scene, glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 p3) {
  if (scene.materials.empty()) {
    Material material;
    material.double_sided = true;
    scene.materials.push_back(material);
  }
  Mesh mesh;
  mesh.positions = {p0, p1, p2, p3};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  scene.meshes.push_back(mesh);
  scene.instances.push_back({static_cast<std::uint32_t>(scene.meshes.size() - 1), glm::dmat4(1.0)});
}

// An axis-aligned box from its min and max corners (six quads).
void add_box(Scene& scene, glm::vec3 lo, glm::vec3 hi) {
  add_quad(scene, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z});
  add_quad(scene, {lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, lo.y, lo.z});
  add_quad(scene, {lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {lo.x, hi.y, lo.z});
  add_quad(scene, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z});
  add_quad(scene, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z});
  add_quad(scene, {lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z});
}

FrameSettings frame_settings(int width, int height, const Camera& camera, AoMode mode, float radius,
                             AoResolution resolution) {
  FrameSettings s;
  s.width = width;
  s.height = height;
  s.camera = camera;
  s.ao.mode = mode;
  s.ao.radius = radius;
  s.ao.resolution = resolution;
  s.outputs.ao = true;
  return s;
}

struct Frame {
  FrameResult result;
  FrameTimings timings;
};

Frame render(const Scene& scene, const FrameSettings& settings, int threads = 2,
             SimdRequest simd = SimdRequest::kAuto) {
  auto context = test::make_context(threads, simd);
  Renderer renderer(*context);
  Frame frame;
  const Status status = renderer.render(scene, settings, frame.result, frame.timings);
  INFO(status.message());
  REQUIRE(status.ok());
  return frame;
}

// Every value finite and in [0, 1], exactly 1 on background pixels.
void require_valid(const std::vector<float>& ao, const GBuffer& g) {
  REQUIRE(ao.size() == g.pixel_count());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < ao.size(); ++i) {
    const float z = g.depth[i];
    const bool foreground = std::isfinite(z) && z > 0.0f;
    if (!(ao[i] >= 0.0f && ao[i] <= 1.0f) || (!foreground && ao[i] != 1.0f)) ++bad;
  }
  CHECK(bad == 0);
}

// Mean |a - b| over the foreground pixels of g.
double mean_abs_difference(const std::vector<float>& a, const std::vector<float>& b,
                           const GBuffer& g) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    if (!(g.depth[i] > 0.0f)) continue;
    sum += std::abs(static_cast<double>(a[i]) - static_cast<double>(b[i]));
    ++count;
  }
  return count == 0 ? 0.0 : sum / static_cast<double>(count);
}

double mean_foreground(const std::vector<float>& ao, const GBuffer& g) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    if (!(g.depth[i] > 0.0f)) continue;
    sum += static_cast<double>(ao[i]);
    ++count;
  }
  return count == 0 ? 1.0 : sum / static_cast<double>(count);
}

Scene builtin(const std::string& name) {
  Scene scene;
  REQUIRE(make_builtin_scene(name, scene).ok());
  return scene;
}

Camera resolved_camera(const Scene& scene, const CameraRequest& request, int width, int height) {
  Camera camera;
  REQUIRE(resolve_camera(scene, scene.world_bounds(), request, width, height, camera).ok());
  return camera;
}

// A synthetic G-buffer: a plane facing the camera at depth 4 with a nearer tilted strip, NaN,
// +-Inf, negative and denormal depths sprinkled in, and some broken normals.
GBuffer broken_gbuffer(int width, int height) {
  GBuffer g;
  g.width = width;
  g.height = height;
  const std::size_t n = g.pixel_count();
  g.depth.assign(n, 4.0f);
  g.normal.assign(n, encode_normal({0.0f, 0.0f, 1.0f}));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float specials[] = {nan, inf, -inf, -1.0f, 0.0f, 1e-38f, 1e-30f};
  for (std::size_t i = 0; i < n; ++i) {
    const int x = static_cast<int>(i % static_cast<std::size_t>(width));
    if (x % 5 == 1) g.depth[i] = 2.0f + 0.01f * static_cast<float>(x);  // nearer strip
    if (i % 7 == 3) g.depth[i] = specials[(i / 7) % std::size(specials)];
    if (i % 11 == 5) g.normal[i] = kNoNormal;
    if (i % 13 == 6) g.normal[i] = 0x80000000u;  // never encoded: u = 0, v = -32768
  }
  return g;
}

// The whole reduced pipeline on a raw G-buffer: downsample, HBAO, bilateral blur, upsample.
std::vector<float> reduced_hbao(Context& context, const GBuffer& full, int factor) {
  Projection full_projection;
  full_projection.width = full.width;
  full_projection.height = full.height;
  full_projection.tan_half_fov_y = 0.5773503f;
  full_projection.tan_half_fov_x =
      0.5773503f * static_cast<float>(full.width) / static_cast<float>(std::max(full.height, 1));
  GBuffer reduced;
  Status st = downsample_gbuffer(context, full, factor, true, reduced);
  INFO(st.message());
  REQUIRE(st.ok());
  const Projection p = reduced_projection(full_projection, reduced.width, reduced.height);
  HbaoSettings h;
  h.radius = 0.5f;
  std::vector<float> low;
  st = compute_hbao(context, reduced, p, h, low);
  INFO(st.message());
  REQUIRE(st.ok());
  std::vector<float> scratch;
  BlurSettings blur;
  blur.radius = 2;
  REQUIRE(blur_ao(context, reduced, blur, low, scratch).ok());
  for (float v : low) REQUIRE((v >= 0.0f && v <= 1.0f));
  std::vector<float> ao;
  st = upsample_ao(context, reduced, low, full, ao,
                   upsample_depth_tolerance(full_projection, factor));
  INFO(st.message());
  REQUIRE(st.ok());
  return ao;
}

}  // namespace

TEST_CASE("reduced blocks tile the image: non-empty, at most f wide, f-aligned when f divides",
          "[ao][resolution]") {
  std::vector<int> extents;
  for (int w = 1; w <= 300; ++w) extents.push_back(w);
  for (int w : {1023, 1024, 1025, 1080, 1920, 4097, 16383, 16384}) extents.push_back(w);
  for (int factor : {2, 4}) {
    for (int full : extents) {
      const int reduced = reduced_extent(full, factor);
      INFO("extent " << full << " factor " << factor);
      REQUIRE(reduced == (full + factor - 1) / factor);
      REQUIRE(reduced_block_begin(0, full, reduced) == 0);
      REQUIRE(reduced_block_begin(reduced, full, reduced) == full);
      for (int i = 0; i < reduced; ++i) {
        const int begin = reduced_block_begin(i, full, reduced);
        const int end = reduced_block_begin(i + 1, full, reduced);
        REQUIRE(end > begin);
        REQUIRE(end - begin <= factor);
        if (full % factor == 0) REQUIRE(begin == i * factor);
        // The block's pixel centres lie in the reduced pixel's footprint [i, i+1) * full/reduced.
        const double scale = static_cast<double>(full) / reduced;
        REQUIRE(begin + 0.5 >= i * scale);
        REQUIRE(end - 1 + 0.5 < (i + 1) * scale);
      }
    }
  }
  REQUIRE(reduced_extent(1, 4) == 1);
  REQUIRE(reduced_extent(7, 2) == 4);
  REQUIRE(reduced_extent(4097, 4) == 1025);
}

TEST_CASE("the representative pixel is the block's nearest; background only when all of it is",
          "[ao][resolution]") {
  auto context = test::make_context(1);
  GBuffer g;
  g.width = 5;
  g.height = 2;
  // 5 wide at factor 2: 3 reduced columns of 5/3 pixels, blocks x 0-1, x 2 and x 3-4.
  // Block 0: depths 3, 2, 2, 4 -> the first 2 in scan order, with its own normal.
  // Block 1: 0 and -1, background. Block 2: NaN, 0, 5, +Inf -> 5.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  g.depth = {3.0f, 2.0f, 0.0f, nan, 0.0f, 2.0f, 4.0f, -1.0f, 5.0f, inf};
  g.normal = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};  // codes are copied, never decoded
  GBuffer r;
  REQUIRE(downsample_gbuffer(*context, g, 2, true, r).ok());
  REQUIRE(r.width == 3);
  REQUIRE(r.height == 1);
  CHECK(r.depth[0] == 2.0f);
  CHECK(r.normal[0] == 2);
  CHECK(r.depth[1] == 0.0f);
  CHECK(r.normal[1] == kNoNormal);
  CHECK(r.depth[2] == 5.0f);
  CHECK(r.normal[2] == 9);
  // Without normals only depth is produced.
  REQUIRE(downsample_gbuffer(*context, g, 4, false, r).ok());
  CHECK(r.width == 2);
  CHECK(r.depth[0] == 2.0f);
  CHECK(r.depth[1] == 5.0f);  // 5 wide at factor 4: blocks x 0-1 and x 2-4
  CHECK(r.normal.empty());
  // Bad factors are refused with a message.
  CHECK_FALSE(downsample_gbuffer(*context, g, 0, true, r).ok());
  CHECK_FALSE(downsample_gbuffer(*context, g, 9, true, r).ok());
}

// The block's nearest foreground pixel by brute force: scan order, strictly nearer wins.
GBuffer brute_force_downsample(const GBuffer& full, int factor) {
  GBuffer r;
  r.width = reduced_extent(full.width, factor);
  r.height = reduced_extent(full.height, factor);
  const std::size_t n = r.pixel_count();
  r.depth.assign(n, 0.0f);
  r.normal.assign(n, kNoNormal);
  for (int y = 0; y < r.height; ++y) {
    for (int x = 0; x < r.width; ++x) {
      const std::size_t o = static_cast<std::size_t>(y) * r.width + x;
      float nearest = std::numeric_limits<float>::infinity();
      for (int fy = reduced_block_begin(y, full.height, r.height);
           fy < reduced_block_begin(y + 1, full.height, r.height); ++fy) {
        for (int fx = reduced_block_begin(x, full.width, r.width);
             fx < reduced_block_begin(x + 1, full.width, r.width); ++fx) {
          const std::size_t i = static_cast<std::size_t>(fy) * full.width + fx;
          const float z = full.depth[i];
          if (std::isfinite(z) && z > 0.0f && z < nearest) {
            nearest = z;
            r.depth[o] = z;
            r.normal[o] = full.normal[i];
          }
        }
      }
    }
  }
  return r;
}

// The same reduced G-buffer, bit for bit: size, depth and the normal codes.
void check_same_reduced(const GBuffer& got, const GBuffer& expected) {
  REQUIRE(got.width == expected.width);
  REQUIRE(got.height == expected.height);
  CHECK(same_bits(got.depth, expected.depth));
  CHECK(got.normal == expected.normal);
}

TEST_CASE("the downsample kernel: every SIMD path and thread count picks the brute-force pixel",
          "[ao][resolution]") {
  // Aligned widths run whole vector groups (with a partial tail at 8 and 16 lanes); the others
  // go pixel by pixel. Depths are quantized so blocks hold ties, and broken values are mixed in.
  const std::pair<int, int> sizes[] = {{64, 8},  {96, 12}, {200, 9}, {256, 7}, {203, 61},
                                       {130, 5}, {4, 4},   {2, 2},   {1, 1},   {7, 3}};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float specials[] = {nan, inf, -inf, -1.0f, 0.0f};
  for (const auto& [w, h] : sizes) {
    GBuffer g = broken_gbuffer(w, h);
    std::uint32_t state = 12345u + static_cast<std::uint32_t>(w * 31 + h);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
      state = state * 1664525u + 1013904223u;
      const std::uint32_t r = state >> 8;
      g.depth[i] = (r % 9 == 0) ? specials[r % 5] : 1.0f + static_cast<float>(r % 4);
      g.normal[i] = static_cast<std::uint32_t>(i % 97) | static_cast<std::uint32_t>(i % 89) << 16;
    }
    for (int factor : {2, 4, 3}) {
      INFO("size " << w << "x" << h << " factor " << factor);
      const GBuffer expected = brute_force_downsample(g, factor);
      for (SimdRequest simd : test::available_simd()) {
        for (int threads : {1, 3}) {
          auto context = test::make_context(threads, simd);
          GBuffer r;
          REQUIRE(downsample_gbuffer(*context, g, factor, true, r).ok());
          check_same_reduced(r, expected);
          GBuffer depth_only;
          REQUIRE(downsample_gbuffer(*context, g, factor, false, depth_only).ok());
          CHECK(same_bits(depth_only.depth, expected.depth));
          CHECK(depth_only.normal.empty());
        }
      }
    }
  }
}

TEST_CASE("the rasterizer's reduced resolve equals downsampling its full G-buffer",
          "[ao][resolution][raster]") {
  // Rasterizer::resolve_reduced reads the visibility buffer directly; the frame uses it so that
  // full-resolution normals need not be resolved. It must match downsample_gbuffer bit for bit,
  // with empty tiles (sky), aligned and unaligned sizes, every factor, path and thread count.
  const std::pair<std::string, std::pair<int, int>> cases[] = {
      {"cornell", {256, 128}}, {"cornell", {203, 61}}, {"spheres", {320, 180}},
      {"spheres", {1, 1}},     {"city:6", {130, 70}},  {"default", {96, 200}},
      {"default", {200, 96}},  {"spheres", {136, 68}}};
  for (const auto& [name, size] : cases) {
    const auto [w, h] = size;
    const Scene scene = builtin(name);
    const Camera camera = resolved_camera(scene, CameraRequest{}, w, h);
    for (SimdRequest simd : test::available_simd()) {
      for (int threads : {1, 3}) {
        auto context = test::make_context(threads, simd);
        Rasterizer rasterizer(*context);
        GBuffer reduced;
        CHECK_FALSE(rasterizer.resolve_reduced(2, true, reduced).ok());  // nothing rendered yet
        GBufferChannels channels;
        channels.normals = true;
        GBuffer full;
        RasterStats stats;
        REQUIRE(rasterizer.render(scene, camera, w, h, channels, full, stats).ok());
        for (int factor = 1; factor <= 8; ++factor) {
          INFO(name << " " << w << "x" << h << " factor " << factor << " threads " << threads);
          GBuffer expected;
          REQUIRE(downsample_gbuffer(*context, full, factor, true, expected).ok());
          REQUIRE(rasterizer.resolve_reduced(factor, true, reduced).ok());
          check_same_reduced(reduced, expected);
          REQUIRE(rasterizer.resolve_reduced(factor, false, reduced).ok());
          CHECK(same_bits(reduced.depth, expected.depth));
          CHECK(reduced.normal.empty());
        }
        CHECK_FALSE(rasterizer.resolve_reduced(0, true, reduced).ok());
        CHECK_FALSE(rasterizer.resolve_reduced(9, true, reduced).ok());
        // The same during render(): inside the tile tasks for f = 2, 4 dividing both sides,
        // after them otherwise; with and without full-resolution normals alongside.
        for (int factor = 2; factor <= 8; ++factor) {
          for (bool full_normals : {false, true}) {
            INFO(name << " " << w << "x" << h << " render factor " << factor << " threads "
                      << threads << " full normals " << full_normals);
            GBuffer expected;
            REQUIRE(downsample_gbuffer(*context, full, factor, true, expected).ok());
            GBufferChannels with_reduced;
            with_reduced.normals = full_normals;
            with_reduced.reduced_factor = factor;
            with_reduced.reduced_normals = true;
            GBuffer frame;
            GBuffer frame_reduced;
            REQUIRE(
                rasterizer.render(scene, camera, w, h, with_reduced, frame, stats, &frame_reduced)
                    .ok());
            CHECK(same_bits(frame.depth, full.depth));
            CHECK(frame.normal.empty() != full_normals);
            check_same_reduced(frame_reduced, expected);
          }
        }
        // Without the visibility buffer there is nothing to reduce after the frame, except
        // when render() itself needed it (a reduction after the tiles).
        GBufferChannels no_visibility;
        no_visibility.visibility = false;
        REQUIRE(rasterizer.render(scene, camera, w, h, no_visibility, full, stats).ok());
        CHECK_FALSE(rasterizer.resolve_reduced(2, true, reduced).ok());
        REQUIRE(rasterizer.render(scene, camera, w, h, channels, full, stats).ok());
        CHECK(rasterizer.resolve_reduced(2, true, reduced).ok());
        GBufferChannels bad;
        bad.reduced_factor = 2;
        CHECK_FALSE(rasterizer.render(scene, camera, w, h, bad, full, stats).ok());
        bad.reduced_factor = 9;
        CHECK_FALSE(rasterizer.render(scene, camera, w, h, bad, full, stats, &reduced).ok());
      }
    }
  }
}

TEST_CASE("the upsample tolerance follows the pixel footprint and is capped", "[ao][resolution]") {
  Projection p;
  p.width = 1920;
  p.height = 1080;
  p.tan_half_fov_y = 0.41421356f;  // fov 45
  p.tan_half_fov_x = p.tan_half_fov_y * 1920.0f / 1080.0f;
  CHECK(upsample_depth_tolerance(p, 2) == Approx(4.0 * 2.0 * 2.0 * 0.41421356 / 1080.0));
  CHECK(upsample_depth_tolerance(p, 4) == Approx(2.0f * upsample_depth_tolerance(p, 2)));
  p.width = 7;
  p.height = 3;
  CHECK(upsample_depth_tolerance(p, 4) == kUpsampleMaxTolerance);
}

TEST_CASE("the upsample blends like depths, refuses unlike ones, and falls back to the nearest",
          "[ao][resolution]") {
  auto context = test::make_context(1);
  // Reduced 2x1: left sample at depth 2 with AO 0.2, right at depth 8 with AO 0.9.
  GBuffer reduced;
  reduced.width = 2;
  reduced.height = 1;
  reduced.depth = {2.0f, 8.0f};
  const std::vector<float> low = {0.2f, 0.9f};
  GBuffer full;
  full.width = 4;
  full.height = 2;
  // Row 0 has the left depth, row 1 mostly the right one, a depth unlike both and background.
  full.depth = {2.0f, 2.0f, 2.0f, 2.0f, 8.0f, 8.0f, 30.0f, 0.0f};
  std::vector<float> ao;
  const float tolerance = 0.1f;
  REQUIRE(upsample_ao(*context, reduced, low, full, ao, tolerance).ok());
  // Pixel centres 0.5 .. 3.5 map to reduced u = -0.25, 0.25, 0.75, 1.25: columns 0 and 3 reach
  // only one reduced sample (clamped at the ends), columns 1 and 2 both.
  CHECK(ao[0] == Approx(0.2f).margin(1e-6));
  CHECK(ao[1] == Approx(0.2f).margin(1e-6));  // the right sample, 4x deeper, weighs 0
  CHECK(ao[2] == Approx(0.2f).margin(1e-6));
  CHECK(ao[3] == Approx(0.2f).margin(1e-6));  // only the unlike sample in reach: the 4x4
  CHECK(ao[4] == Approx(0.9f).margin(1e-6));  // fallback finds the like one one column over
  CHECK(ao[5] == Approx(0.9f).margin(1e-6));
  CHECK(ao[6] == Approx(0.9f).margin(1e-6));  // 30 is unlike 2 and 8: nearest in depth is 8
  CHECK(ao[7] == 1.0f);                       // background
  // Equal depths: plain bilinear interpolation between the two reduced centres.
  reduced.depth = {5.0f, 5.0f};
  full.depth.assign(8, 5.0f);
  REQUIRE(upsample_ao(*context, reduced, low, full, ao, tolerance).ok());
  // Pixel centres 0.5 .. 3.5 map to reduced u = -0.25, 0.25, 0.75, 1.25 (clamped at the ends).
  CHECK(ao[0] == Approx(0.2f).margin(1e-6));
  CHECK(ao[1] == Approx(0.2f + 0.25f * 0.7f).margin(1e-6));
  CHECK(ao[2] == Approx(0.2f + 0.75f * 0.7f).margin(1e-6));
  CHECK(ao[3] == Approx(0.9f).margin(1e-6));
  // Mismatched sizes are refused.
  CHECK_FALSE(upsample_ao(*context, reduced, {0.5f}, full, ao, tolerance).ok());
  CHECK_FALSE(upsample_ao(*context, reduced, low, full, ao, 0.0f).ok());
}

TEST_CASE("half and quarter resolution leave a plane facing the camera open", "[ao][resolution]") {
  Scene scene;
  add_quad(scene, {-20.0f, -20.0f, 0.0f}, {20.0f, -20.0f, 0.0f}, {20.0f, 20.0f, 0.0f},
           {-20.0f, 20.0f, 0.0f});
  Camera camera;
  camera.eye = {0.0, 0.0, 5.0};
  camera.target = {0.0, 0.0, 0.0};
  camera.znear = 0.1;
  camera.zfar = 50.0;
  for (AoMode mode : {AoMode::kHbao, AoMode::kSsao, AoMode::kUnsharp}) {
    for (AoResolution resolution : kReduced) {
      INFO("mode " << static_cast<int>(mode) << " resolution " << static_cast<int>(resolution));
      const Frame frame = render(scene, frame_settings(203, 117, camera, mode, 0.5f, resolution));
      require_valid(frame.result.ao, frame.result.gbuffer);
      float lowest = 1.0f;
      for (float v : frame.result.ao) lowest = std::min(lowest, v);
      CHECK(lowest >= 0.999f);
    }
  }
}

TEST_CASE("half and quarter resolution stay close to full resolution on box-on-floor and Cornell",
          "[ao][resolution]") {
  // Box on a floor in front of a wall, seen from above the front edge.
  Scene boxes;
  add_quad(boxes, {-4.0f, 0.0f, 3.0f}, {4.0f, 0.0f, 3.0f}, {4.0f, 0.0f, -3.0f},
           {-4.0f, 0.0f, -3.0f});
  add_quad(boxes, {-4.0f, 0.0f, -3.0f}, {4.0f, 0.0f, -3.0f}, {4.0f, 4.0f, -3.0f},
           {-4.0f, 4.0f, -3.0f});
  add_box(boxes, {-1.0f, 0.0f, -1.0f}, {1.0f, 1.5f, 1.0f});
  Camera box_camera;
  box_camera.eye = {2.5, 3.0, 6.0};
  box_camera.target = {0.0, 0.7, 0.0};
  box_camera.znear = 0.1;
  box_camera.zfar = 50.0;

  const Scene cornell = builtin("cornell");
  CameraRequest front;
  front.scene_camera = "front";
  const int width = 960, height = 540;
  const Camera cornell_camera = resolved_camera(cornell, front, width, height);

  struct Case {
    const char* name;
    const Scene* scene;
    Camera camera;
    float radius;
  };
  const Case cases[] = {{"box on floor", &boxes, box_camera, 1.0f},
                        {"cornell", &cornell, cornell_camera, 0.25f}};
  for (const Case& c : cases) {
    for (AoMode mode : {AoMode::kHbao, AoMode::kSsao}) {
      const Frame full = render(
          *c.scene, frame_settings(width, height, c.camera, mode, c.radius, AoResolution::kFull));
      const double full_mean = mean_foreground(full.result.ao, full.result.gbuffer);
      INFO(c.name << ", mode " << static_cast<int>(mode) << ": full-resolution mean " << full_mean);
      REQUIRE(full_mean < 0.99);  // there is occlusion to lose
      for (AoResolution resolution : kReduced) {
        const Frame reduced =
            render(*c.scene, frame_settings(width, height, c.camera, mode, c.radius, resolution));
        require_valid(reduced.result.ao, reduced.result.gbuffer);
        const double mad =
            mean_abs_difference(full.result.ao, reduced.result.ao, full.result.gbuffer);
        const double mean = mean_foreground(reduced.result.ao, full.result.gbuffer);
        INFO("resolution " << static_cast<int>(resolution) << ": mean |reduced - full| " << mad
                           << ", mean " << mean);
        // The tolerance stays below the screen-space passes' own error against the ray-traced
        // reference (cornell HBAO 8x6: MAE 0.017 at 1080p), at about twice the largest measured
        // value (half 0.0030, quarter 0.0086 at 960x540): the reduction loses detail thinner
        // than f pixels (contact creases), it must not add error comparable to the method's.
        CHECK(mad < (resolution == AoResolution::kHalf ? 0.006 : 0.017));
        // And the overall level stays: at most a quarter of the occlusion is gained or lost.
        CHECK(std::abs(mean - full_mean) < 0.25 * (1.0 - full_mean));
      }
    }
  }
}

TEST_CASE("no halo: occlusion on a near object does not bleed onto the far wall behind it",
          "[ao][resolution]") {
  // A concave valley (crease along x, dark) floating at depth ~5 in front of a wall at depth 12;
  // its left and right silhouettes cut across the dark crease.
  Scene scene;
  add_quad(scene, {-30.0f, -30.0f, -12.0f}, {30.0f, -30.0f, -12.0f}, {30.0f, 30.0f, -12.0f},
           {-30.0f, 30.0f, -12.0f});
  add_quad(scene, {-1.0f, -1.0f, -3.5f}, {1.0f, -1.0f, -3.5f}, {1.0f, 0.0f, -5.0f},
           {-1.0f, 0.0f, -5.0f});
  add_quad(scene, {-1.0f, 0.0f, -5.0f}, {1.0f, 0.0f, -5.0f}, {1.0f, 1.0f, -3.5f},
           {-1.0f, 1.0f, -3.5f});
  Camera camera;
  camera.eye = {0.0, 0.0, 0.0};
  camera.target = {0.0, 0.0, -1.0};
  camera.znear = 0.1;
  camera.zfar = 100.0;
  const float radius = 0.7f;
  const int width = 240, height = 160;
  for (AoMode mode : {AoMode::kHbao, AoMode::kSsao}) {
    for (AoResolution resolution : kReduced) {
      INFO("mode " << static_cast<int>(mode) << " resolution " << static_cast<int>(resolution));
      const Frame frame =
          render(scene, frame_settings(width, height, camera, mode, radius, resolution));
      const GBuffer& g = frame.result.gbuffer;
      const std::vector<float>& ao = frame.result.ao;
      require_valid(ao, g);
      // Near-object pixels and the darkest of them: the crease must be dark for the test to
      // mean anything.
      float darkest = 1.0f;
      std::vector<std::pair<int, int>> near_pixels;
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * width + x;
          if (g.depth[i] > 0.0f && g.depth[i] < 8.0f) {
            near_pixels.emplace_back(x, y);
            darkest = std::min(darkest, ao[i]);
          }
        }
      }
      INFO("darkest near-object value " << darkest);
      REQUIRE(!near_pixels.empty());
      REQUIRE(darkest < 0.8f);
      // R at the wall's depth, in pixels (the focal length in pixels is (H/2)/tan(30 deg)).
      const double focal = 0.5 * height / std::tan(30.0 * 3.14159265358979 / 180.0);
      const double radius_pixels = static_cast<double>(radius) * focal / 12.0;
      std::size_t wall = 0, wall_beyond_r = 0, dark_beyond_r = 0, dark_next_to_object = 0;
      float lowest_beyond_r = 1.0f;
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * width + x;
          if (!(g.depth[i] > 8.0f)) continue;
          ++wall;
          double nearest = 1e30;
          for (const auto& [nx, ny] : near_pixels) {
            nearest = std::min(nearest, std::hypot(double(nx - x), double(ny - y)));
          }
          if (nearest > radius_pixels) {
            ++wall_beyond_r;
            lowest_beyond_r = std::min(lowest_beyond_r, ao[i]);
            if (ao[i] < 0.99f) ++dark_beyond_r;
          } else if (ao[i] < 0.9f) {
            ++dark_next_to_object;
          }
        }
      }
      INFO("wall pixels " << wall << ", beyond R " << wall_beyond_r << ", lowest there "
                          << lowest_beyond_r << ", darker than 0.9 within R "
                          << dark_next_to_object);
      REQUIRE(wall_beyond_r > 1000);
      CHECK(dark_beyond_r == 0);
      // Even right at the silhouette the wall takes nothing from the crease.
      CHECK(dark_next_to_object == 0);
    }
  }
}

TEST_CASE("odd sizes and broken depth stay in [0, 1] without NaN", "[ao][resolution]") {
  auto context = test::make_context(2);
  SECTION("raw G-buffers with NaN, Inf, negative and denormal depth") {
    for (auto [w, h] : {std::pair{1, 1}, std::pair{7, 3}, std::pair{4097, 17}, std::pair{2, 9},
                        std::pair{96, 64}}) {
      const GBuffer g = broken_gbuffer(w, h);
      for (int factor : {2, 4}) {
        INFO("size " << w << "x" << h << " factor " << factor);
        require_valid(reduced_hbao(*context, g, factor), g);
      }
    }
  }
  SECTION("the Renderer at 1x1, 7x3 and 4097x17") {
    const Scene scene = builtin("default");
    CameraRequest request;
    for (auto [w, h] : {std::pair{1, 1}, std::pair{7, 3}, std::pair{4097, 17}, std::pair{3, 7}}) {
      const Camera camera = resolved_camera(scene, request, w, h);
      for (AoMode mode : {AoMode::kHbao, AoMode::kSsao, AoMode::kUnsharp}) {
        for (AoResolution resolution : kReduced) {
          INFO("size " << w << "x" << h << " mode " << static_cast<int>(mode) << " resolution "
                       << static_cast<int>(resolution));
          FrameSettings s = frame_settings(w, h, camera, mode, 0.1f, resolution);
          s.outputs.shaded = true;
          const Frame frame = render(scene, s);
          require_valid(frame.result.ao, frame.result.gbuffer);
        }
      }
    }
  }
}

TEST_CASE(
    "reduced AO: scalar and AVX2 agree, thread counts are bit-identical, outputs do not "
    "matter",
    "[ao][resolution][threads]") {
  const Scene scene = builtin("default");
  CameraRequest request;
  const int width = 203, height = 121;  // not multiples of 8, 2 or 4
  const Camera camera = resolved_camera(scene, request, width, height);
  for (AoMode mode : {AoMode::kHbao, AoMode::kSsao, AoMode::kUnsharp}) {
    for (AoResolution resolution : kReduced) {
      INFO("mode " << static_cast<int>(mode) << " resolution " << static_cast<int>(resolution));
      FrameSettings s = frame_settings(width, height, camera, mode, 0.6f, resolution);
      const Frame one = render(scene, s, 1, SimdRequest::kScalar);
      const auto occluded = std::count_if(one.result.ao.begin(), one.result.ao.end(),
                                          [](float v) { return v < 0.95f; });
      REQUIRE(occluded > 50);  // something to compare
      for (int threads : {2, 7}) {
        INFO("threads " << threads);
        CHECK(render(scene, s, threads, SimdRequest::kScalar).result.ao == one.result.ao);
      }
      // Shading, normals: the AO term is the same.
      FrameSettings all = s;
      all.outputs.shaded = true;
      all.outputs.normals = true;
      CHECK(render(scene, all, 2, SimdRequest::kScalar).result.ao == one.result.ao);
      for (SimdRequest simd : test::vector_simd()) {
        const Frame wide = render(scene, s, 1, simd);
        float worst = 0.0f;
        for (std::size_t i = 0; i < one.result.ao.size(); ++i) {
          worst = std::max(worst, std::abs(one.result.ao[i] - wide.result.ao[i]));
        }
        INFO((simd == SimdRequest::kAvx512 ? "AVX-512" : "AVX2")
             << ": largest difference from scalar " << worst);
        CHECK(worst <= 1e-6f);
        for (int threads : {2, 7}) {
          CHECK(render(scene, s, threads, simd).result.ao == wide.result.ao);
        }
      }
    }
  }
  SECTION("the upsample kernel alone: scalar = AVX2 = AVX-512 bit for bit") {
    const GBuffer full = broken_gbuffer(203, 61);
    auto scalar = test::make_context(1, SimdRequest::kScalar);
    GBuffer reduced;
    REQUIRE(downsample_gbuffer(*scalar, full, 2, false, reduced).ok());
    std::vector<float> low(reduced.pixel_count());
    for (std::size_t i = 0; i < low.size(); ++i) low[i] = static_cast<float>(i % 17) / 16.0f;
    std::vector<float> a, b;
    REQUIRE(upsample_ao(*scalar, reduced, low, full, a, 0.05f).ok());
    for (SimdRequest simd : test::vector_simd()) {
      auto wide = test::make_context(3, simd);
      REQUIRE(upsample_ao(*wide, reduced, low, full, b, 0.05f).ok());
      CHECK(a == b);
    }
  }
}

TEST_CASE("--ao-resolution: values, stats JSON, and a bad value", "[ao][resolution][cli]") {
  const std::string ao = test::temp_path("resolution_ao.pfm");
  const std::string stats = test::temp_path("resolution.json");
  std::filesystem::remove(ao);
  std::filesystem::remove(stats);
  test::CommandRun run = test::run_command(
      SOFTAO_CLI_PATH,
      "render builtin:default --size 64x48 --threads 2 --ao-resolution quarter --ao-out " + ao +
          " --stats-json " + stats,
      "resolution");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(test::file_exists(ao));
  const std::string json = test::read_text(stats);
  CHECK(json.find("\"ao_resolution\": \"quarter\"") != std::string::npos);
  CHECK(json.find("\"ao_upsample_ms\":") != std::string::npos);

  std::filesystem::remove(ao);
  run = test::run_command(
      SOFTAO_CLI_PATH, "render builtin:default --size 64x48 --ao-resolution bogus --ao-out " + ao,
      "resolution_bad");
  CHECK(run.exit_code != 0);
  CHECK(test::is_one_error_line(run.err));
  CHECK(run.err.find("--ao-resolution") != std::string::npos);
  CHECK(run.err.find("bogus") != std::string::npos);
  CHECK_FALSE(test::file_exists(ao));

  run = test::run_command(SOFTAO_CLI_PATH, "render --help", "resolution_help");
  CHECK(run.out.find("--ao-resolution") != std::string::npos);
}

}  // namespace softao
