// The raster and shading fast paths against their plain counterparts: the hierarchical-Z skip
// (on without fragment counting, off with it), the record-based resolve of normals and
// materials, and the shading pass's shared-material and packed-RGB paths. Each must leave every
// output bit-identical.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <random>
#include <span>
#include <utility>

#include "softao/rasterizer.hpp"
#include "softao/shade.hpp"
#include "test_util.hpp"

using namespace softao;
using softao::test::origin_camera;
using softao::test::same_bits;

namespace {

// Normals and materials resolved; `stats`, when given, receives the frame's counters.
GBuffer render(const Scene& scene, const Camera& camera, int w, int h, int threads,
               SimdRequest simd, bool fragments, RasterStats* stats = nullptr) {
  auto context = test::make_context(threads, simd);
  Rasterizer rasterizer(*context);
  GBuffer g;
  RasterStats local;
  GBufferChannels channels;
  channels.normals = channels.materials = true;
  channels.fragments = fragments;
  const Status status =
      rasterizer.render(scene, camera, w, h, channels, g, stats != nullptr ? *stats : local);
  INFO(status.message());
  REQUIRE(status.ok());
  return g;
}

void require_identical(const GBuffer& a, const GBuffer& b) {
  REQUIRE(same_bits(a.depth, b.depth));
  REQUIRE(a.normal == b.normal);
  REQUIRE(a.material == b.material);
}

// Every triangle its own mesh and material, so a pixel's material names the triangle it shows.
struct Soup {
  Scene scene;
  std::vector<glm::vec3> corners;  // 3 per triangle, in material order
  void add(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    Material m;
    m.double_sided = true;
    scene.materials.push_back(m);
    Mesh mesh;
    mesh.positions = {a, b, c};
    mesh.indices = {0, 1, 2};
    mesh.material = static_cast<std::uint32_t>(scene.materials.size() - 1);
    scene.meshes.push_back(mesh);
    scene.instances.push_back(
        {static_cast<std::uint32_t>(scene.meshes.size() - 1), glm::dmat4(1.0)});
    corners.insert(corners.end(), {a, b, c});
  }
};

// Layers of overlapping triangles, submitted front to back and back to front, so the
// hierarchical Z has hidden blocks to skip; some layers sit 1 ulp of 1/w in front of one already
// drawn, and some are exact copies (ties, which the strict test rejects). With `planes`, three
// screen-filling planes come last; the nearest hides everything, so each tile stops early.
Soup layered_soup(unsigned seed, bool planes = true) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Soup soup;
  for (int layer = 0; layer < 40; ++layer) {
    const bool front_to_back = layer < 20;
    const float step = 0.2f * static_cast<float>(front_to_back ? layer : layer - 20);
    const float z = front_to_back ? -2.0f - step : -10.0f + step;
    for (int t = 0; t < 60; ++t) {
      const glm::vec3 c(u(rng) * 2.5f, u(rng) * 1.5f, z + 0.3f * u(rng));
      const float s = std::pow(10.0f, u(rng) * 0.8f - 0.6f);
      // Half of them steeply tilted, so they cut through their neighbours.
      const float tilt = t % 2 == 0 ? 0.2f : 4.0f;
      const glm::vec3 a = c + glm::vec3(u(rng), u(rng), tilt * u(rng)) * s;
      const glm::vec3 b = c + glm::vec3(u(rng), u(rng), tilt * u(rng)) * s;
      const glm::vec3 d = c + glm::vec3(u(rng), u(rng), tilt * u(rng)) * s;
      soup.add(a, b, d);
      if (t % 7 == 0) soup.add(a, b, d);  // an exact tie
      if (t % 11 == 0) {
        // The same plane pushed towards the eye by one float step at every vertex.
        auto nearer = [](glm::vec3 p) { return glm::vec3(p.x, p.y, std::nextafter(p.z, 0.0f)); };
        soup.add(nearer(a), nearer(b), nearer(d));
      }
    }
  }
  if (!planes) return soup;
  // A few screen-filling planes, the nearest last, over everything.
  for (float z : {-12.0f, -3.0f, -1.5f}) {
    soup.add({-40, -40, z}, {40, -40, z}, {0, 40, z});
  }
  return soup;
}

// The code of the face normal setup computes (view = world here: the camera sits at the origin):
// the cross product in double, turned to face the eye, encoded without normalising.
std::uint32_t face_normal_code(const glm::vec3* c) {
  const glm::dvec3 p0(c[0]), p1(c[1]), p2(c[2]);
  const glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
  return encode_direction(glm::dot(n, p0) > 0.0 ? -n : n);
}

}  // namespace

