// softao bake and --ao baked: the GLB writer and the loader's per-vertex AO (always), and with
// Embree the baker itself (vertex counts, range, a concave corner darker than an open face,
// thread-count independence) and the commands.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "softao/gltf_writer.hpp"
#include "softao/image.hpp"
#include "softao/scene.hpp"
#include "test_util.hpp"

#ifdef SOFTAO_HAVE_EMBREE
#include "softao/vertex_ao.hpp"
#endif

namespace {

using softao::test::temp_path;

// One double-sided quad (2 triangles) placed twice, the second copy mirrored in x.
softao::Scene quad_scene(bool with_ao) {
  softao::Scene scene;
  scene.materials.push_back(softao::Material{"paint", glm::vec4(0.2f, 0.4f, 0.6f, 1.0f), true});
  softao::Mesh mesh;
  mesh.name = "quad";
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  if (with_ao) mesh.vertex_ao = {0.0f, 0.25f, 0.5f, 1.0f};
  scene.meshes.push_back(mesh);
  scene.instances.push_back({0, glm::dmat4(1.0)});
  scene.instances.push_back({0, glm::scale(glm::dmat4(1.0), glm::dvec3(-1.0, 1.0, 1.0))});
  return scene;
}

int run(const std::string& args, std::string* err = nullptr) {
  const std::string err_path = temp_path("bake_cli.err");
  const std::string command =
      std::string("'") + SOFTAO_CLI_PATH + "' " + args + " >/dev/null 2>'" + err_path + "'";
  const int status = std::system(command.c_str());
  if (err != nullptr) {
    std::ifstream file(err_path);
    err->assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("write_glb round-trips meshes, instances, materials and vertex AO", "[bake]") {
  const softao::Scene scene = quad_scene(true);
  const std::string path = temp_path("bake_roundtrip.glb");
  std::filesystem::remove(path);
  const softao::Status written = softao::write_glb(path, scene);
  INFO(written.message());
  REQUIRE(written.ok());

  softao::Scene loaded;
  const softao::Status status = softao::load_gltf(path, loaded);
  INFO(status.message());
  REQUIRE(status.ok());
  REQUIRE(loaded.instances.size() == 2);
  REQUIRE(loaded.meshes.size() == 1);  // one glTF mesh, instanced twice
  const softao::Mesh& mesh = loaded.meshes[0];
  CHECK(mesh.positions == scene.meshes[0].positions);
  CHECK(mesh.indices == scene.meshes[0].indices);
  CHECK(mesh.vertex_ao == scene.meshes[0].vertex_ao);
  CHECK(loaded.instances[0].world == glm::dmat4(1.0));
  CHECK(loaded.instances[1].world == scene.instances[1].world);
  REQUIRE(loaded.materials.size() >= 1);
  CHECK(loaded.materials[mesh.material].double_sided);
  CHECK(loaded.materials[mesh.material].base_color == glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
}

TEST_CASE("a mesh without vertex AO loads without it; a wrong-length AO is refused", "[bake]") {
  const std::string path = temp_path("bake_plain.glb");
  REQUIRE(softao::write_glb(path, quad_scene(false)).ok());
  softao::Scene loaded;
  REQUIRE(softao::load_gltf(path, loaded).ok());
  REQUIRE(loaded.meshes.size() == 1);
  CHECK(loaded.meshes[0].vertex_ao.empty());

  softao::Scene bad = quad_scene(true);
  bad.meshes[0].vertex_ao.pop_back();
  const std::string bad_path = temp_path("bake_bad.glb");
  std::filesystem::remove(bad_path);
  CHECK_FALSE(softao::write_glb(bad_path, bad).ok());
  CHECK_FALSE(std::filesystem::exists(bad_path));
}

TEST_CASE("the loader reads COLOR_0's red channel as AO when there is no _AO", "[bake]") {
  // Three vertices (a triangle) and COLOR_0 as float vec3: red = 0.25, 0.5, 0.75.
  const float data[] = {0,     0, 0, 1,    0, 0, 0,     1, 0,   // POSITION
                        0.25f, 9, 9, 0.5f, 9, 9, 0.75f, 9, 9};  // COLOR_0 (green/blue unused)
  const std::string bin_path = temp_path("bake_colour.bin");
  {
    std::ofstream bin(bin_path, std::ios::binary);
    bin.write(reinterpret_cast<const char*>(data), sizeof data);
  }
  const std::string path = temp_path("bake_colour.gltf");
  {
    std::ofstream file(path);
    file << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0,"COLOR_0":1}}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
{"bufferView":0,"byteOffset":36,"componentType":5126,"count":3,"type":"VEC3"}],
"bufferViews":[{"buffer":0,"byteLength":72}],
"buffers":[{"byteLength":72,"uri":"bake_colour.bin"}]})";
  }
  softao::Scene loaded;
  const softao::Status status = softao::load_gltf(path, loaded);
  INFO(status.message());
  REQUIRE(status.ok());
  REQUIRE(loaded.meshes.size() == 1);
  CHECK(loaded.meshes[0].vertex_ao == std::vector<float>{0.25f, 0.5f, 0.75f});
}

#ifdef SOFTAO_HAVE_EMBREE

namespace {

// The AO of every vertex of `mesh` within 1e-4 of `where`.
std::vector<float> ao_at(const softao::Mesh& mesh, glm::vec3 where) {
  std::vector<float> values;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (glm::length(mesh.positions[v] - where) < 1e-4f) values.push_back(mesh.vertex_ao[v]);
  }
  return values;
}

}  // namespace

