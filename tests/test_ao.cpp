// HBAO, SSAO and unsharp masking on synthetic G-buffers ray-cast analytically per pixel (no
// rasterizer): flat planes stay open, a concave crease darkens and recovers within R, a convex
// edge stays open, extreme settings and broken depth never produce NaN, and the SIMD paths and
// thread counts agree.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "softao/ao.hpp"
#include "test_util.hpp"

namespace softao {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Hit {
  double t = 0.0;       // ray parameter; the ray direction has z = -1, so t is the linear depth
  glm::dvec3 normal{};  // face normal (any orientation; turned to face the eye)
  double crease_distance = 0.0;  // distance along the surface to a feature (for the tests)
};
// A surface: the nearest hit of the ray origin + t * dir, t > 0.
using Surface = std::function<std::optional<Hit>(const glm::dvec3& dir)>;

Projection make_projection(int width, int height, double fov_y_degrees = 60.0) {
  Projection p;
  p.width = width;
  p.height = height;
  const double tan_y = std::tan(fov_y_degrees * kPi / 360.0);
  p.tan_half_fov_y = static_cast<float>(tan_y);
  p.tan_half_fov_x = static_cast<float>(tan_y * width / height);
  p.znear = 0.1f;
  p.zfar = 100.0f;
  return p;
}

glm::dvec3 pixel_ray(const Projection& p, int x, int y) {
  const double ndc_x = (x + 0.5) * 2.0 / p.width - 1.0;
  const double ndc_y = 1.0 - (y + 0.5) * 2.0 / p.height;
  return {ndc_x * static_cast<double>(p.tan_half_fov_x),
          ndc_y * static_cast<double>(p.tan_half_fov_y), -1.0};
}

// Plane n.x = n.point, kept where `keep(hit point)` holds.
Surface plane(glm::dvec3 normal, glm::dvec3 point,
              std::function<bool(const glm::dvec3&)> keep = nullptr,
              std::function<double(const glm::dvec3&)> feature_distance = nullptr) {
  normal = glm::normalize(normal);
  return [=](const glm::dvec3& dir) -> std::optional<Hit> {
    const double denominator = glm::dot(normal, dir);
    if (std::abs(denominator) < 1e-12) return std::nullopt;
    const double t = glm::dot(normal, point) / denominator;
    if (t <= 0.0) return std::nullopt;
    const glm::dvec3 hit = dir * t;
    if (keep && !keep(hit)) return std::nullopt;
    return Hit{t, normal, feature_distance ? feature_distance(hit) : 0.0};
  };
}

struct Scene {
  GBuffer gbuffer;
  std::vector<double> feature_distance;  // per pixel, from the surface that was hit
};

Scene ray_cast(const Projection& p, const std::vector<Surface>& surfaces, double max_depth) {
  Scene scene;
  GBuffer& g = scene.gbuffer;
  g.width = p.width;
  g.height = p.height;
  const std::size_t n = g.pixel_count();
  g.depth.assign(n, 0.0f);
  g.normal.assign(n, kNoNormal);
  scene.feature_distance.assign(n, -1.0);
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      const glm::dvec3 dir = pixel_ray(p, x, y);
      std::optional<Hit> best;
      for (const Surface& surface : surfaces) {
        std::optional<Hit> hit = surface(dir);
        if (hit && (!best || hit->t < best->t)) best = hit;
      }
      if (!best || best->t > max_depth) continue;
      glm::dvec3 normal = best->normal;
      if (glm::dot(normal, dir) > 0.0) normal = -normal;  // face the eye
      const std::size_t i = static_cast<std::size_t>(y) * p.width + x;
      g.depth[i] = static_cast<float>(best->t);
      g.normal[i] = encode_normal(glm::vec3(normal));
      scene.feature_distance[i] = best->crease_distance;
    }
  }
  return scene;
}

