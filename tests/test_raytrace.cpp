// The Embree reference AO against closed forms of CONTRACT.md's k_A (see docs/reference_ao.md).
//
// Every occluder here is a plane (or a closed box). A plane at distance h from p whose unit
// normal towards the plane is m is hit by the ray p + t ω at t = h / (ω·m), so within R exactly
// for ω in the spherical cap ω·m > a, a = h / R (half-angle σ, cos σ = a). The occluded part of
// k_A is the cosine-weighted measure of that cap clipped to p's hemisphere:
//   cap above the horizon (θm + σ <= π/2, cos θm = n·m):  (1/π)∫cap n·ω dω = cos θm sin²σ
//   (n·∫cap ω dω = n·m · 2π ∫_{cosσ}^1 μ dμ), and when it crosses the horizon Snyder's formula
//   (1996, as given by Lagarde & de Rousiers, "Moving Frostbite to PBR", 2014 — for a sphere light
//   below the horizon); both are checked against numerical integration below.
// Floor point at distance d from a perpendicular wall: cos θm = 0, a = d / R:
//   k_A = 1 - (acos a - a sqrt(1 - a²)) / π     (a circular segment of the projected unit disk).
// Floor point at distance s from the crease of a V-groove of interior angle α: the second plane is
// at h = s sin α with n·m = cos α (rays above the floor only meet its half above the crease):
//   k_A = 1 - occluded(cos α, s sin α / R),   → (1 - cos α) / 2 as R → ∞.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "softao/raytrace.hpp"
#include "test_util.hpp"

using softao::Camera;
using softao::GBuffer;
using softao::Projection;
using softao::Scene;

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- closed forms -------------------------------------------------------------------------

// Cosine-weighted fraction of the hemisphere around n inside the cap ω·m > a (a in [0, 1]).
double cap_occlusion(double cos_theta, double a) {
  if (a >= 1.0) return 0.0;
  const double sin2_sigma = 1.0 - a * a;
  if (cos_theta * cos_theta >= sin2_sigma) return cos_theta > 0.0 ? cos_theta * sin2_sigma : 0.0;
  const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
  const double x = a / std::sqrt(sin2_sigma);  // cot σ
  const double y = -x * cos_theta / sin_theta;
  const double s = sin_theta * std::sqrt(1.0 - y * y);
  const double integral = (cos_theta * std::acos(y) - x * s) * sin2_sigma + std::atan2(s, x);
  return std::max(0.0, integral / kPi);
}

// The same by integration over the zenith angle: at zenith θ the cap holds the azimuths with
// cos φ > (a - cos θ cos θm) / (sin θ sin θm), an arc of 2 acos(...).
double cap_occlusion_numerical(double cos_theta_m, double a) {
  const double sin_theta_m = std::sqrt(1.0 - cos_theta_m * cos_theta_m);
  constexpr int kSteps = 200000;
  const double step = 0.5 * kPi / kSteps;
  double sum = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const double theta = (i + 0.5) * step;
    const double c = (a - std::cos(theta) * cos_theta_m) / (std::sin(theta) * sin_theta_m);
    const double arc = 2.0 * std::acos(std::clamp(c, -1.0, 1.0));
    sum += std::cos(theta) * std::sin(theta) * arc;
  }
  return sum * step / kPi;
}

double wall_ao(double d_over_r) {
  if (d_over_r >= 1.0) return 1.0;
  const double a = d_over_r;
  return 1.0 - (std::acos(a) - a * std::sqrt(1.0 - a * a)) / kPi;
}

double groove_ao(double alpha, double s_over_r) {
  return 1.0 - cap_occlusion(std::cos(alpha), s_over_r * std::sin(alpha));
}

// ---- scenes -------------------------------------------------------------------------------

void add_quad(Scene& scene, glm::dvec3 corner, glm::dvec3 edge_u, glm::dvec3 edge_v,
              const glm::dmat4& world = glm::dmat4(1.0)) {
  softao::Mesh mesh;
  mesh.name = "quad" + std::to_string(scene.meshes.size());
  for (const glm::dvec3& p : {corner, corner + edge_u, corner + edge_u + edge_v, corner + edge_v}) {
    mesh.positions.push_back(glm::vec3(p));
  }
  mesh.indices = {0, 1, 2, 0, 2, 3};
  scene.meshes.push_back(mesh);
  scene.instances.push_back({static_cast<std::uint32_t>(scene.meshes.size() - 1), world});
}

