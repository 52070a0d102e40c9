// Rasterizer correctness: watertightness, fill rule, exactness against a brute-force ray caster,
// clipping, stiff depth ranges, extreme sizes, scalar vs AVX2 and thread-count determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "softao/rasterizer.hpp"
#include "test_util.hpp"

using namespace softao;
using softao::test::origin_camera;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Builder {
  Scene scene;
  explicit Builder(bool double_sided = true) {
    Material m;
    m.double_sided = double_sided;
    scene.materials.push_back(m);
  }
  // Adds a mesh with one identity instance; returns its material index.
  std::uint32_t add(std::vector<glm::vec3> positions, std::vector<std::uint32_t> indices,
                    glm::dmat4 world = glm::dmat4(1.0), int material = -1) {
    Mesh mesh;
    mesh.positions = std::move(positions);
    mesh.indices = std::move(indices);
    if (material < 0) {
      Material m = scene.materials[0];
      scene.materials.push_back(m);
      material = static_cast<int>(scene.materials.size() - 1);
    }
    mesh.material = static_cast<std::uint32_t>(material);
    scene.meshes.push_back(std::move(mesh));
    scene.instances.push_back({static_cast<std::uint32_t>(scene.meshes.size() - 1), world});
    return scene.meshes.back().material;  // not `mesh`'s: it was moved from
  }
};

// World point of image position (sx, sy) (pixels, y down) at depth 1 for origin_camera, S×S.
glm::vec3 at_pixel(double sx, double sy, int size) {
  return {static_cast<float>(sx * 2.0 / size - 1.0), static_cast<float>(1.0 - sy * 2.0 / size),
          -1.0f};
}

GBuffer render(const Scene& scene, const Camera& camera, int w, int h, int threads = 2,
               SimdRequest simd = SimdRequest::kAuto, RasterStats* stats_out = nullptr) {
  auto context = test::make_context(threads, simd);
  Rasterizer rasterizer(*context);
  GBuffer g;
  RasterStats stats;
  GBufferChannels channels;
  channels.normals = channels.materials = channels.fragments = true;
  const Status status = rasterizer.render(scene, camera, w, h, channels, g, stats);
  INFO(status.message());
  REQUIRE(status.ok());
  if (stats_out) *stats_out = stats;
  return g;
}

// Brute force: does the ray through image point (sx, sy) hit triangle (a, b, c) at a depth in
// [near, far]? Double precision Möller–Trumbore from the eye at the origin.
bool ray_hits(const Camera& cam, int w, int h, double sx, double sy, glm::dvec3 a, glm::dvec3 b,
              glm::dvec3 c) {
  const double ty = std::tan(cam.fov_y_deg * kPi / 360.0), tx = ty * w / h;
  const glm::dvec3 dir((sx * 2.0 / w - 1.0) * tx, (1.0 - sy * 2.0 / h) * ty, -1.0);
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 p = glm::cross(dir, e2);
  const double det = glm::dot(e1, p);
  if (det == 0.0) return false;
  const glm::dvec3 s = -a;
  const double u = glm::dot(s, p) / det;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(dir, q) / det;
  const double t = glm::dot(e2, q) / det;  // = depth, since dir.z = -1
  return u >= 0 && v >= 0 && u + v <= 1 && t >= cam.znear && t <= cam.zfar;
}

// Coverage of pixel centre (x, y) is "ambiguous" when rays ±eps around it disagree.
enum class Truth { kIn, kOut, kAmbiguous };
Truth brute_force(const Camera& cam, int w, int h, int x, int y, glm::dvec3 a, glm::dvec3 b,
                  glm::dvec3 c, double eps) {
  const bool centre = ray_hits(cam, w, h, x + 0.5, y + 0.5, a, b, c);
  const double d[4][2] = {{-eps, -eps}, {eps, -eps}, {-eps, eps}, {eps, eps}};
  for (const auto& o : d) {
    if (ray_hits(cam, w, h, x + 0.5 + o[0], y + 0.5 + o[1], a, b, c) != centre) {
      return Truth::kAmbiguous;
    }
  }
  return centre ? Truth::kIn : Truth::kOut;
}

}  // namespace