// Angle between the face normal and the direction to the eye, degrees.
double incidence_degrees(const Projection& p, const GBuffer& g, int x, int y) {
  const glm::dvec3 to_eye = -glm::normalize(pixel_ray(p, x, y));
  const std::size_t i = static_cast<std::size_t>(y) * p.width + x;
  const glm::dvec3 n(decode_normal(g.normal[i]));
  return std::acos(std::clamp(glm::dot(n, to_eye), -1.0, 1.0)) * 180.0 / kPi;
}

// A corner between two half-planes through (0, 0, -depth) meeting along the x axis direction,
// each seen at 45 degrees: concave (a valley, crease farthest) or convex (a ridge).
Scene corner_scene(const Projection& p, bool concave, double depth = 5.0) {
  const glm::dvec3 crease(0.0, 0.0, -depth);
  const double s = std::sqrt(0.5);
  const auto distance = [crease](const glm::dvec3& h) {
    return std::sqrt((h.y - crease.y) * (h.y - crease.y) + (h.z - crease.z) * (h.z - crease.z));
  };
  const glm::dvec3 up_normal(0.0, s, s), down_normal(0.0, -s, s);
  // Concave: the up-facing face is the floor (below the crease), the down-facing one the wall.
  const auto below = [](const glm::dvec3& h) { return h.y <= 0.0; };
  const auto above = [](const glm::dvec3& h) { return h.y >= 0.0; };
  std::vector<Surface> surfaces;
  if (concave) {
    surfaces = {plane(up_normal, crease, below, distance),
                plane(down_normal, crease, above, distance)};
  } else {
    surfaces = {plane(up_normal, crease, above, distance),
                plane(down_normal, crease, below, distance)};
  }
  return ray_cast(p, surfaces, 1e3);
}

std::vector<float> run_hbao(int threads, SimdRequest simd, const Scene& scene, const Projection& p,
                            const HbaoSettings& s) {
  auto context = test::make_context(threads, simd);
  std::vector<float> ao;
  const Status status = compute_hbao(*context, scene.gbuffer, p, s, ao);
  INFO(status.message());
  REQUIRE(status.ok());
  return ao;
}

std::vector<float> run_ssao(int threads, SimdRequest simd, const Scene& scene, const Projection& p,
                            const SsaoSettings& s) {
  auto context = test::make_context(threads, simd);
  std::vector<float> ao;
  const Status status = compute_ssao(*context, scene.gbuffer, p, s, ao);
  INFO(status.message());
  REQUIRE(status.ok());
  return ao;
}

std::vector<float> run_unsharp(int threads, const Scene& scene, const Projection& p,
                               const UnsharpSettings& s) {
  auto context = test::make_context(threads, SimdRequest::kScalar);
  std::vector<float> ao;
  const Status status = compute_unsharp(*context, scene.gbuffer, p, s, ao);
  INFO(status.message());
  REQUIRE(status.ok());
  return ao;
}

// Every value finite and in [0, 1], and exactly 1 on background pixels.
void require_valid(const std::vector<float>& ao, const GBuffer& g) {
  REQUIRE(ao.size() == g.pixel_count());
  for (std::size_t i = 0; i < ao.size(); ++i) {
    INFO("pixel " << i << " value " << ao[i]);
    REQUIRE(std::isfinite(ao[i]));
    REQUIRE(ao[i] >= 0.0f);
    REQUIRE(ao[i] <= 1.0f);
    const float z = g.depth[i];
    if (!(std::isfinite(z) && z > 0.0f)) REQUIRE(ao[i] == 1.0f);
  }
}

// A plane through (0, 0, -5) whose normal is turned `degrees` away from the view axis, about
// the view-space y axis (tilt_about_x false) or x axis (true); sign picks the side.
Scene tilted_plane(const Projection& p, double degrees, bool tilt_about_x, double sign) {
  const double a = degrees * kPi / 180.0;
  const glm::dvec3 normal = tilt_about_x ? glm::dvec3(0.0, sign * std::sin(a), std::cos(a))
                                         : glm::dvec3(sign * std::sin(a), 0.0, std::cos(a));
  return ray_cast(p, {plane(normal, {0.0, 0.0, -5.0})}, 60.0);
}