Scene empty_scene() {
  Scene scene;
  scene.materials.push_back({});
  return scene;
}

// Floor y = 0 (x, z in [-l, l]) and, when `wall`, a wall x = 0 for y in [0, l].
Scene floor_and_wall(double l, bool wall, const glm::dmat4& world = glm::dmat4(1.0)) {
  Scene scene = empty_scene();
  add_quad(scene, {-l, 0, -l}, {0, 0, 2 * l}, {2 * l, 0, 0}, world);
  if (wall) add_quad(scene, {0, 0, -l}, {0, l, 0}, {0, 0, 2 * l}, world);
  return scene;
}

// Floor y = 0 for x in [0, l] and a second plane rising from the crease (the z axis) at angle α.
Scene v_groove(double alpha, double l) {
  Scene scene = empty_scene();
  add_quad(scene, {0, 0, -l}, {0, 0, 2 * l}, {l, 0, 0});
  add_quad(scene, {0, 0, -l}, {l * std::cos(alpha), l * std::sin(alpha), 0}, {0, 0, 2 * l});
  return scene;
}

// The six faces of the box [lo, hi].
Scene closed_box(glm::dvec3 lo, glm::dvec3 hi) {
  Scene scene = empty_scene();
  const glm::dvec3 size = hi - lo;
  const glm::dvec3 ex(size.x, 0, 0), ey(0, size.y, 0), ez(0, 0, size.z);
  add_quad(scene, lo, ex, ez);
  add_quad(scene, lo + ey, ez, ex);
  add_quad(scene, lo, ey, ex);
  add_quad(scene, lo + ez, ex, ey);
  add_quad(scene, lo, ez, ey);
  add_quad(scene, lo + ex, ey, ez);
  return scene;
}

// ---- views --------------------------------------------------------------------------------

struct View {
  Camera camera;
  GBuffer gbuffer;
  Projection projection;
};

glm::dvec3 up_for(const glm::dvec3& forward) {
  return std::abs(forward.y) > 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
}

// A 1×1 view whose single pixel centre looks at `point` from `point + to_eye`, with the G-buffer
// filled analytically (depth = eye distance on the optical axis, `normal` in view space).
View point_view(glm::dvec3 point, glm::dvec3 normal, glm::dvec3 to_eye) {
  View view;
  const double distance = glm::length(to_eye);
  view.camera.eye = point + to_eye;
  view.camera.target = point;
  view.camera.up = up_for(to_eye / distance);
  view.camera.fov_y_deg = 10.0;
  view.camera.znear = 1e-3 * distance;
  view.camera.zfar = 1e3 * distance;
  view.gbuffer.width = view.gbuffer.height = 1;
  view.gbuffer.depth = {static_cast<float>(distance)};
  const glm::dvec3 n = glm::dmat3(view.camera.view()) * normal;
  view.gbuffer.normal = {softao::encode_normal(glm::vec3(n))};
  view.projection.width = view.projection.height = 1;
  view.projection.tan_half_fov_x = view.projection.tan_half_fov_y =
      static_cast<float>(std::tan(5.0 * kPi / 180.0));
  view.projection.znear = static_cast<float>(view.camera.znear);
  view.projection.zfar = static_cast<float>(view.camera.zfar);
  return view;
}

// A width×width view straight down on the floor y = 0 from `eye`; the G-buffer holds the floor's
// analytic depth, and `floor_points` each pixel's world point.
View floor_view(glm::dvec3 eye, double tan_half_fov, int width,
                std::vector<glm::dvec3>& floor_points) {
  View view;
  view.camera.eye = eye;
  view.camera.target = {eye.x, 0.0, eye.z};
  view.camera.up = {0, 0, -1};
  view.camera.fov_y_deg = 2.0 * std::atan(tan_half_fov) * 180.0 / kPi;
  view.camera.znear = 1e-3 * eye.y;
  view.camera.zfar = 1e3 * eye.y;
  view.projection = {width,
                     width,
                     static_cast<float>(tan_half_fov),
                     static_cast<float>(tan_half_fov),
                     static_cast<float>(view.camera.znear),
                     static_cast<float>(view.camera.zfar)};
  view.gbuffer.width = view.gbuffer.height = width;
  const std::size_t count = static_cast<std::size_t>(width) * width;
  view.gbuffer.depth.assign(count, 0.0f);
  view.gbuffer.normal.assign(
      count, softao::encode_normal({0.0f, 0.0f, 1.0f}));  // the floor faces the camera
  floor_points.assign(count, glm::dvec3(0.0));
  const glm::dmat3 rotation(glm::inverse(view.camera.view()));
  const double t = static_cast<double>(view.projection.tan_half_fov_x);
  for (int y = 0; y < width; ++y) {
    for (int x = 0; x < width; ++x) {
      const glm::dvec3 ray_view((x + 0.5) * 2.0 / width - 1.0, 1.0 - (y + 0.5) * 2.0 / width, -1.0);
      const glm::dvec3 ray = rotation * (ray_view * glm::dvec3(t, t, 1.0));
      const double depth = -eye.y / ray.y;  // view depth: the ray has unit length along -Z
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      view.gbuffer.depth[i] = static_cast<float>(depth);
      floor_points[i] = eye + ray * depth;
    }
  }
  return view;
}