TEST_CASE("a fan of 1024 slivers around a pixel centre covers every pixel exactly once",
          "[raster]") {
  const int size = 256;
  const double cx = 100.5, cy = 120.5, radius = 90.0;
  std::vector<glm::vec3> p{at_pixel(cx, cy, size)};
  const int n = 1024;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    p.push_back(at_pixel(cx + radius * std::cos(a), cy + radius * std::sin(a), size));
  }
  std::vector<std::uint32_t> idx;
  for (int i = 0; i < n; ++i) {
    idx.insert(idx.end(), {0u, static_cast<std::uint32_t>(1 + i),
                           static_cast<std::uint32_t>(1 + (i + 1) % n)});
  }
  Builder b;
  b.add(p, idx);
  for (SimdRequest simd : test::available_simd()) {  // the AVX-512 build walks two rows at once
    const GBuffer g = render(b.scene, origin_camera(), size, size, 2, simd);
    int inside = 0;
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const double r = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
        const std::uint16_t f = g.fragments[static_cast<std::size_t>(y) * size + x];
        INFO("pixel " << x << "," << y << " simd " << static_cast<int>(simd));
        REQUIRE(f <= 1);
        if (r < radius - 1.0) {
          REQUIRE(f == 1);
          ++inside;
        }
        if (r > radius + 1.0) REQUIRE(f == 0);
      }
    }
    REQUIRE(inside > 20000);
    // The centre vertex sits exactly on a pixel centre: exactly one of the 1024 triangles owns
    // it.
    REQUIRE(g.fragments[120 * size + 100] == 1);
  }
}

TEST_CASE("a jittered grid and a tessellated sphere have no cracks and no double coverage",
          "[raster]") {
  const int size = 200;
  SECTION("grid") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);  // keeps every quad convex
    const int cells = 37;
    std::vector<glm::vec3> p;
    for (int j = 0; j <= cells; ++j) {
      for (int i = 0; i <= cells; ++i) {
        const bool border = i == 0 || j == 0 || i == cells || j == cells;
        const double x = 10.0 + 180.0 * (i + (border ? 0.0 : jitter(rng))) / cells;
        const double y = 10.0 + 180.0 * (j + (border ? 0.0 : jitter(rng))) / cells;
        p.push_back(at_pixel(x, y, size));
      }
    }
    std::vector<std::uint32_t> idx;
    for (int j = 0; j < cells; ++j) {
      for (int i = 0; i < cells; ++i) {
        const std::uint32_t a = static_cast<std::uint32_t>(j * (cells + 1) + i), b = a + 1,
                            c = a + static_cast<std::uint32_t>(cells + 1), d = c + 1;
        idx.insert(idx.end(), {a, c, b, b, c, d});
      }
    }
    Builder builder;
    builder.add(p, idx);
    const GBuffer g = render(builder.scene, origin_camera(), size, size);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const bool inside = x >= 10 && x < 190 && y >= 10 && y < 190;
        INFO("pixel " << x << "," << y);
        REQUIRE(g.fragments[static_cast<std::size_t>(y) * size + x] == (inside ? 1 : 0));
      }
    }
  }
  SECTION("sphere, front faces only") {
    Builder builder(false);
    std::vector<glm::vec3> p;
    std::vector<std::uint32_t> idx;
    const int rings = 40, segments = 64;
    for (int r = 0; r <= rings; ++r) {
      const double theta = kPi * r / rings;
      for (int s = 0; s <= segments; ++s) {
        const double phi = 2 * kPi * s / segments;
        p.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta),
                       std::sin(theta) * std::sin(phi));
      }
    }
    for (int r = 0; r < rings; ++r) {
      for (int s = 0; s < segments; ++s) {
        const std::uint32_t a = static_cast<std::uint32_t>(r * (segments + 1) + s), b = a + 1,
                            c = a + static_cast<std::uint32_t>(segments + 1), d = c + 1;
        idx.insert(idx.end(), {a, b, c, b, d, c});
      }
    }
    // Outward normals are CCW: check the winding by the normal of the first non-polar quad.
    builder.add(p, idx, glm::translate(glm::dmat4(1.0), glm::dvec3(0.05, -0.03, -3.0)), 0);
    const GBuffer g = render(builder.scene, origin_camera(), size, size);
    int covered = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
      REQUIRE(g.fragments[i] <= 1);
      covered += g.fragments[i];
    }
    // Every pixel well inside the silhouette is covered; the silhouette is a disc.
    const double radius_px = (1.0 / std::sqrt(9.0 - 1.0)) * size / 2.0;
    const double cx = (0.05 / 3.0 + 1.0) * size / 2.0, cy = (1.0 + 0.03 / 3.0) * size / 2.0;
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) < radius_px * 0.98) {
          INFO("pixel " << x << "," << y);
          REQUIRE(g.fragments[static_cast<std::size_t>(y) * size + x] == 1);
        }
      }
    }
    REQUIRE(covered > 0.9 * kPi * radius_px * radius_px);
  }
}