// Row averages of k_A over the middle half of the columns, with the mean crease distance.
struct RowProfile {
  std::vector<double> distance, ao;
};
RowProfile row_profile(const Scene& scene, const std::vector<float>& ao, int width, int height,
                       bool rows_above_centre) {
  RowProfile profile;
  const int centre = height / 2;
  // Walk away from the crease row: up (decreasing y) for the upper face, down for the lower.
  for (int k = 0; k < centre; ++k) {
    const int y = rows_above_centre ? centre - 1 - k : centre + k;
    double sum = 0.0, dist = 0.0;
    int count = 0;
    for (int x = width / 4; x < 3 * width / 4; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      if (scene.gbuffer.depth[i] <= 0.0f) continue;
      sum += static_cast<double>(ao[i]);
      dist += scene.feature_distance[i];
      ++count;
    }
    if (count == 0) continue;
    profile.ao.push_back(sum / count);
    profile.distance.push_back(dist / count);
  }
  return profile;
}

}  // namespace

TEST_CASE("HBAO leaves a plane facing the camera open", "[ao][hbao]") {
  const Projection p = make_projection(160, 120);
  const Scene scene = ray_cast(p, {plane({0, 0, 1}, {0, 0, -5})}, 60.0);
  HbaoSettings s;
  s.radius = 1.0f;
  const std::vector<float> ao = run_hbao(1, SimdRequest::kAuto, scene, p, s);
  require_valid(ao, scene.gbuffer);
  // Every sample lies on the plane: its elevation equals the tangent's (0), below t + bias.
  for (float v : ao) REQUIRE(v == 1.0f);
}

TEST_CASE("HBAO leaves tilted planes open up to 80 degrees from the eye ray", "[ao][hbao]") {
  const Projection p = make_projection(160, 120);
  HbaoSettings s;
  s.radius = 1.0f;
  s.steps = 8;
  for (bool about_x : {false, true}) {
    for (double sign : {-1.0, 1.0}) {
      const Scene scene = tilted_plane(p, 80.0, about_x, sign);
      const std::vector<float> ao = run_hbao(2, SimdRequest::kAuto, scene, p, s);
      require_valid(ao, scene.gbuffer);
      // Tolerance: a sample snapped to its pixel centre sits up to half a pixel off the
      // march's slice plane; on a plane seen at 80 degrees that sideways half pixel changes the
      // sample's elevation by tens of degrees when the march runs nearly along the plane's
      // fall line, beyond the 30 degree bias for the shortest steps. Measured: k_A >= 0.99 at
      // <= 80 degrees (0.82 at 87), so: each pixel >= 0.98 and the mean >= 0.999. A wrongly
      // oriented tangent would flip t and darken the whole plane far below that.
      int checked = 0;
      float lowest = 1.0f;
      double sum = 0.0;
      for (int y = 0; y < p.height; ++y) {
        for (int x = 0; x < p.width; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * p.width + x;
          if (scene.gbuffer.depth[i] <= 0.0f) continue;
          if (incidence_degrees(p, scene.gbuffer, x, y) > 80.0) continue;
          lowest = std::min(lowest, ao[i]);
          sum += static_cast<double>(ao[i]);
          ++checked;
        }
      }
      INFO("about_x " << about_x << " sign " << sign << " pixels " << checked << " mean "
                      << sum / checked);
      REQUIRE(checked > 1000);
      REQUIRE(lowest >= 0.98f);
      REQUIRE(sum / checked >= 0.999);
    }
  }
}