struct Tracer {
  std::unique_ptr<softao::Context> context;
  std::unique_ptr<softao::RayTracedAo> ao;
};

Tracer prepared_tracer(const Scene& scene, int threads = 2) {
  Tracer tracer;
  tracer.context = softao::test::make_context(threads);
  tracer.ao = softao::make_embree_ao(*tracer.context);
  const softao::Status status = tracer.ao->prepare(scene);
  INFO(status.message());
  REQUIRE(status.ok());
  return tracer;
}

std::vector<float> trace(Tracer& tracer, const Scene& scene, const View& view, double radius,
                         int samples) {
  std::vector<float> ao;
  const softao::Status status = tracer.ao->compute(
      scene, view.camera, view.gbuffer, view.projection, static_cast<float>(radius), samples, ao);
  INFO(status.message());
  REQUIRE(status.ok());
  REQUIRE(ao.size() == view.gbuffer.pixel_count());
  return ao;
}

float trace_point(Tracer& tracer, const Scene& scene, glm::dvec3 point, glm::dvec3 normal,
                  glm::dvec3 to_eye, double radius, int samples) {
  return trace(tracer, scene, point_view(point, normal, to_eye), radius, samples)[0];
}

}  // namespace

TEST_CASE("closed form of a plane occluder matches numerical integration", "[raytrace]") {
  for (double a : {0.0, 0.1, 0.35, 0.6, 0.9, 0.99}) {
    CHECK(cap_occlusion(0.0, a) == Approx(1.0 - wall_ao(a)).margin(1e-12));
    for (double cos_theta : {-0.8, -0.4, 0.0, 0.2, 0.5, 0.87, 0.999}) {
      INFO("a = " << a << ", cos theta_m = " << cos_theta);
      CHECK(cap_occlusion(cos_theta, a) ==
            Approx(cap_occlusion_numerical(cos_theta, a)).margin(2e-6));
    }
  }
  CHECK(wall_ao(0.0) == Approx(0.5));
  CHECK(wall_ao(1.0) == 1.0);
  CHECK(groove_ao(kPi / 3, 0.0) == Approx((1.0 - std::cos(kPi / 3)) / 2));  // R → ∞ limit
}

TEST_CASE("an open plane is unoccluded", "[raytrace]") {
  const Scene scene = floor_and_wall(10.0, false);
  Tracer tracer = prepared_tracer(scene);
  std::vector<glm::dvec3> points;
  const View view = floor_view({0.3, 2.0, -0.2}, 0.8, 24, points);
  for (float value : trace(tracer, scene, view, 3.0, 64)) REQUIRE(value == 1.0f);
  CHECK(trace_point(tracer, scene, {1, 0, 1}, {0, 1, 0}, {0.5, 0.05, 0}, 5.0, 256) == 1.0f);
}

TEST_CASE("a floor point at distance d from a wall follows the closed form in d/R", "[raytrace]") {
  const double radius = 1.0;
  const Scene scene = floor_and_wall(3.0 * radius, true);
  Tracer tracer = prepared_tracer(scene);
  for (double d : {0.02, 0.1, 0.25, 0.5, 0.75, 0.9, 1.2}) {
    INFO("d/R = " << d);
    const float ao = trace_point(tracer, scene, {d, 0, 0.1}, {0, 1, 0}, {0.3 * d, 0.5 * d, 0.1 * d},
                                 radius, 4096);
    CHECK(ao == Approx(wall_ao(d)).margin(0.005));
  }
}