TEST_CASE("top-left fill rule on pixel centres exactly on edges and vertices", "[raster]") {
  const int size = 32;
  const Camera cam = origin_camera();
  // A square split along its diagonal; every edge runs through pixel centres.
  const glm::vec3 a = at_pixel(4.5, 4.5, size), b = at_pixel(20.5, 4.5, size),
                  c = at_pixel(20.5, 20.5, size), d = at_pixel(4.5, 20.5, size);
  for (bool flip : {false, true}) {
    Builder builder;
    if (!flip) {
      builder.add({a, b, c, d}, {0, 1, 2, 0, 2, 3});
    } else {
      builder.add({a, b, c, d}, {0, 2, 1, 0, 3, 2});  // the other winding (double-sided)
    }
    const GBuffer g = render(builder.scene, cam, size, size);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        // Centres on the top edge (y = 4) and left edge (x = 4) are in; bottom (y = 20) and right
        // (x = 20) are out; the shared diagonal belongs to exactly one triangle.
        const bool inside = x >= 4 && x < 20 && y >= 4 && y < 20;
        INFO("flip " << flip << " pixel " << x << "," << y);
        REQUIRE(g.fragments[static_cast<std::size_t>(y) * size + x] == (inside ? 1 : 0));
      }
    }
  }
  SECTION("horizontal and vertical edges alone") {
    // A triangle with a horizontal top edge and a vertical left edge through centres.
    Builder builder;
    builder.add({at_pixel(2.5, 2.5, size), at_pixel(2.5, 12.5, size), at_pixel(12.5, 2.5, size)},
                {0, 1, 2});
    const GBuffer g = render(builder.scene, cam, size, size);
    REQUIRE(g.fragments[2 * size + 2] == 1);   // top-left vertex: on a top and a left edge
    REQUIRE(g.fragments[2 * size + 7] == 1);   // on the top edge
    REQUIRE(g.fragments[7 * size + 2] == 1);   // on the left edge
    REQUIRE(g.fragments[12 * size + 2] == 0);  // bottom vertex
    REQUIRE(g.fragments[2 * size + 12] == 0);  // right vertex
    REQUIRE(g.fragments[7 * size + 7] == 0);   // on the hypotenuse (a right edge)
    REQUIRE(g.fragments[6 * size + 6] == 1);
  }
}