TEST_CASE("HBAO darkens a concave crease and recovers beyond R", "[ao][hbao]") {
  const Projection p = make_projection(320, 240);
  const Scene scene = corner_scene(p, true);
  HbaoSettings s;
  s.radius = 1.0f;  // about 40 px at depth 5
  const std::vector<float> ao = run_hbao(2, SimdRequest::kAuto, scene, p, s);
  require_valid(ao, scene.gbuffer);
  for (bool upper : {true, false}) {
    const RowProfile profile = row_profile(scene, ao, p.width, p.height, upper);
    REQUIRE(profile.ao.size() > 20);
    INFO("face " << (upper ? "upper" : "lower") << ": crease row k_A " << profile.ao[0]);
    // Darkest at the crease: the first row (nearest the crease) is the minimum, and clearly dark.
    const double minimum = *std::min_element(profile.ao.begin(), profile.ao.end());
    REQUIRE(profile.ao[0] <= minimum + 0.02);
    REQUIRE(profile.ao[0] < 0.85);  // ~0.76: bias 30 degrees, W(r) falloff
    // Rising with distance: row averages never drop by more than the noise (0.02).
    for (std::size_t k = 1; k < profile.ao.size(); ++k) {
      INFO("row " << k << " distance " << profile.distance[k] << " k_A " << profile.ao[k]);
      REQUIRE(profile.ao[k] >= profile.ao[k - 1] - 0.02);
    }
  }
  // Beyond R from the crease no sample within R lies on the other face: exactly open.
  for (std::size_t i = 0; i < ao.size(); ++i) {
    if (scene.feature_distance[i] > 1.02 * static_cast<double>(s.radius)) {
      INFO("pixel " << i << " distance " << scene.feature_distance[i]);
      REQUIRE(ao[i] >= 0.999f);
    }
  }
}

TEST_CASE("HBAO leaves a convex edge open", "[ao][hbao]") {
  const Projection p = make_projection(320, 240);
  const Scene scene = corner_scene(p, false);
  HbaoSettings s;
  s.radius = 1.0f;
  const std::vector<float> ao = run_hbao(2, SimdRequest::kAuto, scene, p, s);
  require_valid(ao, scene.gbuffer);
  // Samples across the ridge fall below the tangent plane; none may raise the horizon.
  for (float v : ao) REQUIRE(v >= 0.999f);
}

TEST_CASE("SSAO leaves a facing plane and a tilted plane open", "[ao][ssao]") {
  const Projection p = make_projection(160, 120);
  SsaoSettings s;
  s.radius = 1.0f;
  s.samples = 32;
  {
    const Scene scene = ray_cast(p, {plane({0, 0, 1}, {0, 0, -5})}, 60.0);
    const std::vector<float> ao = run_ssao(1, SimdRequest::kAuto, scene, p, s);
    require_valid(ao, scene.gbuffer);
    // Every kernel point lies in front of the plane: not one may count as occluded.
    for (float v : ao) REQUIRE(v == 1.0f);
  }
  for (bool about_x : {false, true}) {
    for (double sign : {-1.0, 1.0}) {
      const Scene scene = tilted_plane(p, 80.0, about_x, sign);
      const std::vector<float> ao = run_ssao(2, SimdRequest::kAuto, scene, p, s);
      require_valid(ao, scene.gbuffer);
      // Tolerance: the slope-scaled bias covers the snapping error up to ~84 degrees, so the
      // pixels seen at <= 80 degrees stay open except for a rare sample on a pixel boundary:
      // at most one sample in 32 (k_A >= 0.96), and 0.995 on average.
      double sum = 0.0;
      int count = 0;
      float lowest = 1.0f;
      for (int y = 0; y < p.height; ++y) {
        for (int x = 0; x < p.width; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * p.width + x;
          if (scene.gbuffer.depth[i] <= 0.0f) continue;
          if (incidence_degrees(p, scene.gbuffer, x, y) > 80.0) continue;
          sum += static_cast<double>(ao[i]);
          lowest = std::min(lowest, ao[i]);
          ++count;
        }
      }
      INFO("about_x " << about_x << " sign " << sign << " mean " << sum / count);
      REQUIRE(count > 1000);
      REQUIRE(lowest >= 0.96f);
      REQUIRE(sum / count >= 0.995);
    }
  }
}