TEST_CASE("baking gives one world-space mesh per instance with AO in [0, 1]", "[bake][raytrace]") {
  softao::Scene scene;
  REQUIRE(softao::make_builtin_scene("cornell", scene).ok());
  auto context = softao::test::make_context(2);
  softao::BakeSettings settings;
  settings.radius = 0.2f;
  settings.samples = 128;
  softao::Scene baked;
  std::uint64_t last_done = 0;
  const softao::Status status = softao::bake_vertex_ao(
      *context, scene, settings, [&](std::uint64_t done, std::uint64_t) { last_done = done; },
      baked);
  INFO(status.message());
  REQUIRE(status.ok());
  REQUIRE(baked.instances.size() == scene.instances.size());
  REQUIRE(baked.meshes.size() == scene.instances.size());
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const softao::Mesh& source = scene.meshes[scene.instances[i].mesh];
    const softao::Mesh& mesh = baked.meshes[baked.instances[i].mesh];
    CHECK(baked.instances[i].world == glm::dmat4(1.0));
    CHECK(mesh.positions.size() == source.positions.size());
    CHECK(mesh.vertex_ao.size() == source.positions.size());
    total += source.positions.size();
    for (float ao : mesh.vertex_ao) {
      CHECK(ao >= 0.0f);
      CHECK(ao <= 1.0f);
    }
  }
  CHECK(last_done == total);

  // Instance 0 holds the floor, ceiling and back wall: the floor-back-left corner is concave
  // (three walls: one quarter of the hemisphere stays open). The tall box's top face is open.
  const std::vector<float> corner = ao_at(baked.meshes[0], {-1.0f, 0.0f, -1.0f});
  REQUIRE_FALSE(corner.empty());
  for (float ao : corner) CHECK(ao < 0.4f);
  const softao::Mesh& tall = baked.meshes[3];
  int top = 0;
  for (std::size_t v = 0; v < tall.positions.size(); ++v) {
    if (std::abs(tall.positions[v].y - 1.2f) < 1e-4f) {
      CHECK(tall.vertex_ao[v] > 0.9f);
      ++top;
    }
  }
  CHECK(top == 4);
  for (float ao : corner) CHECK(ao < tall.vertex_ao[7] - 0.4f);  // corner 7: the top (hi,hi,hi)
}

TEST_CASE("baking is identical for any thread count", "[bake][raytrace][threads]") {
  softao::Scene scene;
  REQUIRE(softao::make_builtin_scene("default", scene).ok());
  softao::BakeSettings settings;
  settings.radius = 0.3f;
  settings.samples = 16;
  softao::Scene one, two;
  auto context1 = softao::test::make_context(1);
  auto context2 = softao::test::make_context(2);
  REQUIRE(softao::bake_vertex_ao(*context1, scene, settings, {}, one).ok());
  REQUIRE(softao::bake_vertex_ao(*context2, scene, settings, {}, two).ok());
  REQUIRE(one.meshes.size() == two.meshes.size());
  for (std::size_t m = 0; m < one.meshes.size(); ++m) {
    CHECK(one.meshes[m].vertex_ao == two.meshes[m].vertex_ao);
  }
}

TEST_CASE("softao bake writes a loadable .glb and render --ao baked shows it", "[bake][cli]") {
  const std::string glb = temp_path("bake_cornell.glb");
  std::filesystem::remove(glb);
  std::string err;
  REQUIRE(run("bake builtin:cornell --samples 64 --threads 2 --out '" + glb + "'", &err) == 0);
  CHECK(err.find("bake: 100%") != std::string::npos);  // the progress line

  softao::Scene source, loaded;
  REQUIRE(softao::make_builtin_scene("cornell", source).ok());
  const softao::Status status = softao::load_gltf(glb, loaded);
  INFO(status.message());
  REQUIRE(status.ok());
  REQUIRE(loaded.instances.size() == source.instances.size());
  for (std::size_t i = 0; i < source.instances.size(); ++i) {
    const softao::Mesh& mesh = loaded.meshes[loaded.instances[i].mesh];
    CHECK(mesh.positions.size() == source.meshes[source.instances[i].mesh].positions.size());
    CHECK(mesh.vertex_ao.size() == mesh.positions.size());
  }
  CHECK(loaded.cameras.size() == source.cameras.size());

  const std::string ao = temp_path("bake_render_ao.pfm");
  std::filesystem::remove(ao);
  REQUIRE(run("render '" + glb + "' --ao baked --camera front --size 64x48 --threads 2 --ao-out '" +
                  ao + "'",
              &err) == 0);
  std::vector<float> pixels;
  int width = 0, height = 0, channels = 0;
  REQUIRE(softao::read_pfm(ao, pixels, width, height, channels).ok());
  REQUIRE(pixels.size() == 64u * 48u);
  float lo = 1.0f, hi = 0.0f;
  for (float value : pixels) {
    lo = std::min(lo, value);
    hi = std::max(hi, value);
  }
  CHECK(lo >= 0.0f);
  CHECK(lo < 0.5f);  // the baked corners show
  CHECK(hi <= 1.0f);

  // A scene without baked AO is a clear one-line error.
  CHECK(run("render builtin:cornell --ao baked --size 16x16", &err) == 2);
  CHECK(err.find("softao bake") != std::string::npos);
  // So is an output that is not .glb.
  CHECK(run("bake builtin:cornell --out x.gltf", &err) == 2);
}

#endif