TEST_CASE("coverage matches a double-precision ray caster on thousands of random triangles",
          "[raster]") {
  const int w = 96, h = 64;
  const Camera cam = origin_camera(0.05, 1000.0, 70.0);
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(0.2, 50.0);
  std::uniform_real_distribution<double> log_scale(-3.5, 2.0);
  auto context = test::make_context(2);
  Rasterizer rasterizer(*context);
  GBufferChannels channels;
  channels.fragments = true;
  channels.normals = true;
  long compared = 0, ambiguous = 0, mismatched = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // A centre in the view volume and three vertices scattered around it at sizes from a
    // fraction of a pixel to 100 screens; some straddle the near plane or the eye.
    const double z = depth(rng);
    const glm::dvec3 centre(unit(rng) * z, unit(rng) * z * 0.7, -z);
    const double scale = std::pow(10.0, log_scale(rng)) * z;
    glm::dvec3 v[3];
    for (auto& p : v) p = centre + glm::dvec3(unit(rng), unit(rng), unit(rng)) * scale;
    Builder builder;
    builder.add({glm::vec3(v[0]), glm::vec3(v[1]), glm::vec3(v[2])}, {0, 1, 2});
    GBuffer g;
    RasterStats stats;
    REQUIRE(rasterizer.render(builder.scene, cam, w, h, channels, g, stats).ok());
    const glm::dvec3 a{glm::vec3(v[0])}, b{glm::vec3(v[1])}, c{glm::vec3(v[2])};
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        // Snapping moves vertices by at most 1/512 px; allow 1/64 px of ambiguity.
        const Truth truth = brute_force(cam, w, h, x, y, a, b, c, 1.0 / 64.0);
        // Depth > 0: covered and within [near, far] (fragments count before the far test).
        const bool got = g.depth[static_cast<std::size_t>(y) * w + x] > 0.0f;
        REQUIRE(g.fragments[static_cast<std::size_t>(y) * w + x] <= 1);
        if (truth == Truth::kAmbiguous) {
          ++ambiguous;
          continue;
        }
        ++compared;
        if (got != (truth == Truth::kIn)) {
          if (mismatched < 5) {
            WARN("mismatch trial " << trial << " px " << x << "," << y << " got " << got << " v0 "
                                   << v[0].x << "," << v[0].y << "," << v[0].z << " v1 " << v[1].x
                                   << "," << v[1].y << "," << v[1].z << " v2 " << v[2].x << ","
                                   << v[2].y << "," << v[2].z);
          }
          ++mismatched;
        }
      }
    }
  }
  INFO("compared " << compared << ", ambiguous " << ambiguous << ", mismatched " << mismatched);
  REQUIRE(compared > 1000000);
  REQUIRE(ambiguous < compared / 100);
  // Pixels whose centre lies within 1/64 px of an edge (8× the snapping distance) are excluded
  // above and bounded; every other pixel agrees exactly, clipped and guard-band cases included.
  REQUIRE(mismatched == 0);
}

TEST_CASE("clipping: camera inside a box, triangles behind the eye, crossing near, huge vertices",
          "[raster]") {
  const int w = 64, h = 48;
  const Camera cam = origin_camera(0.01, 100.0, 60.0);
  SECTION("inside a double-sided box every pixel is covered exactly once") {
    std::vector<glm::vec3> p;
    for (int i = 0; i < 8; ++i) {
      p.emplace_back((i & 1) ? 1.f : -1.f, (i & 2) ? 1.f : -1.f, (i & 4) ? 1.f : -1.f);
    }
    const std::vector<std::uint32_t> idx = {0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
                                            2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3};
    Builder b;
    b.add(p, idx);
    const GBuffer g = render(b.scene, cam, w, h);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
      REQUIRE(g.fragments[i] == 1);
      REQUIRE(g.depth[i] > 0.0f);
    }
  }
  SECTION("a triangle entirely behind the eye draws nothing") {
    Builder b;
    b.add({{-1, -1, 1}, {1, -1, 1}, {0, 1, 2}}, {0, 1, 2});
    RasterStats stats;
    const GBuffer g = render(b.scene, cam, w, h, 2, SimdRequest::kAuto, &stats);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) REQUIRE(g.fragments[i] == 0);
    REQUIRE(stats.triangles_rasterized == 0);
  }
  SECTION("a floor from behind the eye to beyond far, and vertices at 1e6..1e9") {
    for (double extent : {10.0, 1e6, 1e9}) {
      Builder b;
      const float e = static_cast<float>(extent);
      b.add({{-e, -1, e}, {e, -1, e}, {e, -1, -e}, {-e, -1, -e}}, {0, 1, 2, 0, 2, 3});
      RasterStats stats;
      const GBuffer g = render(b.scene, cam, w, h, 2, SimdRequest::kAuto, &stats);
      long checked = 0;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          bool any_truth = false;
          bool in = false;
          for (auto tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
            const glm::dvec3 v[4] = {{-e, -1, e}, {e, -1, e}, {e, -1, -e}, {-e, -1, -e}};
            const Truth t =
                brute_force(cam, w, h, x, y, v[tri[0]], v[tri[1]], v[tri[2]], 1.0 / 64.0);
            if (t == Truth::kAmbiguous) any_truth = true;
            in = in || t == Truth::kIn;
          }
          if (any_truth) continue;
          ++checked;
          INFO("extent " << extent << " pixel " << x << "," << y);
          REQUIRE((g.fragments[static_cast<std::size_t>(y) * w + x] == 1) == in);
        }
      }
      REQUIRE(checked > w * h / 2);
      REQUIRE(stats.triangles_rasterized >= 2);
    }
  }
}