TEST_CASE("SSAO darkens a concave crease, recovers beyond R, and leaves a convex edge open",
          "[ao][ssao]") {
  const Projection p = make_projection(320, 240);
  SsaoSettings s;
  s.radius = 1.0f;
  s.samples = 32;
  const Scene concave = corner_scene(p, true);
  const std::vector<float> ao = run_ssao(2, SimdRequest::kAuto, concave, p, s);
  require_valid(ao, concave.gbuffer);
  for (bool upper : {true, false}) {
    const RowProfile profile = row_profile(concave, ao, p.width, p.height, upper);
    const double minimum = *std::min_element(profile.ao.begin(), profile.ao.end());
    INFO("face " << (upper ? "upper" : "lower") << ": crease row k_A " << profile.ao[0]);
    REQUIRE(profile.ao[0] <= minimum + 0.03);
    REQUIRE(profile.ao[0] < 0.85);
    for (std::size_t k = 1; k < profile.ao.size(); ++k) {
      INFO("row " << k << " distance " << profile.distance[k] << " k_A " << profile.ao[k]);
      REQUIRE(profile.ao[k] >= profile.ao[k - 1] - 0.03);
    }
  }
  for (std::size_t i = 0; i < ao.size(); ++i) {
    if (concave.feature_distance[i] > 1.05 * static_cast<double>(s.radius)) {
      INFO("pixel " << i << " distance " << concave.feature_distance[i]);
      REQUIRE(ao[i] >= 0.96f);  // at most one boundary sample in 32, as on the tilted plane
    }
  }
  const Scene convex = corner_scene(p, false);
  const std::vector<float> open = run_ssao(2, SimdRequest::kAuto, convex, p, s);
  require_valid(open, convex.gbuffer);
  for (float v : open) REQUIRE(v >= 0.96f);
}

TEST_CASE("Unsharp masking darkens a concave crease only", "[ao][unsharp]") {
  const Projection p = make_projection(320, 240);
  UnsharpSettings s;
  s.radius = 0.5f;  // sigma ~10 px at depth 5, taps +-31
  const Scene concave = corner_scene(p, true);
  const std::vector<float> ao = run_unsharp(2, concave, p, s);
  require_valid(ao, concave.gbuffer);
  const RowProfile profile = row_profile(concave, ao, p.width, p.height, true);
  REQUIRE(profile.ao[0] < 0.9);
  REQUIRE(profile.ao.back() >= 0.999);
  const Scene convex = corner_scene(p, false);
  const std::vector<float> open = run_unsharp(2, convex, p, s);
  require_valid(open, convex.gbuffer);
  // A ridge is nearer than its surroundings and a plane's depth is convex in image space, so
  // dD >= 0 (up to rounding). Not within the taps of the image border: there the window is
  // one-sided and a face receding towards the border is darkened (documented limitation).
  constexpr int kMargin = 32;
  for (int y = kMargin; y < p.height - kMargin; ++y) {
    for (int x = kMargin; x < p.width - kMargin; ++x) {
      INFO("pixel " << x << ", " << y);
      REQUIRE(open[static_cast<std::size_t>(y) * p.width + x] >= 0.999f);
    }
  }
}

namespace {

// The crease scene with broken depth sprinkled in: NaN, +-Inf, negative, denormal-tiny.
Scene broken_scene(const Projection& p) {
  Scene scene = corner_scene(p, true);
  Plane<float>& depth = scene.gbuffer.depth;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float specials[] = {nan, inf, -inf, -1.0f, 1e-30f, 1e30f, 0.0f};
  for (std::size_t i = 0; i < depth.size(); i += 7) depth[i] = specials[(i / 7) % 7];
  // and a few broken normal codes: background ones under foreground depth, and codes the
  // encoder never makes (a component of -32768, slightly outside the octahedron)
  for (std::size_t i = 3; i < depth.size(); i += 29) scene.gbuffer.normal[i] = kNoNormal;
  for (std::size_t i = 5; i < depth.size(); i += 31) scene.gbuffer.normal[i] = 0x00008000u;
  for (std::size_t i = 6; i < depth.size(); i += 37) scene.gbuffer.normal[i] = 0x80007FFFu;
  return scene;
}

void require_all_passes_valid(const Scene& scene, const Projection& p, const HbaoSettings& h,
                              const SsaoSettings& s, const UnsharpSettings& u) {
  for (SimdRequest simd : test::available_simd()) {
    require_valid(run_hbao(2, simd, scene, p, h), scene.gbuffer);
    require_valid(run_ssao(2, simd, scene, p, s), scene.gbuffer);
  }
  require_valid(run_unsharp(2, scene, p, u), scene.gbuffer);
}

}  // namespace

