// Camera conventions and CONTRACT.md's framing rule, each setting defaulted on its own.
#include <catch2/catch.hpp>

#include <cmath>

#include "softao/camera.hpp"

using namespace softao;

namespace {

constexpr double kPi = 3.14159265358979323846;

Scene box_scene(glm::dvec3 lo, glm::dvec3 hi) {
  Scene s;
  s.materials.push_back({});
  Mesh m;
  m.positions = {glm::vec3(lo), glm::vec3(hi.x, lo.y, lo.z), glm::vec3(hi)};
  m.indices = {0, 1, 2};
  s.meshes.push_back(m);
  s.instances.push_back({0, glm::dmat4(1.0)});
  return s;
}

double corner_depth(const Camera& c, const Bounds& b, bool largest) {
  const glm::dmat4 view = c.view();
  double best = largest ? -1e300 : 1e300;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 p((k & 1) ? b.max.x : b.min.x, (k & 2) ? b.max.y : b.min.y,
                       (k & 4) ? b.max.z : b.min.z);
    const double d = -(view * glm::dvec4(p, 1.0)).z;
    best = largest ? std::max(best, d) : std::min(best, d);
  }
  return best;
}

}  // namespace

TEST_CASE("the framing rule of CONTRACT.md", "[camera]") {
  const Scene scene = box_scene({-1, 0, -2}, {3, 2, 4});
  const Bounds b = scene.world_bounds();
  Camera c;
  REQUIRE(resolve_camera(scene, b, {}, 200, 100, c).ok());
  const double fov_y = 60.0 * kPi / 180.0, fov_x = 2 * std::atan(std::tan(fov_y / 2) * 2.0);
  const double distance = b.half_diagonal() / std::sin(std::min(fov_y, fov_x) / 2);
  const glm::dvec3 expected_eye = b.centre() + glm::normalize(glm::dvec3(1, 1, 2)) * distance;
  REQUIRE(glm::length(c.target - b.centre()) < 1e-12);
  REQUIRE(glm::length(c.eye - expected_eye) < 1e-9);
  REQUIRE(c.up == glm::dvec3(0, 1, 0));
  REQUIRE(c.fov_y_deg == 60.0);
  REQUIRE(c.zfar == Approx(1.01 * corner_depth(c, b, true)).epsilon(1e-12));
  REQUIRE(c.znear ==
          Approx(std::max(c.zfar / 1000, 0.99 * corner_depth(c, b, false))).epsilon(1e-12));

  SECTION("each flag is defaulted on its own") {
    CameraRequest r;
    r.target = glm::dvec3(10, 0, 0);
    r.fov_y_deg = 30.0;
    Camera d;
    REQUIRE(resolve_camera(scene, b, r, 200, 100, d).ok());
    REQUIRE(d.target == glm::dvec3(10, 0, 0));
    REQUIRE(d.fov_y_deg == 30.0);
    const double fy = 30.0 * kPi / 180.0, fx = 2 * std::atan(std::tan(fy / 2) * 2.0);
    const glm::dvec3 eye = d.target + glm::normalize(glm::dvec3(1, 1, 2)) *
                                          (b.half_diagonal() / std::sin(std::min(fy, fx) / 2));
    REQUIRE(glm::length(d.eye - eye) < 1e-9);
    r.znear = 0.5;
    REQUIRE(resolve_camera(scene, b, r, 200, 100, d).ok());
    REQUIRE(d.znear == 0.5);
    REQUIRE(d.zfar == Approx(1.01 * corner_depth(d, b, true)).epsilon(1e-12));
  }
  SECTION("an empty scene frames the box [-1,1]^3") {
    const Scene empty;
    Camera e;
    REQUIRE(resolve_camera(empty, empty.world_bounds(), {}, 64, 64, e).ok());
    REQUIRE(glm::length(e.target) < 1e-12);
    const double d = std::sqrt(3.0) / std::sin(30.0 * kPi / 180.0);
    REQUIRE(glm::length(e.eye) == Approx(d).epsilon(1e-12));
  }
}

TEST_CASE("camera validation names the culprit", "[camera]") {
  const Scene scene = box_scene({-1, -1, -1}, {1, 1, 1});
  const Bounds b = scene.world_bounds();
  auto message = [&](CameraRequest r) {
    Camera c;
    const Status s = resolve_camera(scene, b, r, 64, 64, c);
    return s.ok() ? std::string() : s.message();
  };
  CameraRequest r;
  r.fov_y_deg = 1e-320;
  REQUIRE(message(r).rfind("--fov", 0) == 0);
  r = {};
  r.znear = 1e-320;
  REQUIRE(message(r).rfind("--near", 0) == 0);
  r = {};
  r.zfar = 1e300;
  REQUIRE(message(r).rfind("--far", 0) == 0);
  r = {};
  r.eye = glm::dvec3(0, 0, 0);
  r.target = glm::dvec3(0, 0, 0);
  REQUIRE(message(r).find("--eye") != std::string::npos);
  r = {};
  r.eye = glm::dvec3(0, 5, 0);
  r.target = glm::dvec3(0, 0, 0);
  REQUIRE(message(r).rfind("--up", 0) == 0);
  r = {};
  r.scene_camera = "nope";
  REQUIRE(message(r).rfind("--camera", 0) == 0);
  REQUIRE(message({}).empty());
}