TEST_CASE("hierarchical Z leaves every buffer bit-identical to rasterizing without it",
          "[raster][threads]") {
  const bool planes = GENERATE(true, false);
  INFO("planes " << planes);
  const Soup soup = layered_soup(5, planes);
  const Camera cam = origin_camera(0.5, 20.0, 60.0);
  // Fragment counting turns the hierarchical Z off (hidden pixels are counted too).
  const GBuffer reference = render(soup.scene, cam, 331, 203, 1, SimdRequest::kScalar, true);
  std::size_t covered = 0;
  for (float d : reference.depth) covered += d > 0.0f;
  if (planes) REQUIRE(covered == reference.pixel_count());
  if (!planes) REQUIRE(covered > reference.pixel_count() / 2);
  for (SimdRequest simd : test::available_simd()) {
    for (int threads : {1, 2, 7}) {
      INFO("simd " << static_cast<int>(simd) << " threads " << threads);
      require_identical(render(soup.scene, cam, 331, 203, threads, simd, false), reference);
      require_identical(render(soup.scene, cam, 331, 203, threads, simd, true), reference);
    }
  }
}

TEST_CASE("each tile draws its pieces nearest first, so ones hidden by a later piece are skipped",
          "[raster]") {
  // 600 small far triangles over the whole view, then one screen-filling triangle in front of
  // them all, submitted last.
  // Drawn in submission order, the far ones would all be drawn first; drawn nearest first, the
  // hierarchical Z hides every one of them whole.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Soup soup;
  for (int t = 0; t < 600; ++t) {
    const glm::vec3 c(u(rng) * 14.0f, u(rng) * 11.0f, -10.0f + u(rng));
    soup.add(c, c + glm::vec3(2.0f, 0.3f, 0.2f), c + glm::vec3(0.3f, 2.1f, -0.2f));
  }
  const std::uint32_t front = static_cast<std::uint32_t>(soup.scene.materials.size());
  soup.add({-30, -30, -2}, {90, -30, -2}, {-30, 90, -2});
  const Camera cam = origin_camera(0.5, 20.0, 90.0);
  for (SimdRequest simd : test::available_simd()) {
    INFO("simd " << static_cast<int>(simd));
    RasterStats stats;
    const GBuffer g = render(soup.scene, cam, 256, 192, 2, simd, false, &stats);
    for (std::uint16_t m : g.material) REQUIRE(m == front);
    // The front triangle is binned to all 4 × 3 tiles; every other pair is a far triangle's, and
    // all of them are hidden.
    REQUIRE(stats.tile_pieces > 600 + 12);
    REQUIRE(stats.tiles_nearest_first == 12);  // their boxes overlap several times over
    REQUIRE(stats.tile_pieces_hidden == stats.tile_pieces - 12);
  }
}

TEST_CASE("tiles whose pieces span many octaves of depth sort and stop like near ones",
          "[raster][threads]") {
  // Layers from 0.05 to 3000 units away (16 octaves of 1/w: over 1024 order keys in a tile, so
  // the sort takes its two-pass path), submitted in shuffled order, each layer's triangles sized
  // by their distance so every layer covers the view alike, and a screen-filling plane among
  // them. Drawn nearest first, each tile stops once the plane covers it; a mis-sorted tile would
  // stop before a nearer piece. The buffers must equal those of the counting kernel, which draws
  // everything in submission order.
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> depths;
  for (int layer = 0; layer < 48; ++layer) {
    depths.push_back(0.05f * std::pow(3000.0f / 0.05f, static_cast<float>(layer) / 47.0f));
  }
  depths.push_back(-20.0f);  // a screen-filling plane 20 units away, behind the nearer layers
  std::shuffle(depths.begin(), depths.end(), rng);
  Soup soup;
  for (float d : depths) {
    if (d < 0.0f) {
      soup.add({-400, -400, d}, {400, -400, d}, {0, 400, d});
      continue;
    }
    for (int t = 0; t < 40; ++t) {
      const glm::vec3 c(u(rng) * d, u(rng) * 0.7f * d, -d * (1.0f + 0.05f * u(rng)));
      const float s = 0.4f * d;
      soup.add(c + glm::vec3(u(rng), u(rng), 0.1f * u(rng)) * s,
               c + glm::vec3(u(rng), u(rng), 0.1f * u(rng)) * s,
               c + glm::vec3(u(rng), u(rng), 0.1f * u(rng)) * s);
    }
  }
  const Camera cam = origin_camera(0.01, 5000.0, 90.0);
  const GBuffer reference = render(soup.scene, cam, 200, 131, 1, SimdRequest::kScalar, true);
  for (SimdRequest simd : test::available_simd()) {
    for (int threads : {1, 2, 7}) {
      INFO("simd " << static_cast<int>(simd) << " threads " << threads);
      RasterStats stats;
      require_identical(render(soup.scene, cam, 200, 131, threads, simd, false, &stats), reference);
      REQUIRE(stats.tiles_nearest_first > 0);
      REQUIRE(stats.tile_pieces_hidden > stats.tile_pieces / 4);
    }
  }
}