TEST_CASE("AO passes survive extreme radii, counts, sizes and broken depth", "[ao]") {
  HbaoSettings h;
  SsaoSettings s;
  UnsharpSettings u;
  SECTION("radius tiny and huge") {
    const Projection p = make_projection(64, 48);
    const Scene scene = corner_scene(p, true);
    for (float radius : {1e-6f, 1e6f, 1e30f}) {
      h.radius = s.radius = u.radius = radius;
      INFO("radius " << radius);
      require_all_passes_valid(scene, p, h, s, u);
    }
    h.radius = s.radius = u.radius = 1e-6f;  // sub-pixel: nothing to occlude
    for (float v : run_hbao(1, SimdRequest::kAuto, scene, p, h)) REQUIRE(v == 1.0f);
  }
  SECTION("1 direction x 1 step and 64 x 64, 1 and 256 samples") {
    const Projection p = make_projection(64, 48);
    const Scene scene = corner_scene(p, true);
    h.directions = h.steps = 1;
    s.samples = 1;
    require_all_passes_valid(scene, p, h, s, u);
    h.directions = h.steps = 64;
    s.samples = 256;
    require_all_passes_valid(scene, p, h, s, u);
  }
  SECTION("1x1 and 4097x17 images") {
    for (auto [w, hgt] : {std::pair{1, 1}, std::pair{4097, 17}, std::pair{9, 1}, std::pair{1, 9}}) {
      const Projection p = make_projection(w, hgt);
      const Scene scene = corner_scene(p, true);
      INFO("size " << w << "x" << hgt);
      require_all_passes_valid(scene, p, h, s, u);
    }
  }
  SECTION("NaN, Inf, negative and tiny depth, broken normals") {
    const Projection p = make_projection(96, 64);
    const Scene scene = broken_scene(p);
    require_all_passes_valid(scene, p, h, s, u);
    h.radius = s.radius = u.radius = 1e6f;
    require_all_passes_valid(scene, p, h, s, u);
  }
  SECTION("empty image") {
    Projection p = make_projection(1, 1);
    p.width = p.height = 0;
    Scene scene;
    require_all_passes_valid(scene, p, h, s, u);
  }
}

TEST_CASE("AO passes reject bad settings and inputs with a message", "[ao]") {
  auto context = test::make_context(1);
  const Projection p = make_projection(16, 8);
  const Scene scene = corner_scene(p, true);
  std::vector<float> ao;
  const auto fails = [](const Status& status, const char* word) {
    INFO(status.message());
    return !status.ok() && status.message().find(word) != std::string::npos;
  };
  HbaoSettings h;
  h.radius = 0.0f;
  CHECK(fails(compute_hbao(*context, scene.gbuffer, p, h, ao), "radius"));
  h = {};
  h.directions = 65;
  CHECK(fails(compute_hbao(*context, scene.gbuffer, p, h, ao), "directions"));
  h = {};
  h.steps = 0;
  CHECK(fails(compute_hbao(*context, scene.gbuffer, p, h, ao), "steps"));
  h = {};
  h.angle_bias = 2.0f;
  CHECK(fails(compute_hbao(*context, scene.gbuffer, p, h, ao), "angle_bias"));
  h = {};
  h.contrast = std::numeric_limits<float>::quiet_NaN();
  CHECK(fails(compute_hbao(*context, scene.gbuffer, p, h, ao), "contrast"));
  SsaoSettings s;
  s.samples = 0;
  CHECK(fails(compute_ssao(*context, scene.gbuffer, p, s, ao), "samples"));
  GBuffer no_normals = scene.gbuffer;
  no_normals.normal.clear();
  CHECK(fails(compute_hbao(*context, no_normals, p, {}, ao), "normals"));
  CHECK(fails(compute_ssao(*context, no_normals, p, {}, ao), "normals"));
  CHECK(compute_unsharp(*context, no_normals, p, {}, ao).ok());  // depth only
  const Projection wrong = make_projection(8, 8);
  CHECK(fails(compute_hbao(*context, scene.gbuffer, wrong, {}, ao), "projection"));
  UnsharpSettings u;
  u.strength = -1.0f;
  CHECK(fails(compute_unsharp(*context, scene.gbuffer, p, u, ao), "strength"));
}