TEST_CASE("stiff depth range: planes 1e-3 apart at distance 100 with near/far 1e-3/1e4",
          "[raster]") {
  const Camera cam = origin_camera(1e-3, 1e4, 60.0);
  for (bool front_first : {false, true}) {
    Builder b;
    auto plane = [](float z) {
      return std::vector<glm::vec3>{{-500, -500, z}, {500, -500, z}, {500, 500, z}, {-500, 500, z}};
    };
    const std::vector<std::uint32_t> quad = {0, 1, 2, 0, 2, 3};
    std::uint32_t front_material = 0;
    if (front_first) {
      front_material = b.add(plane(-100.0f), quad);
      b.add(plane(-100.001f), quad);
    } else {
      b.add(plane(-100.001f), quad);
      front_material = b.add(plane(-100.0f), quad);
    }
    const GBuffer g = render(b.scene, cam, 64, 64);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
      INFO("front_first " << front_first << " pixel " << i);
      REQUIRE(g.material[i] == front_material);
      REQUIRE(std::abs(g.depth[i] - 100.0f) < 1e-3f);
    }
  }
}

TEST_CASE("image sizes 1x1, 7x3, 4097x17 and 7680x4320", "[raster]") {
  Builder b;
  // A triangle covering the whole view and a small one in front of it.
  b.add({{-1e4f, -1e4f, -5}, {1e4f, -1e4f, -5}, {0, 1e4f, -5}}, {0, 1, 2});
  b.add({{-0.2f, -0.2f, -2}, {0.2f, -0.2f, -2}, {0, 0.2f, -2}}, {0, 1, 2});
  const Camera cam = origin_camera(0.1, 10.0, 60.0);
  for (auto [w, h] : {std::pair{1, 1},
                      {7, 3},
                      {4097, 17}
#ifndef SOFTAO_SKIP_LARGE_TESTS  // 8K runs in the Release build only (too slow under sanitizers)
                      ,
                      {7680, 4320}
#endif
       }) {
    for (SimdRequest simd : test::available_simd()) {
      const GBuffer g = render(b.scene, cam, w, h, 2, simd);
      REQUIRE(g.width == w);
      REQUIRE(g.height == h);
      const std::size_t centre = static_cast<std::size_t>(h / 2) * w + w / 2;
      REQUIRE(std::abs(g.depth[centre] - 2.0f) < 1e-5f);
      for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        if (g.fragments[i] == 0 || g.depth[i] <= 0.0f) {
          FAIL("pixel " << i << " of " << w << "x" << h << " uncovered, simd "
                        << static_cast<int>(simd));
        }
      }
    }
  }
  auto context = test::make_context(1);
  Rasterizer rasterizer(*context);
  GBuffer g;
  RasterStats stats;
  REQUIRE_FALSE(rasterizer.render(b.scene, cam, 0, 5, {}, g, stats).ok());
  REQUIRE_FALSE(rasterizer.render(b.scene, cam, kMaxImageSide + 1, 5, {}, g, stats).ok());
}

namespace {
Scene random_soup(int triangles, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Builder b(false);
  std::vector<glm::vec3> p;
  std::vector<std::uint32_t> idx;
  for (int t = 0; t < triangles; ++t) {
    const glm::vec3 c(u(rng) * 4, u(rng) * 3, -6.0f + u(rng) * 4);
    const float s = std::pow(10.0f, u(rng) * 1.2f - 0.8f);
    for (int k = 0; k < 3; ++k) {
      p.push_back(c + glm::vec3(u(rng), u(rng), u(rng)) * s);
      idx.push_back(static_cast<std::uint32_t>(p.size() - 1));
    }
  }
  b.add(p, idx, glm::dmat4(1.0), 0);
  b.scene.materials[0].double_sided = false;
  return b.scene;
}
}  // namespace

