// Built-in scenes (and the shared sponza file when present): they load, validate, scale and face
// the right way.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <glm/glm.hpp>

#include "softao/scene.hpp"

using softao::Scene;
using softao::Status;

namespace {

Scene make(const std::string& name) {
  Scene scene;
  Status status = softao::make_builtin_scene(name, scene);
  INFO(name << ": " << status.message());
  REQUIRE(status.ok());
  REQUIRE(scene.validate().ok());
  return scene;
}

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Closed convex meshes (boxes, spheres) must have every face normal pointing away from their
// centre.
void check_outward(const softao::Mesh& mesh) {
  glm::dvec3 centre(0.0);
  for (const glm::vec3& p : mesh.positions) centre += glm::dvec3(p);
  centre /= static_cast<double>(mesh.positions.size());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const glm::dvec3 a(mesh.positions[mesh.indices[3 * t]]);
    const glm::dvec3 b(mesh.positions[mesh.indices[3 * t + 1]]);
    const glm::dvec3 c(mesh.positions[mesh.indices[3 * t + 2]]);
    const glm::dvec3 normal = glm::cross(b - a, c - a);
    INFO(mesh.name << " triangle " << t);
    REQUIRE(glm::length(normal) > 0.0);
    CHECK(glm::dot(normal, (a + b + c) / 3.0 - centre) > 0.0);
  }
}

}  // namespace

TEST_CASE("every listed builtin scene loads, validates and has sane bounds", "[scene]") {
  const auto list = softao::builtin_scene_list();
  REQUIRE(list.size() >= 4);
  for (const auto& [listed, description] : list) {
    CHECK_FALSE(description.empty());
    const std::string name = listed == "city:N" ? "city:3" : listed;
    const Scene scene = make(name);
    INFO(name);
    CHECK(scene.triangle_count() > 0);
    CHECK_FALSE(scene.materials.empty());
    const softao::Bounds bounds = scene.world_bounds();
    REQUIRE_FALSE(bounds.empty);
    CHECK(finite(bounds.min));
    CHECK(finite(bounds.max));
    CHECK(bounds.half_diagonal() > 1.0);
    CHECK(bounds.half_diagonal() < 20.0);
    CHECK(bounds.min.y == Approx(0.0).margin(1e-6));  // everything stands on y = 0
  }
}

TEST_CASE("builtin scenes use distinct material colours", "[scene]") {
  for (const std::string name : {"default", "cornell", "spheres", "city:4"}) {
    const Scene scene = make(name);
    INFO(name);
    REQUIRE(scene.materials.size() >= 2);
    for (std::size_t a = 0; a < scene.materials.size(); ++a) {
      for (std::size_t b = a + 1; b < scene.materials.size(); ++b) {
        CHECK(scene.materials[a].base_color != scene.materials[b].base_color);
      }
    }
  }
}

TEST_CASE("closed builtin meshes face outwards", "[scene]") {
  for (const std::string name : {"default", "cornell", "spheres", "city:2"}) {
    const Scene scene = make(name);
    for (const softao::Mesh& mesh : scene.meshes) {
      const bool closed =
          mesh.positions.size() == 8 || mesh.name.find("sphere") != std::string::npos;
      if (closed) check_outward(mesh);
    }
  }
}

TEST_CASE("spheres rest on the plane", "[scene]") {
  const Scene scene = make("spheres");
  int spheres = 0;
  for (const softao::Mesh& mesh : scene.meshes) {
    if (mesh.name.find("sphere") == std::string::npos) continue;
    ++spheres;
    float lowest = 1e30f;
    for (const glm::vec3& p : mesh.positions) lowest = std::fmin(lowest, p.y);
    CHECK(lowest == Approx(0.0f).margin(1e-5));
  }
  CHECK(spheres >= 3);
}

TEST_CASE("the cornell room is open towards +Z and double-sided", "[scene]") {
  const Scene scene = make("cornell");
  const softao::Bounds bounds = scene.world_bounds();
  CHECK(bounds.max.z == Approx(1.0));
  bool any_double_sided = false;
  for (const softao::Material& material : scene.materials) {
    any_double_sided |= material.double_sided;
  }
  CHECK(any_double_sided);
  // No wall lies in the z = 1 plane: every triangle touching z = 1 is a floor, ceiling or side
  // wall.
  for (const softao::Mesh& mesh : scene.meshes) {
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      int at_front = 0;
      for (int k = 0; k < 3; ++k) {
        at_front += mesh.positions[mesh.indices[3 * t + k]].z > 0.999f ? 1 : 0;
      }
      CHECK(at_front < 3);
    }
  }
  REQUIRE_FALSE(scene.cameras.empty());
}