TEST_CASE("tiles whose pieces barely overlap keep submission order", "[raster]") {
  // A sparse grid of small triangles, each tile's boxes covering a fraction of it: sorting them
  // would cost more than it could hide, so no tile sorts, and the buffers are those of the
  // counting kernel (which never skips anything).
  Soup soup;
  for (int i = 0; i < 40; ++i) {
    const glm::vec3 c(-6.0f + 0.3f * static_cast<float>(i), -3.0f + 0.15f * static_cast<float>(i),
                      -10.0f);
    soup.add(c, c + glm::vec3(0.2f, 0.0f, 0.0f), c + glm::vec3(0.0f, 0.2f, 0.1f));
  }
  const Camera cam = origin_camera(0.5, 20.0, 90.0);
  for (SimdRequest simd : test::available_simd()) {
    INFO("simd " << static_cast<int>(simd));
    RasterStats stats;
    const GBuffer g = render(soup.scene, cam, 256, 192, 2, simd, false, &stats);
    REQUIRE(stats.tile_pieces >= 40);
    REQUIRE(stats.tiles_nearest_first == 0);
    require_identical(g, render(soup.scene, cam, 256, 192, 1, SimdRequest::kScalar, true));
  }
}

TEST_CASE("an exact depth tie goes to the piece submitted first", "[raster]") {
  // Copies of one triangle share their order key, so the first submitted is drawn first and the
  // strict depth test keeps it; the nearest-first order only breaks ties between different keys.
  Soup soup;
  const glm::vec3 a(-3, -2, -4), b(3, -2, -5), c(0, 3, -4.5f);
  for (int copy = 0; copy < 3; ++copy) soup.add(a, b, c);
  const Camera cam = origin_camera(0.5, 20.0, 90.0);
  for (SimdRequest simd : test::available_simd()) {
    const GBuffer g = render(soup.scene, cam, 97, 61, 2, simd, false);
    std::size_t drawn = 0;
    for (std::uint16_t m : g.material) {
      if (m == kNoMaterial) continue;
      ++drawn;
      REQUIRE(m == 0);
    }
    REQUIRE(drawn > 500);
  }
}

TEST_CASE("G-buffer planes start on a cache line, at any size", "[raster]") {
  // The resolve streams whole groups of normals (non-temporal stores); a tile row is whole cache
  // lines only when each plane starts on one (gbuffer.hpp's CacheLineAllocator).
  const Soup soup = layered_soup(2);
  const Camera cam = origin_camera(0.5, 20.0, 60.0);
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{7, 3}, std::pair{333, 197}}) {
    const GBuffer g = render(soup.scene, cam, w, h, 1, SimdRequest::kScalar, true);
    INFO(w << "x" << h);
    for (const void* plane :
         {static_cast<const void*>(g.depth.data()), static_cast<const void*>(g.normal.data()),
          static_cast<const void*>(g.material.data()),
          static_cast<const void*>(g.fragments.data())}) {
      REQUIRE(reinterpret_cast<std::uintptr_t>(plane) % 64 == 0);
    }
  }
}

TEST_CASE("a depth-only frame skips the attributes and keeps the same depth", "[raster]") {
  const Soup soup = layered_soup(9);
  const Camera cam = origin_camera(0.5, 20.0, 60.0);
  const GBuffer full = render(soup.scene, cam, 257, 131, 2, SimdRequest::kScalar, false);
  for (SimdRequest simd : test::available_simd()) {
    INFO("simd " << static_cast<int>(simd));
    auto context = test::make_context(2, simd);
    Rasterizer rasterizer(*context);
    GBufferChannels depth_only;
    depth_only.visibility = false;  // nothing reads the pieces' normals or materials
    GBuffer g;
    RasterStats stats;
    REQUIRE(rasterizer.render(soup.scene, cam, 257, 131, depth_only, g, stats).ok());
    REQUIRE(same_bits(g.depth, full.depth));
    REQUIRE_FALSE(g.has_normals());
    REQUIRE(g.material.empty());
    // Without the visibility buffer there is nothing to reduce from, so normals cannot come back.
    GBuffer reduced;
    REQUIRE_FALSE(rasterizer.resolve_reduced(2, true, reduced).ok());
    // The same rasterizer with normals again: they are resolved, as in a fresh one.
    GBufferChannels with_normals;
    with_normals.normals = with_normals.materials = true;
    REQUIRE(rasterizer.render(soup.scene, cam, 257, 131, with_normals, g, stats).ok());
    require_identical(g, full);
  }
}

