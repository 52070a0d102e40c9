// The separable Gaussian / bilateral AO blur: against a double-precision reference, background
// handling, no bleeding across depth discontinuities (an occluded object floating in front of a
// wall, HBAO then blur), SIMD paths and thread counts.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "softao/ao.hpp"
#include "softao/blur.hpp"
#include "test_util.hpp"

namespace softao {
namespace {

std::size_t at(const GBuffer& g, int x, int y) {
  return static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) +
         static_cast<std::size_t>(x);
}

bool foreground(float z) {
  return std::isfinite(z) && z > 0.0f;
}

// Deterministic pseudo-random values in [0, 1).
float hash01(std::uint32_t i) {
  i ^= i >> 16;
  i *= 0x7feb352du;
  i ^= i >> 15;
  i *= 0x846ca68bu;
  i ^= i >> 16;
  return static_cast<float>(i >> 8) / 16777216.0f;
}

// Depth with plateaus, steps, background holes and non-finite pixels; AO random.
GBuffer stepped_depth(int width, int height) {
  GBuffer g;
  g.width = width;
  g.height = height;
  g.depth.resize(g.pixel_count());
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float z =
          5.0f + 0.01f * static_cast<float>(x) + (((x / 11) + (y / 7)) % 3 == 0 ? 3.0f : 0.0f);
      const std::uint32_t h = static_cast<std::uint32_t>(y * width + x);
      if (hash01(h * 3 + 1) < 0.08f) z = 0.0f;
      if (hash01(h * 3 + 2) < 0.01f) z = std::numeric_limits<float>::quiet_NaN();
      if (hash01(h * 3 + 2) > 0.995f) z = -std::numeric_limits<float>::infinity();
      g.depth[at(g, x, y)] = z;
    }
  }
  return g;
}

std::vector<float> random_ao(std::size_t n) {
  std::vector<float> ao(n);
  for (std::size_t i = 0; i < n; ++i) ao[i] = hash01(static_cast<std::uint32_t>(i) + 99991u);
  return ao;
}

// The documented filter in double precision: x pass then y pass, weights
// exp(-i^2 / (2 sigma^2)) exp(-sharpness ((z_i - z_c) / z_c)^2), background and off-image taps
// skipped, background centres passed through.
std::vector<float> reference_blur(const GBuffer& g, const std::vector<float>& ao, int radius,
                                  double sharpness) {
  const double sigma = 0.5 * radius;
  std::vector<float> pass(ao.size()), out(ao.size());
  for (int axis = 0; axis < 2; ++axis) {
    const std::vector<float>& in = axis == 0 ? ao : pass;
    std::vector<float>& result = axis == 0 ? pass : out;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const float zc = g.depth[at(g, x, y)];
        if (!foreground(zc)) {
          result[at(g, x, y)] = in[at(g, x, y)];
          continue;
        }
        double sum = 0.0, weights = 0.0;
        for (int i = -radius; i <= radius; ++i) {
          const int tx = axis == 0 ? x + i : x;
          const int ty = axis == 0 ? y : y + i;
          if (tx < 0 || ty < 0 || tx >= g.width || ty >= g.height) continue;
          const float zi = g.depth[at(g, tx, ty)];
          if (!foreground(zi)) continue;
          const double dz =
              (static_cast<double>(zi) - static_cast<double>(zc)) / static_cast<double>(zc);
          const double w =
              std::exp(-i * i / (2.0 * sigma * sigma)) * std::exp(-sharpness * dz * dz);
          sum += w * static_cast<double>(in[at(g, tx, ty)]);
          weights += w;
        }
        result[at(g, x, y)] = static_cast<float>(sum / weights);
      }
    }
  }
  return out;
}

std::vector<float> run_blur(int threads, SimdRequest simd, const GBuffer& g, const BlurSettings& s,
                            std::vector<float> ao) {
  auto context = test::make_context(threads, simd);
  std::vector<float> scratch;
  const Status status = blur_ao(*context, g, s, ao, scratch);
  INFO(status.message());
  REQUIRE(status.ok());
  return ao;
}

float largest_difference(const std::vector<float>& a, const std::vector<float>& b) {
  REQUIRE(a.size() == b.size());
  float worst = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

BlurSettings settings(BlurMode mode, int radius, float sharpness = 100.0f) {
  BlurSettings s;
  s.mode = mode;
  s.radius = radius;
  s.sharpness = sharpness;
  return s;
}

}  // namespace

TEST_CASE("Blur matches the documented filter computed in double precision", "[ao][blur]") {
  const GBuffer g = stepped_depth(77, 45);
  const std::vector<float> ao = random_ao(g.pixel_count());
  for (SimdRequest simd : test::available_simd()) {
    for (int radius : {1, 4, 9}) {
      INFO("radius " << radius);
      const auto gaussian = run_blur(2, simd, g, settings(BlurMode::kGaussian, radius), ao);
      CHECK(largest_difference(gaussian, reference_blur(g, ao, radius, 0.0)) <= 2e-6f);
      const auto bilateral = run_blur(2, simd, g, settings(BlurMode::kBilateral, radius), ao);
      CHECK(largest_difference(bilateral, reference_blur(g, ao, radius, 100.0)) <= 2e-6f);
      // and they are not the same filter on this depth
      CHECK(largest_difference(gaussian, bilateral) > 0.01f);
    }
  }
}