TEST_CASE("the reference keeps its precision 1e6 units from the origin", "[raytrace]") {
  const double radius = 0.5;
  const glm::dvec3 offset(1e6, -2e6, 3e6);
  glm::dmat4 world(1.0);
  world[3] = glm::dvec4(offset, 1.0);
  const Scene scene = floor_and_wall(3.0 * radius, true, world);
  Tracer tracer = prepared_tracer(scene);
  for (double d : {0.05, 0.3, 0.6}) {
    INFO("d/R = " << d);
    const double dist = d * radius;
    const float ao = trace_point(tracer, scene, offset + glm::dvec3(dist, 0, 0), {0, 1, 0},
                                 {0.2 * dist, 0.6 * dist, 0}, radius, 4096);
    CHECK(ao == Approx(wall_ao(d)).margin(0.005));
  }
  const Scene open = floor_and_wall(3.0 * radius, false, world);
  Tracer open_tracer = prepared_tracer(open);
  CHECK(trace_point(open_tracer, open, offset + glm::dvec3(0.7, 0, -0.4), {0, 1, 0},
                    {0.1, 2.0, 0.0}, radius, 1024) == 1.0f);  // no self-intersection
}

TEST_CASE("the floor of a closed box smaller than R is fully occluded", "[raytrace]") {
  const Scene scene = closed_box({-0.2, 0.0, -0.2}, {0.2, 0.4, 0.2});
  Tracer tracer = prepared_tracer(scene);
  const double radius = 1.0;  // > the box diagonal 0.69
  CHECK(trace_point(tracer, scene, {0, 0, 0}, {0, 1, 0}, {0, 0.2, 0.05}, radius, 1024) == 0.0f);
  CHECK(trace_point(tracer, scene, {0.15, 0, -0.18}, {0, 1, 0}, {-0.05, 0.1, 0.1}, radius, 1024) ==
        0.0f);
  // A wall seen from inside is occluded too, whatever its winding.
  CHECK(trace_point(tracer, scene, {0.2, 0.2, 0}, {-1, 0, 0}, {-0.1, 0, 0.02}, radius, 1024) ==
        0.0f);
}

TEST_CASE("a V-groove follows the closed form along its crease", "[raytrace]") {
  const double radius = 1.0;
  for (double alpha_deg : {45.0, 60.0, 90.0, 120.0, 150.0}) {
    const double alpha = alpha_deg * kPi / 180.0;
    const Scene scene = v_groove(alpha, 4.0 * radius);
    Tracer tracer = prepared_tracer(scene);
    for (double s : {0.01, 0.2, 0.6, 1.5}) {
      INFO("alpha = " << alpha_deg << " deg, s/R = " << s);
      const double clearance = s * std::sin(alpha);  // distance to the second plane
      const float ao =
          trace_point(tracer, scene, {s, 0, 0.3}, {0, 1, 0},
                      {0.2 * clearance, 0.4 * clearance, 0.1 * clearance}, radius, 4096);
      CHECK(ao == Approx(groove_ao(alpha, s)).margin(0.005));
    }
  }
}

TEST_CASE("the error shrinks at least as fast as 1/sqrt(N)", "[raytrace]") {
  const double radius = 1.0;
  const Scene scene = floor_and_wall(3.0 * radius, true);
  Tracer tracer = prepared_tracer(scene);
  std::vector<glm::dvec3> points;
  // Floor points with x in [0.05, 0.95] R in front of the wall, viewed from above.
  const View view = floor_view({0.5, 2.0, 0.0}, 0.45 / 2.0, 40, points);
  double bias = 0.0;
  auto rms_error = [&](int samples) {
    const std::vector<float> ao = trace(tracer, scene, view, radius, samples);
    double sum = 0.0, sum_signed = 0.0;
    for (std::size_t i = 0; i < ao.size(); ++i) {
      const double error = static_cast<double>(ao[i]) - wall_ao(points[i].x / radius);
      sum += error * error;
      sum_signed += error;
    }
    bias = sum_signed / static_cast<double>(ao.size());
    return std::sqrt(sum / static_cast<double>(ao.size()));
  };
  const double rms16 = rms_error(16);
  const double rms256 = rms_error(256);
  INFO("RMS error: " << rms16 << " at 16 rays, " << rms256 << " at 256 rays; bias " << bias);
  CHECK(std::abs(bias) < 5e-4);  // unbiased: no self-intersection, no missed occluders
  CHECK(rms16 > 0.0);
  CHECK(rms16 < 0.125);          // a stratified estimate beats sqrt(0.25 / 16)
  CHECK(rms16 / rms256 >= 4.0);  // sqrt(256 / 16)
}