TEST_CASE("frames whose tiles store normal codes instead of ids resolve the same planes",
          "[raster]") {
  // Normals without materials or a kept visibility buffer: the tiles write each pixel's normal
  // code where they otherwise write its piece id. Against frames that keep ids (materials or the
  // visibility buffer), at full and in-tile reduced resolution, with background in the image.
  const Soup soup = layered_soup(11, false);
  const Camera cam = origin_camera(0.5, 20.0, 60.0);
  for (SimdRequest simd : test::available_simd()) {
    for (int threads : {1, 2}) {
      INFO("simd " << static_cast<int>(simd) << " threads " << threads);
      auto context = test::make_context(threads, simd);
      Rasterizer rasterizer(*context);
      RasterStats stats;
      for (int factor : {1, 2, 4}) {
        INFO("reduced factor " << factor);
        GBufferChannels ids, codes;
        ids.normals = codes.normals = true;
        ids.visibility = true;
        codes.visibility = false;
        ids.reduced_factor = codes.reduced_factor = factor;
        ids.reduced_normals = codes.reduced_normals = true;
        GBuffer with_ids, with_codes, reduced_ids, reduced_codes;
        REQUIRE(
            rasterizer.render(soup.scene, cam, 256, 128, ids, with_ids, stats, &reduced_ids).ok());
        REQUIRE(
            rasterizer.render(soup.scene, cam, 256, 128, codes, with_codes, stats, &reduced_codes)
                .ok());
        REQUIRE(same_bits(with_codes.depth, with_ids.depth));
        REQUIRE(with_codes.normal == with_ids.normal);
        std::size_t background = 0;
        for (std::uint32_t code : with_codes.normal) background += code == kNoNormal;
        REQUIRE(background > 0);
        REQUIRE(background < with_codes.pixel_count() / 2);
        if (factor > 1) {
          REQUIRE(same_bits(reduced_codes.depth, reduced_ids.depth));
          REQUIRE(reduced_codes.normal == reduced_ids.normal);
        }
        // Materials keep ids too, and normals come out the same.
        GBufferChannels with_materials = codes;
        with_materials.materials = true;
        GBuffer g, reduced_g;
        REQUIRE(rasterizer.render(soup.scene, cam, 256, 128, with_materials, g, stats, &reduced_g)
                    .ok());
        REQUIRE(g.normal == with_ids.normal);
        REQUIRE(same_bits(g.depth, with_ids.depth));
        // Depth alone (the resolve's row path without normals) and depth read next.
        GBufferChannels depth_only;
        depth_only.visibility = false;
        depth_only.depth_read_next = true;
        depth_only.reduced_factor = factor;
        REQUIRE(
            rasterizer.render(soup.scene, cam, 256, 128, depth_only, g, stats, &reduced_g).ok());
        REQUIRE(same_bits(g.depth, with_ids.depth));
      }
    }
  }
}