TEST_CASE("bit-identical buffers for 1, 2 and 7 threads and for scalar vs AVX2 and AVX-512",
          "[raster][threads]") {
  const Scene scene = random_soup(30000, 99);
  const Camera cam = origin_camera(0.5, 20.0, 60.0);
  const GBuffer reference = render(scene, cam, 333, 277, 1, SimdRequest::kScalar);
  std::vector<std::pair<int, SimdRequest>> runs = {{2, SimdRequest::kScalar},
                                                   {7, SimdRequest::kScalar}};
  for (SimdRequest simd : test::vector_simd()) {
    runs.insert(runs.end(), {{1, simd}, {2, simd}, {7, simd}});
  }
  std::size_t covered = 0;
  for (std::size_t i = 0; i < reference.pixel_count(); ++i) covered += reference.depth[i] > 0.0f;
  REQUIRE(covered > reference.pixel_count() / 2);
  for (auto [threads, simd] : runs) {
    const GBuffer g = render(scene, cam, 333, 277, threads, simd);
    INFO("threads " << threads << " simd "
                    << (simd == SimdRequest::kScalar ? "scalar"
                        : simd == SimdRequest::kAvx2 ? "avx2"
                                                     : "avx512"));
    REQUIRE(std::memcmp(g.depth.data(), reference.depth.data(), g.depth.size() * sizeof(float)) ==
            0);
    REQUIRE(g.material == reference.material);
    REQUIRE(g.fragments == reference.fragments);
    REQUIRE(g.normal == reference.normal);
  }
}

TEST_CASE("non-finite vertices are dropped and counted; back faces culled per material",
          "[raster]") {
  Builder b(false);
  const float nan = std::nanf("");
  b.add({{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}, {nan, 0, -3}, {0, INFINITY, -3}},
        {0, 1, 2, 0, 3, 1, 0, 4, 1}, glm::dmat4(1.0), 0);
  b.add({{-1, -1, -4}, {0, 1, -4}, {1, -1, -4}}, {0, 1, 2}, glm::dmat4(1.0),
        0);  // clockwise: culled
  RasterStats stats;
  const GBuffer g = render(b.scene, origin_camera(), 32, 32, 2, SimdRequest::kAuto, &stats);
  REQUIRE(stats.triangles_in == 4);
  REQUIRE(stats.triangles_dropped == 2);
  REQUIRE(stats.triangles_rasterized == 1);
  REQUIRE(stats.triangles_culled == 1);
  REQUIRE(std::abs(g.depth[16 * 32 + 16] - 3.0f) < 1e-5f);
  // The normal faces the camera.
  REQUIRE(decode_normal(g.normal[16 * 32 + 16]).z > 0.99f);
}

namespace {
// Triangles of every kind the setup front end sorts out: ordinary, sub-pixel (zero snapped area),
// repeated or collinear vertices, a NaN or infinite vertex, crossing the near plane or behind
// the eye, far outside the guard band, off screen, all in random winding.
std::pair<std::vector<glm::vec3>, std::vector<std::uint32_t>> hostile_soup(int triangles,
                                                                           unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_int_distribution<int> kind(0, 9);
  std::vector<glm::vec3> p;
  std::vector<std::uint32_t> idx;
  for (int t = 0; t < triangles; ++t) {
    const glm::vec3 c(u(rng) * 3, u(rng) * 3, -4.0f + u(rng) * 3);
    glm::vec3 v[3];
    for (glm::vec3& x : v) x = c + glm::vec3(u(rng), u(rng), u(rng)) * 0.5f;
    switch (kind(rng)) {
      case 0:
        v[2] = v[0];
        break;  // repeated
      case 1:
        v[2] = v[0] + (v[1] - v[0]) * 0.5f;
        break;  // collinear
      case 2:
        v[1] = v[0] + glm::vec3(1e-5f, 0, 0), v[2] = v[0] + glm::vec3(0, 1e-5f, 0);
        break;
      case 3:
        v[t % 3].x = t % 2 ? std::nanf("") : INFINITY;
        break;  // non-finite
      case 4:
        v[1].z = 2.0f;
        break;  // crosses near
      case 5:
        v[0].z = v[1].z = v[2].z = 1.0f + std::abs(u(rng));
        break;  // behind the eye
      case 6:
        v[2] = glm::vec3(u(rng) * 1e5f, u(rng) * 1e5f, -1.0f);
        break;  // past the guard
      case 7:
        v[0].x = v[1].x = v[2].x = 40.0f + u(rng);
        break;  // off screen
      default:
        break;  // ordinary
    }
    for (const glm::vec3& x : v) {
      p.push_back(x);
      idx.push_back(static_cast<std::uint32_t>(p.size() - 1));
    }
  }
  return {p, idx};
}
}  // namespace