TEST_CASE("the reference is bit-identical for 1 and 2 threads", "[raytrace][threads]") {
  const Scene scene = v_groove(70.0 * kPi / 180.0, 4.0);
  std::vector<glm::dvec3> points;
  const View view = floor_view({0.6, 1.5, 0.0}, 0.5, 33, points);
  Tracer one = prepared_tracer(scene, 1);
  Tracer two = prepared_tracer(scene, 2);
  const std::vector<float> a = trace(one, scene, view, 0.8, 32);
  const std::vector<float> b = trace(two, scene, view, 0.8, 32);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
  bool varied = false;
  for (float value : a) varied = varied || (value > 0.0f && value < 1.0f);
  CHECK(varied);
}

TEST_CASE("G-buffer coverage decides background and the fallback point", "[raytrace]") {
  const double radius = 1.0;
  const Scene scene = floor_and_wall(3.0, true);
  Tracer tracer = prepared_tracer(scene);
  // Background in the G-buffer: 1, even where the ray would hit the floor.
  View view = point_view({0.3, 0, 0}, {0, 1, 0}, {0.1, 0.2, 0});
  view.gbuffer.depth[0] = 0.0f;
  CHECK(trace(tracer, scene, view, radius, 64)[0] == 1.0f);
  // The ray misses (it passes a point floating in the air, away from the only wall) but the
  // G-buffer has depth there: its point and normal are used, a virtual floor 0.5 R from the wall.
  Scene wall_only = empty_scene();
  add_quad(wall_only, {0, 0, -3}, {0, 3, 0}, {0, 0, 6});
  Tracer wall_tracer = prepared_tracer(wall_only);
  const View fallback = point_view({0.5, 1.0, 0}, {0, 1, 0}, {-0.1, 0.2, 0.05});
  CHECK(trace(wall_tracer, wall_only, fallback, radius, 4096)[0] ==
        Approx(wall_ao(0.5)).margin(0.005));
}

TEST_CASE("the reference reports misuse", "[raytrace]") {
  const Scene scene = floor_and_wall(3.0, true);
  auto context = softao::test::make_context(1);
  auto ao = softao::make_embree_ao(*context);
  const View view = point_view({0.3, 0, 0}, {0, 1, 0}, {0.1, 0.2, 0});
  std::vector<float> out;
  CHECK_FALSE(ao->compute(scene, view.camera, view.gbuffer, view.projection, 1.0f, 16, out).ok());
  REQUIRE(ao->prepare(scene).ok());
  CHECK(softao::ray_trace_scene_info(*ao).triangles == 4u);
  CHECK_FALSE(ao->compute(scene, view.camera, view.gbuffer, view.projection, 0.0f, 16, out).ok());
  CHECK_FALSE(ao->compute(scene, view.camera, view.gbuffer, view.projection, 1.0f, 0, out).ok());
  View wrong = view;
  wrong.projection.width = 2;
  CHECK_FALSE(
      ao->compute(scene, wrong.camera, wrong.gbuffer, wrong.projection, 1.0f, 16, out).ok());
  const Scene other = floor_and_wall(3.0, false);
  CHECK_FALSE(ao->compute(other, view.camera, view.gbuffer, view.projection, 1.0f, 16, out).ok());

  Scene with_nan = empty_scene();
  add_quad(with_nan, {0, 0, 0}, {1, 0, 0}, {0, 0, 1});
  with_nan.meshes[0].positions[1].x = std::numeric_limits<float>::quiet_NaN();  // triangle 0 only
  REQUIRE(ao->prepare(with_nan).ok());
  CHECK(softao::ray_trace_scene_info(*ao).triangles == 1u);
  CHECK(softao::ray_trace_scene_info(*ao).triangles_dropped == 1u);

  Scene broken = empty_scene();
  add_quad(broken, {0, 0, 0}, {1, 0, 0}, {0, 0, 1});
  broken.meshes[0].indices.push_back(7);
  broken.meshes[0].indices.push_back(0);
  broken.meshes[0].indices.push_back(1);
  const softao::Status status = ao->prepare(broken);
  CHECK_FALSE(status.ok());
  CHECK_THAT(status.message(), Catch::Contains("index 7"));
}