TEST_CASE("resolved normals and materials are those of the triangle at each pixel", "[raster]") {
  // Strips 1 to 5 pixels wide with edges between pixel centres, each a tilted quad of two
  // triangles of their own materials, some left out: 8-pixel groups mix triangles and background in
  // every pattern.
  const int size = 203;  // a partial group at every row end
  std::mt19937 rng(3);
  Soup soup;
  std::vector<int> expected(static_cast<std::size_t>(size) * size, -1);  // material per pixel
  // World point of image position (sx, sy) (pixels, y down) at depth -z, 90° square view.
  auto at = [&](double sx, double sy, float z) {
    return glm::vec3(static_cast<float>((sx * 2.0 / size - 1.0) * -double(z)),
                     static_cast<float>((1.0 - sy * 2.0 / size) * -double(z)), z);
  };
  for (int band = 0; band < 4; ++band) {
    const int y0 = band * 50, y1 = band == 3 ? size : y0 + 50;
    for (int x0 = 0; x0 < size;) {
      const int x1 = std::min(size, x0 + 1 + static_cast<int>(rng() % 5));
      if (rng() % 4 != 0) {
        const float z = -2.0f - 0.01f * static_cast<float>(rng() % 50);
        // Tilted (depth affine in x and y), so every normal component is non-zero.
        const float tilt_x = 0.002f * static_cast<float>(static_cast<int>(rng() % 21) - 10);
        const float tilt_y = 0.002f * static_cast<float>(static_cast<int>(rng() % 21) - 10);
        auto corner = [&](int x, int y) {
          return at(x, y,
                    z + tilt_x * static_cast<float>(x - x0) + tilt_y * static_cast<float>(y - y0));
        };
        const int m = static_cast<int>(soup.scene.materials.size());
        // Either winding (double-sided), so some normals are turned to face the eye and some not.
        if (rng() % 2 == 0) {
          soup.add(corner(x0, y0), corner(x0, y1), corner(x1, y0));
          soup.add(corner(x1, y0), corner(x0, y1), corner(x1, y1));
        } else {
          soup.add(corner(x0, y0), corner(x1, y0), corner(x0, y1));
          soup.add(corner(x1, y0), corner(x1, y1), corner(x0, y1));
        }
        for (int y = y0; y < y1; ++y) {
          for (int x = x0; x < x1; ++x) {
            // The two triangles share the diagonal: either material is right there.
            const bool second = (x + 0.5 - x0) * (y1 - y0) + (y + 0.5 - y0) * (x1 - x0) >
                                static_cast<double>(x1 - x0) * (y1 - y0);
            expected[static_cast<std::size_t>(y) * size + x] = m + (second ? 1 : 0);
          }
        }
      }
      x0 = x1;
    }
  }
  const Camera cam = origin_camera(0.5, 20.0, 90.0);
  for (SimdRequest simd : test::available_simd()) {
    INFO("simd " << static_cast<int>(simd));
    const GBuffer g = render(soup.scene, cam, size, size, 2, simd, false);
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
      const int want = expected[i];
      if (want < 0) {
        mismatches +=
            g.material[i] != kNoMaterial || g.depth[i] != 0.0f || g.normal[i] != kNoNormal;
        continue;
      }
      const int m = g.material[i];
      // On a quad's diagonal snapping may pick either half; both have the same normal.
      if (m != want && m != (want % 2 == 0 ? want + 1 : want - 1)) {
        ++mismatches;
        continue;
      }
      // The resolve stores the code of exactly this normal.
      mismatches += g.normal[i] != face_normal_code(&soup.corners[3 * static_cast<std::size_t>(m)]);
    }
    REQUIRE(mismatches == 0);
  }
}

namespace {

// A synthetic G-buffer: smooth normals, materials from `material_of`, varying AO.
template <typename MaterialOf>
GBuffer synthetic_gbuffer(int w, int h, MaterialOf material_of) {
  GBuffer g;
  g.width = w;
  g.height = h;
  const std::size_t n = g.pixel_count();
  g.depth.assign(n, 1.0f);
  g.normal.resize(n);
  g.material.resize(n);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const glm::vec3 v = glm::normalize(glm::vec3(std::sin(0.05f * static_cast<float>(x)),
                                                   std::cos(0.07f * static_cast<float>(y)), 1.0f));
      g.normal[i] = encode_normal(v);
      g.material[i] = material_of(x, y);
    }
  }
  return g;
}

std::vector<std::uint8_t> shade_image(const GBuffer& g, const Scene& scene,
                                      const std::vector<float>& ao, SimdRequest simd) {
  auto context = test::make_context(2, simd);
  Projection projection;
  projection.width = g.width;
  projection.height = g.height;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3) * g.width * g.height + 7, 0xAB);
  ImageView<std::uint8_t> view{rgb.data(), g.width, g.height,
                               static_cast<std::size_t>(3) * g.width};
  const Status status = shade(*context, g, projection, scene, ao.data(), ShadeSettings{}, view);
  INFO(status.message());
  REQUIRE(status.ok());
  return rgb;
}

}  // namespace