TEST_CASE("Blur passes background through and never samples it", "[ao][blur]") {
  GBuffer g = stepped_depth(40, 30);
  for (float& z : g.depth) z = foreground(z) ? 6.0f : z;  // one plane with holes
  std::vector<float> ao(g.pixel_count());
  for (std::size_t i = 0; i < ao.size(); ++i) ao[i] = foreground(g.depth[i]) ? 0.7f : 0.0f;
  for (BlurMode mode : {BlurMode::kGaussian, BlurMode::kBilateral}) {
    const auto out = run_blur(1, SimdRequest::kAuto, g, settings(mode, 4), ao);
    for (std::size_t i = 0; i < ao.size(); ++i) {
      INFO("pixel " << i);
      REQUIRE(std::isfinite(out[i]));
      if (foreground(g.depth[i])) {
        REQUIRE(out[i] == Approx(0.7f).margin(1e-6));  // the 0s behind holes never leak in
      } else {
        REQUIRE(out[i] == 0.0f);  // untouched
      }
    }
  }
}

TEST_CASE("Blur radius 0 and mode none leave the AO untouched; bad input is an error",
          "[ao][blur]") {
  const GBuffer g = stepped_depth(19, 11);
  const std::vector<float> ao = random_ao(g.pixel_count());
  CHECK(run_blur(1, SimdRequest::kAuto, g, settings(BlurMode::kBilateral, 0), ao) == ao);
  CHECK(run_blur(1, SimdRequest::kAuto, g, settings(BlurMode::kNone, 4), ao) == ao);

  auto context = test::make_context(1);
  std::vector<float> copy = ao, scratch;
  Status st = blur_ao(*context, g, settings(BlurMode::kGaussian, 65), copy, scratch);
  CHECK((!st.ok() && st.message().find("radius") != std::string::npos));
  st = blur_ao(*context, g, settings(BlurMode::kBilateral, 4, -1.0f), copy, scratch);
  CHECK((!st.ok() && st.message().find("sharpness") != std::string::npos));
  std::vector<float> short_ao(3, 1.0f);
  st = blur_ao(*context, g, settings(BlurMode::kBilateral, 4), short_ao, scratch);
  CHECK((!st.ok() && st.message().find("AO buffer") != std::string::npos));
  CHECK(copy == ao);  // failed calls change nothing
}

TEST_CASE("Blur survives 1x1, 4097x17, radius 64 and non-finite depth", "[ao][blur]") {
  for (auto [w, h] : {std::pair{1, 1}, std::pair{4097, 17}, std::pair{3, 200}}) {
    const GBuffer g = stepped_depth(w, h);
    const std::vector<float> ao = random_ao(g.pixel_count());
    for (int radius : {1, 64}) {
      for (BlurMode mode : {BlurMode::kGaussian, BlurMode::kBilateral}) {
        const auto out = run_blur(2, SimdRequest::kAuto, g, settings(mode, radius, 1e6f), ao);
        for (float v : out) {
          REQUIRE(std::isfinite(v));
          REQUIRE(v >= 0.0f);
          REQUIRE(v <= 1.0f);
        }
      }
    }
  }
}

TEST_CASE("Blur: scalar, AVX2 and AVX-512 agree, thread counts are bit-identical",
          "[ao][blur][threads]") {
  const GBuffer g = stepped_depth(203, 67);
  const std::vector<float> ao = random_ao(g.pixel_count());
  for (BlurMode mode : {BlurMode::kGaussian, BlurMode::kBilateral}) {
    const BlurSettings s = settings(mode, 5);
    const auto scalar1 = run_blur(1, SimdRequest::kScalar, g, s, ao);
    CHECK(run_blur(2, SimdRequest::kScalar, g, s, ao) == scalar1);
    CHECK(run_blur(7, SimdRequest::kScalar, g, s, ao) == scalar1);
    for (SimdRequest simd : test::vector_simd()) {
      const auto wide1 = run_blur(1, simd, g, s, ao);
      INFO((simd == SimdRequest::kAvx512 ? "AVX-512" : "AVX2")
           << ": largest difference from scalar " << largest_difference(scalar1, wide1));
      CHECK(largest_difference(scalar1, wide1) <= 1e-4f);
      CHECK(run_blur(2, simd, g, s, ao) == wide1);
      CHECK(run_blur(7, simd, g, s, ao) == wide1);
    }
  }
}