TEST_CASE("city:N has N² shared-mesh boxes of 12 triangles plus a 2-triangle ground", "[scene]") {
  for (const int n : {1, 2, 7, 64}) {
    const Scene scene = make("city:" + std::to_string(n));
    INFO("N = " << n);
    const std::size_t boxes = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    CHECK(scene.triangle_count() == boxes * 12 + 2);
    CHECK(scene.meshes.size() == 2);  // ground + one shared box
    CHECK(scene.instances.size() == boxes + 1);
    const softao::Bounds bounds = scene.world_bounds();
    CHECK(bounds.max.x - bounds.min.x == Approx(8.2));
    CHECK(bounds.max.y > 0.0);
  }
  // Heights vary, deterministically.
  const Scene a = make("city:16");
  const Scene b = make("city:16");
  REQUIRE(a.instances.size() == b.instances.size());
  double lowest = 1e30, highest = 0.0;
  for (std::size_t i = 0; i < a.instances.size(); ++i) {
    CHECK(a.instances[i].world == b.instances[i].world);
    if (a.instances[i].mesh == a.instances.back().mesh) {
      lowest = std::fmin(lowest, a.instances[i].world[1][1]);
      highest = std::fmax(highest, a.instances[i].world[1][1]);
    }
  }
  CHECK(highest > 2.0 * lowest);
}

TEST_CASE("unknown or malformed builtin names are refused with the valid names", "[scene]") {
  for (const std::string name :
       {"", "foo", "Default", "city", "city:", "city:0", "city:-1", "city:+4", "city:4x",
        "city:2049", "city:99999999999", "city: 4"}) {
    Scene scene;
    Status status = softao::make_builtin_scene(name, scene);
    INFO("'" << name << "' -> " << status.message());
    CHECK_FALSE(status.ok());
    CHECK(status.message().find('\n') == std::string::npos);
    CHECK(status.message().find("'" + name + "'") != std::string::npos);
    CHECK(scene.instances.empty());
  }
  Scene scene;
  const Status unknown = softao::make_builtin_scene("nope", scene);
  for (const char* valid : {"default", "cornell", "spheres", "city:N"}) {
    CHECK(unknown.message().find(valid) != std::string::npos);
  }
}

TEST_CASE("Scene::validate names the culprit", "[scene]") {
  Scene scene = make("default");
  scene.meshes[1].indices[4] = 100000;
  Status status = scene.validate();
  CHECK_FALSE(status.ok());
  CHECK(status.message().find("mesh 1") != std::string::npos);

  scene = make("default");
  scene.meshes[0].material = 99;
  CHECK(scene.validate().message().find("material 99") != std::string::npos);

  scene = make("default");
  scene.instances[2].mesh = 77;
  CHECK(scene.validate().message().find("instance 2") != std::string::npos);

  scene = make("default");
  scene.instances[3].world[3][0] = std::nan("");
  CHECK(scene.validate().message().find("instance 3") != std::string::npos);

  softao::Bounds bounds;
  CHECK(bounds.empty);
  bounds.extend({1, 2, 3});
  bounds.extend({-1, 5, 0});
  CHECK(bounds.min == glm::dvec3(-1, 2, 0));
  CHECK(bounds.max == glm::dvec3(1, 5, 3));
}

#ifdef SOFTAO_HAVE_SPONZA
TEST_CASE("shared sponza.glb loads with its documented triangle count", "[scene][shared]") {
  Scene scene;
  const std::string path = std::string(SOFTAO_SHARED_DIR) + "/scenes/sponza/sponza.glb";
  Status status = softao::load_gltf(path, scene);
  INFO(status.message());
  REQUIRE(status.ok());
  CHECK(scene.triangle_count() == 262087);  // shared/scenes/README.md
  const softao::Bounds bounds = scene.world_bounds();
  CHECK(bounds.min.x == Approx(-26.84).margin(0.01));
  CHECK(bounds.max.y == Approx(23.62).margin(0.01));
  CHECK(scene.instances.size() > scene.meshes.size());  // mesh instancing is kept
  CHECK_FALSE(scene.cameras.empty());
}
#endif