TEST_CASE("shading is byte-identical for shared and mixed materials and on every SIMD path",
          "[raster]") {
  // Materials 0 and 1 have the same colour, 2 another: a row of 0s takes the shared-material
  // path, alternating 0/1 the gather, and both must give the same bytes.
  Scene scene;
  for (glm::vec4 c : {glm::vec4(0.8f, 0.5f, 0.2f, 1), glm::vec4(0.8f, 0.5f, 0.2f, 1),
                      glm::vec4(0.1f, 0.9f, 0.4f, 1)}) {
    Material m;
    m.base_color = c;
    scene.materials.push_back(m);
  }
  const int w = 203, h = 37;  // 203 = 25 * 8 + 3: a partial group on every row
  std::vector<float> ao(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < ao.size(); ++i) ao[i] = 0.2f + 0.8f * static_cast<float>(i % 97) / 96;
  // Runs of 13 pixels (not a multiple of 8) and scattered background pixels.
  auto shared = [](int x, int y) -> std::uint16_t {
    if (y % 5 == 4 || (7 * x + y) % 23 == 0) return kNoMaterial;
    return (x / 13) % 3 == 2 ? 2 : 0;
  };
  auto mixed = [&](int x, int y) -> std::uint16_t {
    const std::uint16_t m = shared(x, y);
    return m == 0 ? static_cast<std::uint16_t>(x % 2) : m;
  };
  const GBuffer a = synthetic_gbuffer(w, h, shared);
  const GBuffer b = synthetic_gbuffer(w, h, mixed);
  const std::vector<std::uint8_t> reference = shade_image(a, scene, ao, SimdRequest::kScalar);
  // Nothing past the image is written.
  for (std::size_t i = static_cast<std::size_t>(3) * w * h; i < reference.size(); ++i) {
    REQUIRE(reference[i] == 0xAB);
  }
  // Each pixel as in an image of its material alone (no 8-pixel group there mixes materials).
  std::vector<std::vector<std::uint8_t>> alone;
  for (std::uint16_t m : {std::uint16_t{0}, std::uint16_t{2}}) {
    alone.push_back(shade_image(synthetic_gbuffer(w, h, [m](int, int) { return m; }), scene, ao,
                                SimdRequest::kScalar));
  }
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i) {
    if (a.material[i] == kNoMaterial) continue;
    const std::vector<std::uint8_t>& want = alone[a.material[i] == 0 ? 0 : 1];
    mismatches += std::memcmp(&reference[3 * i], &want[3 * i], 3) != 0;
  }
  REQUIRE(mismatches == 0);
  for (SimdRequest simd : test::available_simd()) {
    INFO("simd " << static_cast<int>(simd));
    REQUIRE(shade_image(a, scene, ao, simd) == reference);
    REQUIRE(shade_image(b, scene, ao, simd) == reference);
  }
  // Background pixels carry the background colour, lit ones differ from it.
  REQUIRE(reference[3 * 4 * w] != reference[3]);
}