TEST_CASE(
    "a hostile triangle soup gives the same buffers and counts on every path and thread count",
    "[raster][threads]") {
  Builder b(false);  // material 0 culls back faces
  Material double_sided;
  double_sided.double_sided = true;
  b.scene.materials.push_back(double_sided);
  const glm::dmat4 mirror = glm::scale(glm::dmat4(1.0), glm::dvec3(-1, 1, 1));
  // Instance sizes not a multiple of 8 or 16, one straddling chunks (4096 triangles).
  const struct {
    int triangles;
    glm::dmat4 world;
    int material;
  } parts[] = {{13, glm::dmat4(1.0), 0}, {5000, glm::dmat4(1.0), 0}, {7, mirror, 0},
               {3001, mirror, 0},        {2999, glm::dmat4(1.0), 1}, {1, mirror, 1}};
  unsigned seed = 5;
  for (const auto& part : parts) {
    auto [p, idx] = hostile_soup(part.triangles, seed++);
    b.add(std::move(p), std::move(idx), part.world, part.material);
  }
  const Camera cam = origin_camera(0.05, 20.0, 70.0);
  RasterStats reference_stats;
  const GBuffer reference =
      render(b.scene, cam, 301, 203, 1, SimdRequest::kScalar, &reference_stats);
  REQUIRE(reference_stats.triangles_dropped > 1000);
  REQUIRE(reference_stats.triangles_culled > 1000);
  REQUIRE(reference_stats.triangles_rasterized > 1000);
  for (SimdRequest simd : test::available_simd()) {
    for (int threads : {1, 2, 3}) {
      RasterStats stats;
      const GBuffer g = render(b.scene, cam, 301, 203, threads, simd, &stats);
      INFO("threads " << threads << " simd " << static_cast<int>(simd));
      REQUIRE(stats.triangles_rasterized == reference_stats.triangles_rasterized);
      REQUIRE(stats.triangles_dropped == reference_stats.triangles_dropped);
      REQUIRE(stats.triangles_culled == reference_stats.triangles_culled);
      REQUIRE(std::memcmp(g.depth.data(), reference.depth.data(), g.depth.size() * sizeof(float)) ==
              0);
      REQUIRE(g.material == reference.material);
      REQUIRE(g.fragments == reference.fragments);
      REQUIRE(g.normal == reference.normal);
    }
  }
}