TEST_CASE("AO passes: scalar, AVX2 and AVX-512 agree, thread counts are bit-identical",
          "[ao][threads]") {
  const Projection p = make_projection(203, 61);  // not a multiple of 8: exercises the tails
  Scene scene = corner_scene(p, true, 3.0);
  // add a nearer tilted plate so depth discontinuities appear
  const Scene plate = tilted_plane(p, 40.0, false, 1.0);
  for (std::size_t i = 0; i < scene.gbuffer.pixel_count(); ++i) {
    if (i % 203 < 60 && plate.gbuffer.depth[i] > 0.0f && plate.gbuffer.depth[i] < 2.5f) {
      scene.gbuffer.depth[i] = plate.gbuffer.depth[i];
      scene.gbuffer.normal[i] = plate.gbuffer.normal[i];
    }
  }
  HbaoSettings h;
  h.radius = 0.8f;
  h.directions = 7;
  h.steps = 9;
  SsaoSettings s;
  s.radius = 0.8f;
  s.samples = 24;
  UnsharpSettings u;
  u.radius = 0.8f;

  const std::vector<float> hbao1 = run_hbao(1, SimdRequest::kScalar, scene, p, h);
  const std::vector<float> ssao1 = run_ssao(1, SimdRequest::kScalar, scene, p, s);
  const std::vector<float> unsharp1 = run_unsharp(1, scene, p, u);
  double mean = 0.0;
  for (float v : hbao1) mean += static_cast<double>(v);
  REQUIRE(mean / static_cast<double>(hbao1.size()) < 0.99);  // there is occlusion to compare
  for (int threads : {2, 7}) {
    INFO("threads " << threads);
    CHECK(run_hbao(threads, SimdRequest::kScalar, scene, p, h) == hbao1);
    CHECK(run_ssao(threads, SimdRequest::kScalar, scene, p, s) == ssao1);
    CHECK(run_unsharp(threads, scene, p, u) == unsharp1);
  }
  for (SimdRequest simd : test::vector_simd()) {
    const char* name = simd == SimdRequest::kAvx512 ? "AVX-512" : "AVX2";
    INFO("path " << name);
    const std::vector<float> hbao_wide = run_hbao(1, simd, scene, p, h);
    const std::vector<float> ssao_wide = run_ssao(1, simd, scene, p, s);
    float worst_hbao = 0.0f, worst_ssao = 0.0f;
    for (std::size_t i = 0; i < hbao1.size(); ++i) {
      worst_hbao = std::max(worst_hbao, std::abs(hbao1[i] - hbao_wide[i]));
      worst_ssao = std::max(worst_ssao, std::abs(ssao1[i] - ssao_wide[i]));
    }
    INFO("largest scalar/" << name << " difference: hbao " << worst_hbao << ", ssao "
                           << worst_ssao);
    CHECK(worst_hbao <= 1e-4f);
    CHECK(worst_ssao <= 1e-4f);
    for (int threads : {2, 7}) {
      CHECK(run_hbao(threads, simd, scene, p, h) == hbao_wide);
      CHECK(run_ssao(threads, simd, scene, p, s) == ssao_wide);
    }
  }
}

}  // namespace softao