namespace {

// A valley (two bounded half-planes meeting at 90 degrees along a horizontal crease at depth
// 5, crease ends at x = +-1) floating in front of a wall at depth 12, ray-cast per pixel. The
// valley's crease is dark and runs into its left and right silhouettes against the wall.
struct FloatingValley {
  Projection projection;
  GBuffer gbuffer;
  std::vector<bool> on_wall;
};

FloatingValley floating_valley(int width, int height) {
  FloatingValley scene;
  Projection& p = scene.projection;
  p.width = width;
  p.height = height;
  p.tan_half_fov_y = std::tan(30.0f * 3.14159265f / 180.0f);
  p.tan_half_fov_x = p.tan_half_fov_y * static_cast<float>(width) / static_cast<float>(height);
  GBuffer& g = scene.gbuffer;
  g.width = width;
  g.height = height;
  const std::size_t n = g.pixel_count();
  g.depth.assign(n, 0.0f);
  g.normal.assign(n, kNoNormal);
  scene.on_wall.assign(n, false);
  const double s = std::sqrt(0.5);
  const glm::dvec3 crease(0.0, 0.0, -5.0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const glm::dvec3 dir(((x + 0.5) * 2.0 / width - 1.0) * static_cast<double>(p.tan_half_fov_x),
                           (1.0 - (y + 0.5) * 2.0 / height) * static_cast<double>(p.tan_half_fov_y),
                           -1.0);
      double best = 12.0;  // the wall z = -12 (t = depth since dir.z = -1)
      glm::dvec3 normal(0.0, 0.0, 1.0);
      bool wall = true;
      for (const glm::dvec3 face_normal : {glm::dvec3(0.0, s, s), glm::dvec3(0.0, -s, s)}) {
        const double t = glm::dot(face_normal, crease) / glm::dot(face_normal, dir);
        const glm::dvec3 hit = dir * t;
        const bool lower_face = face_normal.y > 0.0;  // the floor of the valley, below
        const bool on_face = lower_face ? hit.y <= 0.0 : hit.y >= 0.0;
        if (t > 0.0 && t < best && on_face && std::abs(hit.x) <= 1.0 && std::abs(hit.y) <= 0.8) {
          best = t;
          normal = face_normal;
          wall = false;
        }
      }
      const std::size_t i = at(g, x, y);
      g.depth[i] = static_cast<float>(best);
      g.normal[i] = encode_normal(glm::vec3(normal));
      scene.on_wall[i] = wall;
    }
  }
  return scene;
}

}  // namespace

TEST_CASE("Bilateral blur leaves no halo on a wall behind an occluded object; Gaussian does",
          "[ao][blur]") {
  const FloatingValley scene = floating_valley(256, 192);
  const GBuffer& g = scene.gbuffer;
  auto context = test::make_context(2);
  HbaoSettings hbao;
  hbao.radius = 0.5f;  // the wall is 7 units behind the object: far beyond R
  std::vector<float> ao;
  REQUIRE(compute_hbao(*context, g, scene.projection, hbao, ao).ok());

  // The raw AO: dark along the object's crease, exactly open on the whole wall.
  float darkest_object = 1.0f;
  for (std::size_t i = 0; i < ao.size(); ++i) {
    if (scene.on_wall[i]) {
      REQUIRE(ao[i] == 1.0f);
    } else {
      darkest_object = std::min(darkest_object, ao[i]);
    }
  }
  REQUIRE(darkest_object < 0.8f);

  // Wall pixels within the blur radius of the object, and everywhere.
  const int radius = 4;
  const auto near_object = [&](int x, int y) {
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        const int tx = x + dx, ty = y + dy;
        if (tx >= 0 && ty >= 0 && tx < g.width && ty < g.height && !scene.on_wall[at(g, tx, ty)]) {
          return true;
        }
      }
    }
    return false;
  };
  const auto bilateral =
      run_blur(2, SimdRequest::kAuto, g, settings(BlurMode::kBilateral, radius), ao);
  const auto gaussian =
      run_blur(2, SimdRequest::kAuto, g, settings(BlurMode::kGaussian, radius), ao);
  float wall_bilateral = 1.0f, wall_gaussian = 1.0f, object_bilateral = 1.0f;
  int near_pixels = 0;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = at(g, x, y);
      if (!scene.on_wall[i]) {
        object_bilateral = std::min(object_bilateral, bilateral[i]);
        continue;
      }
      wall_bilateral = std::min(wall_bilateral, bilateral[i]);
      if (near_object(x, y)) {
        ++near_pixels;
        wall_gaussian = std::min(wall_gaussian, gaussian[i]);
      }
    }
  }
  INFO("wall minimum: bilateral " << wall_bilateral << ", gaussian " << wall_gaussian << " ("
                                  << near_pixels << " wall pixels near the object)");
  REQUIRE(near_pixels > 100);
  // Bilateral: a wall tap 7 units behind a centre at depth 12 weighs exp(-100 (7/12)^2) ~ 2e-15.
  CHECK(wall_bilateral >= 0.9999f);
  // Gaussian: the dark crease reaches the silhouette and bleeds onto the wall.
  CHECK(wall_gaussian < 0.95f);
  // and the bilateral filter kept the object's own occlusion
  CHECK(object_bilateral < 0.85f);
}

}  // namespace softao