TEST_CASE("direction codes: any length encodes within 1e-4 rad, and like encode_normal",
          "[raster][normals]") {
  const auto angle = [](glm::dvec3 a, glm::dvec3 b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
  };
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> exponent(-140.0, 140.0);
  double worst = 0.0;
  int unlike_encode_normal = 0, far_from_encode_normal = 0;
  const int count = 100000;
  for (int i = 0; i < count; ++i) {
    glm::dvec3 d(gauss(rng), gauss(rng), gauss(rng));
    if (i % 4 == 1) d.z *= 1e-9;  // grazing
    if (glm::length(d) < 1e-3) continue;
    const glm::dvec3 unit = glm::normalize(d);
    d *= std::pow(2.0, exponent(rng));  // face normals' lengths are areas: any magnitude
    const std::uint32_t code = encode_direction(d);
    REQUIRE(code != kNoNormal);
    worst = std::max(worst, angle(unit, glm::dvec3(decode_normal(code))));
    // Both round to the same 16-bit grid, so the codes differ by at most a step per half-word.
    const std::uint32_t normal_code = encode_normal(glm::vec3(unit));
    if (code != normal_code) {
      ++unlike_encode_normal;
      const int du = static_cast<std::int16_t>(code & 0xFFFF) -
                     static_cast<std::int16_t>(normal_code & 0xFFFF);
      const int dv =
          static_cast<std::int16_t>(code >> 16) - static_cast<std::int16_t>(normal_code >> 16);
      far_from_encode_normal += std::abs(du) > 1 || std::abs(dv) > 1;
    }
  }
  INFO("worst angle " << worst << " rad; " << unlike_encode_normal << " of " << count
                      << " codes differ from encode_normal(normalize(d))");
  CHECK(worst < 1e-4);
  CHECK(far_from_encode_normal == 0);
  CHECK(unlike_encode_normal < count / 100);
  // The axes, at any length, and degenerate input as encode_normal has it.
  for (const double scale : {1e-300, 1.0, 1e300}) {
    CHECK(encode_direction(glm::dvec3(0, 0, -scale)) == encode_normal({0, 0, -1}));
    CHECK(encode_direction(glm::dvec3(scale, 0, 0)) == encode_normal({1, 0, 0}));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::uint32_t up = encode_normal({0, 0, 1});
  CHECK(encode_direction(glm::dvec3(0.0)) == up);
  CHECK(encode_direction(glm::dvec3(nan, 0, 1)) == up);
  CHECK(encode_direction(glm::dvec3(inf, 0, 0)) == up);
}

TEST_CASE("normal codes: round trip within 1e-4 rad, unit decodes, background and garbage codes",
          "[raster][normals]") {
  // The angle between two directions, from double products of the float components: atan2 of
  // |a x b| and a . b stays accurate for tiny angles, where acos(a . b) is not.
  const auto angle = [](glm::dvec3 a, glm::dvec3 b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
  };
  std::vector<glm::vec3> normals = {
      {1, 0, 0},  {-1, 0, 0},        {0, 1, 0},      {0, -1, 0},          {0, 0, 1},
      {0, 0, -1}, {-0.0f, -0.0f, 1}, {0, -0.0f, -1}, {0.6f, 0.0f, -0.8f}, {0.0f, -0.8f, 0.6f}};
  std::mt19937 rng(7);
  std::normal_distribution<float> gauss;
  for (int i = 0; i < 200000; ++i) {
    glm::vec3 v(gauss(rng), gauss(rng), gauss(rng));
    if (i % 4 == 1) v.z *= 1e-6f;  // grazing: the folded and unfolded halves meet at z = 0
    if (glm::length(v) > 1e-3f) normals.push_back(glm::normalize(v));
  }
  double worst = 0.0, worst_length = 0.0;
  for (const glm::vec3& n : normals) {
    const std::uint32_t code = encode_normal(n);
    REQUIRE(code != kNoNormal);
    const glm::vec3 d = decode_normal(code);
    worst = std::max(worst, angle(glm::dvec3(n), glm::dvec3(d)));
    worst_length = std::max(worst_length, std::abs(glm::length(glm::dvec3(d)) - 1.0));
    // Same sign of z: a normal facing the camera never decodes facing away.
    if (n.z > 1e-4f) REQUIRE(d.z > 0.0f);
  }
  INFO("worst angle " << worst << " rad, worst |length - 1| " << worst_length);
  CHECK(worst < 1e-4);
  CHECK(worst_length < 1e-6);
  // The axes come back exactly.
  for (const glm::vec3 axis :
       {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)}) {
    CHECK(decode_normal(encode_normal(axis)) == axis);
  }
  // Background decodes to zero; degenerate input encodes as (0, 0, 1), never as background.
  CHECK(decode_normal(kNoNormal) == glm::vec3(0.0f));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::uint32_t up = encode_normal({0, 0, 1});
  CHECK(encode_normal({0, 0, 0}) == up);
  CHECK(encode_normal({nan, 0, 1}) == up);
  CHECK(encode_normal({inf, 0, 0}) == up);
  // Any other 32 bits, even a code the encoder never makes, decode to a finite unit vector, and
  // the bulk decoder agrees with the single one.
  std::vector<std::uint32_t> codes;
  for (std::uint64_t c = 0; c <= 0xFFFFFFFFull; c += 65521)
    codes.push_back(static_cast<std::uint32_t>(c));
  for (std::uint32_t c : {0x80000000u, 0x00008000u, 0x7FFF8000u, 0x80007FFFu, 0xFFFFFFFFu}) {
    codes.push_back(c);
  }
  codes.push_back(kNoNormal);
  std::vector<float> xyz(3 * codes.size());
  decode_normals(codes.data(), codes.size(), xyz.data());
  std::size_t bad = 0, disagree = 0;
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const glm::vec3 d = decode_normal(codes[i]);
    disagree += d != glm::vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (codes[i] == kNoNormal) continue;
    bad += !(std::abs(glm::length(glm::dvec3(d)) - 1.0) < 1e-6);
  }
  CHECK(bad == 0);
  CHECK(disagree == 0);
}