namespace {

// A triangle given by snapped sub-pixel screen vertices.
struct SnappedTriangle {
  std::int64_t x[3], y[3];
};

// Pixel centres inside one snapped triangle by the top-left rule (y down), counted into `counts`:
// the exact integer reference for the kernels' block walk, whatever its shortcuts.
void count_coverage(SnappedTriangle t, int size, std::vector<std::uint16_t>& counts) {
  const auto area = [&] {
    return (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
  };
  if (area() == 0) return;
  if (area() < 0) {
    std::swap(t.x[1], t.x[2]);
    std::swap(t.y[1], t.y[2]);
  }
  // Only the pixels of the triangle's box (plus one on each side) can be inside.
  const auto first = [size](std::int64_t lo) {
    return static_cast<int>(std::clamp<std::int64_t>(lo / 256 - 1, 0, size));
  };
  const auto last = [size](std::int64_t hi) {
    return static_cast<int>(std::clamp<std::int64_t>(hi / 256 + 1, -1, size - 1));
  };
  const int px0 = first(std::min({t.x[0], t.x[1], t.x[2]}));
  const int px1 = last(std::max({t.x[0], t.x[1], t.x[2]}));
  const int py0 = first(std::min({t.y[0], t.y[1], t.y[2]}));
  const int py1 = last(std::max({t.y[0], t.y[1], t.y[2]}));
  for (int py = py0; py <= py1; ++py) {
    for (int px = px0; px <= px1; ++px) {
      bool inside = true;
      for (int e = 0; e < 3 && inside; ++e) {
        const int f = (e + 1) % 3;
        const std::int64_t dx = t.x[f] - t.x[e], dy = t.y[f] - t.y[e];
        const std::int64_t edge = -dy * (px * 256 + 128 - t.x[e]) + dx * (py * 256 + 128 - t.y[e]);
        const bool top_left = dy < 0 || (dy == 0 && dx > 0);
        inside = edge + (top_left ? 0 : -1) >= 0;
      }
      counts[static_cast<std::size_t>(py) * size + px] += inside;
    }
  }
}

// A random sub-pixel coordinate, sometimes on a pixel centre or a block corner (exact ties).
std::int64_t random_subpixel(std::mt19937& rng, std::int64_t centre, std::int64_t reach) {
  std::int64_t v = centre + static_cast<std::int64_t>(rng() % (2 * reach + 1)) - reach;
  switch (rng() % 4) {
    case 0:
      return (v & ~std::int64_t{255}) + 128;  // a pixel centre
    case 1:
      return v & ~std::int64_t{8 * 256 - 1};  // a block corner
    default:
      return v;
  }
}

// Triangles given by snapped sub-pixel vertices and the exact coverage they must produce. They
// are drawn through a 90° square view of z = -1 at size × size, where world x = (s - half) / half
// lands exactly on sub-pixel s, so every pixel centre can be checked exactly.
struct ExactCoverage {
  explicit ExactCoverage(int image_size)
      : size(image_size),
        half(128.0 * image_size),
        expected(static_cast<std::size_t>(image_size) * image_size, 0) {}

  void add(const SnappedTriangle& t) {
    const auto world = [&](int v) {
      return glm::vec3(static_cast<float>((static_cast<double>(t.x[v]) - half) / half),
                       static_cast<float>((half - static_cast<double>(t.y[v])) / half), -1.0f);
    };
    soup.add(world(0), world(1), world(2));
    count_coverage(t, size, expected);
  }

  // On every SIMD path and each thread count, the fragment counts match pixel for pixel.
  void check(std::initializer_list<int> thread_counts) const {
    const Camera cam = origin_camera(0.5, 20.0, 90.0);
    for (SimdRequest simd : test::available_simd()) {
      for (int threads : thread_counts) {
        INFO("simd " << static_cast<int>(simd) << " threads " << threads);
        const GBuffer g = render(soup.scene, cam, size, size, threads, simd, true);
        std::size_t mismatches = 0;
        for (std::size_t i = 0; i < expected.size(); ++i) {
          mismatches += g.fragments[i] != expected[i];
        }
        REQUIRE(mismatches == 0);
      }
    }
  }

  int size;
  double half;
  Soup soup;
  std::vector<std::uint16_t> expected;
};

}  // namespace

TEST_CASE("the block walk covers exactly the pixel centres of the integer edge functions",
          "[raster][threads]") {
  ExactCoverage coverage(512);
  std::mt19937 rng(11);
  const auto centre = static_cast<std::int64_t>(coverage.half);
  for (int k = 0; k < 400; ++k) {
    // Sizes from a pixel to beyond the image; slivers from long vertices next to short ones.
    const std::int64_t reach = std::int64_t{256} << (rng() % 10);
    const std::int64_t cx = random_subpixel(rng, centre, 60000);
    const std::int64_t cy = random_subpixel(rng, centre, 60000);
    SnappedTriangle t{};
    for (int v = 0; v < 3; ++v) {
      const std::int64_t r = v == 2 && k % 5 == 0 ? 64 : reach;
      t.x[v] = random_subpixel(rng, cx, r);
      t.y[v] = random_subpixel(rng, cy, r);
    }
    // Axis-aligned edges through pixel centres put exact zeros on block rows and columns.
    if (k % 3 == 0) t.x[1] = t.x[0];
    if (k % 3 == 1) t.y[2] = t.y[0];
    coverage.add(t);
  }
  coverage.check({1, 2, 7});
}

TEST_CASE("pieces 8 to 16 pixels wide, drawn as two spans, cover exactly their pixel centres",
          "[raster][threads]") {
  // As the block-walk test, with every triangle's snapped x extent in [8, 16) pixels (two spans
  // per row) and many boxes ending in the last 8 columns of a tile, where the right-hand span
  // is moved left to stay in the tile and must not draw or count its neighbour's columns.
  ExactCoverage coverage(512);
  const int size = coverage.size;
  std::mt19937 rng(23);
  int placed = 0;
  while (placed < 600) {
    const std::int64_t width =
        8 * 256 + static_cast<std::int64_t>(rng() % (8 * 256));  // [8, 16) px
    const std::int64_t height = 256 + static_cast<std::int64_t>(rng() % (40 * 256));
    // Left ends anywhere, or 49..63 pixels into a tile so the box reaches its last columns.
    const std::int64_t tile = static_cast<std::int64_t>(rng() % 7) * 64 * 256;
    const std::int64_t left = placed % 2 == 0
                                  ? static_cast<std::int64_t>(rng() % ((size - 20) * 256))
                                  : tile + (49 + static_cast<std::int64_t>(rng() % 15)) * 256 +
                                        static_cast<std::int64_t>(rng() % 256);
    const std::int64_t top = static_cast<std::int64_t>(rng() % ((size - 48) * 256));
    SnappedTriangle t{};
    // One vertex on each side of the extent, the third in between: the extent is exactly width.
    t.x[0] = left;
    t.y[0] = top + static_cast<std::int64_t>(rng() % static_cast<std::uint32_t>(height));
    t.x[1] = left + width;
    t.y[1] = top + static_cast<std::int64_t>(rng() % static_cast<std::uint32_t>(height));
    t.x[2] = left + static_cast<std::int64_t>(rng() % static_cast<std::uint32_t>(width));
    t.y[2] = rng() % 2 == 0 ? top : top + height;
    if (t.x[1] >= size * 256) continue;
    coverage.add(t);
    ++placed;
  }
  coverage.check({1, 2});
}

TEST_CASE("transform tasks: thousands of small instances around a large mesh all land in place",
          "[raster][threads]") {
  // 5000 small quads (20000 vertices: more than one transform batch of small instances, so they
  // are grouped) with a 16900-vertex grid between instance 2500 and 2501 (a split task), each
  // with its own material: a missed, doubled or misplaced instance shows a wrong material.
  constexpr int kSize = 512, kCells = 71, kCell = 7;
  constexpr double kDepth = 2.0;
  const double half_extent = kDepth * std::tan(30.0 * 3.14159265358979323846 / 180.0);
  auto world = [&](double px, double py, double z) {  // image position at view depth z
    const double s = half_extent * z / kDepth;
    return glm::vec3(static_cast<float>((px / kSize * 2.0 - 1.0) * s),
                     static_cast<float>((1.0 - py / kSize * 2.0) * s), static_cast<float>(-z));
  };
  Scene scene;
  auto add_mesh = [&](Mesh mesh) {
    mesh.material = static_cast<std::uint32_t>(scene.materials.size());
    scene.materials.push_back(Material{});
    scene.meshes.push_back(std::move(mesh));
    scene.instances.push_back(
        {static_cast<std::uint32_t>(scene.meshes.size() - 1), glm::dmat4(1.0)});
  };
  auto add_quad = [&](int cx, int cy) {
    const double x0 = cx * kCell + 1.0, y0 = cy * kCell + 1.0, x1 = x0 + 5.0, y1 = y0 + 5.0;
    Mesh quad;
    quad.positions = {world(x0, y0, kDepth), world(x0, y1, kDepth), world(x1, y1, kDepth),
                      world(x1, y0, kDepth)};
    quad.indices = {0, 1, 2, 0, 2, 3};
    add_mesh(std::move(quad));
  };
  constexpr int kQuads = 5000;
  for (int q = 0; q < kQuads / 2; ++q) add_quad(q % kCells, q / kCells);
  Mesh grid;  // far behind the quads, filling the whole view
  constexpr int kGrid = 130;
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      grid.positions.push_back(world(-8.0 + i * (kSize + 16.0) / (kGrid - 1),
                                     -8.0 + j * (kSize + 16.0) / (kGrid - 1), 40.0));
    }
  }
  for (std::uint32_t j = 0; j + 1 < kGrid; ++j) {
    for (std::uint32_t i = 0; i + 1 < kGrid; ++i) {
      const std::uint32_t a = j * kGrid + i;
      grid.indices.insert(grid.indices.end(),
                          {a, a + kGrid, a + kGrid + 1, a, a + kGrid + 1, a + 1});
    }
  }
  const std::uint32_t grid_material = static_cast<std::uint32_t>(scene.materials.size());
  add_mesh(std::move(grid));
  for (int q = kQuads / 2; q < kQuads; ++q) add_quad(q % kCells, q / kCells);

  const Camera cam = origin_camera(0.5, 100.0, 60.0);
  const GBuffer one = render(scene, cam, kSize, kSize, 1, SimdRequest::kScalar, false);
  int misplaced = 0;
  for (int q = 0; q < kQuads; ++q) {
    const int px = (q % kCells) * kCell + 3, py = (q / kCells) * kCell + 3;
    const std::uint32_t expected = q < kQuads / 2 ? q : q + 1;  // the grid's material sits between
    misplaced += one.material[static_cast<std::size_t>(py) * kSize + px] != expected;
  }
  CHECK(misplaced == 0);
  // A gap between cells shows the grid behind.
  CHECK(one.material[static_cast<std::size_t>(3) * kSize + 7 * 5] == grid_material);
  for (SimdRequest simd : test::available_simd()) {
    for (int threads : {2, 7}) {
      INFO("simd " << static_cast<int>(simd) << " threads " << threads);
      require_identical(render(scene, cam, kSize, kSize, threads, simd, false), one);
    }
  }
}
