// glTF loader: files written by the test (JSON + base64, .gltf + .bin, .glb) cover each feature
// and each refusal; Debian's assimp test models check real files when they are installed.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "softao/scene.hpp"
#include "test_util.hpp"

using nlohmann::json;
using softao::Scene;
using softao::Status;
using softao::test::base64;

namespace {

constexpr int kU8 = 5121, kU16 = 5123, kU32 = 5125, kFloat = 5126;
constexpr int kStrip = 5, kFan = 6;

void write_file(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary);
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void write_file(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream file(path, std::ios::binary);
  file.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// Builds a glTF document with one binary buffer, written as JSON + data URI, JSON + .bin or GLB.
class Doc {
 public:
  json j = {{"asset", {{"version", "2.0"}}}};
  std::vector<unsigned char> bin;

  template <typename T>
  int view(const std::vector<T>& values, std::size_t stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t offset = bin.size();
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    bin.insert(bin.end(), bytes, bytes + values.size() * sizeof(T));
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}};
    if (stride) v["byteStride"] = stride;
    j["bufferViews"].push_back(v);
    return static_cast<int>(j["bufferViews"].size() - 1);
  }

  int accessor(json a) {
    j["accessors"].push_back(std::move(a));
    return static_cast<int>(j["accessors"].size() - 1);
  }

  int positions(const std::vector<glm::vec3>& points) {
    return accessor({{"bufferView", view(points)},
                     {"componentType", kFloat},
                     {"count", points.size()},
                     {"type", "VEC3"}});
  }

  template <typename T>
  int indices(const std::vector<T>& values, int component_type) {
    return accessor({{"bufferView", view(values)},
                     {"componentType", component_type},
                     {"count", values.size()},
                     {"type", "SCALAR"}});
  }

  int mesh(json primitives) {
    j["meshes"].push_back({{"primitives", std::move(primitives)}});
    return static_cast<int>(j["meshes"].size() - 1);
  }

  int node(json n) {
    j["nodes"].push_back(std::move(n));
    return static_cast<int>(j["nodes"].size() - 1);
  }

  void scene(json roots) { j["scenes"] = json::array({{{"nodes", std::move(roots)}}}); }

  json with_buffer(const std::string& uri) const {
    json out = j;
    if (!bin.empty()) {
      json buffer = {{"byteLength", bin.size()}};
      if (!uri.empty()) buffer["uri"] = uri;
      out["buffers"] = json::array({buffer});
    }
    return out;
  }

  std::string gltf_text() const {
    return with_buffer("data:application/octet-stream;base64," + base64(bin)).dump();
  }

  std::vector<unsigned char> glb() const {
    std::string text = with_buffer("").dump();
    while (text.size() % 4) text += ' ';
    std::vector<unsigned char> padded_bin = bin;
    while (padded_bin.size() % 4) padded_bin.push_back(0);
    std::vector<unsigned char> out;
    const auto u32 = [&out](std::uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
    };
    const std::size_t total =
        12 + 8 + text.size() + (padded_bin.empty() ? 0 : 8 + padded_bin.size());
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    u32(2);
    u32(static_cast<std::uint32_t>(total));
    u32(static_cast<std::uint32_t>(text.size()));
    u32(0x4E4F534Au);
    out.insert(out.end(), text.begin(), text.end());
    if (!padded_bin.empty()) {
      u32(static_cast<std::uint32_t>(padded_bin.size()));
      u32(0x004E4942u);
      out.insert(out.end(), padded_bin.begin(), padded_bin.end());
    }
    return out;
  }

  std::string write_gltf(const std::string& name) const {
    const std::string path = softao::test::temp_path(name + ".gltf");
    write_file(path, gltf_text());
    return path;
  }

  std::string write_glb(const std::string& name) const {
    const std::string path = softao::test::temp_path(name + ".glb");
    write_file(path, glb());
    return path;
  }

  // JSON plus an external .bin next to it.
  std::string write_split(const std::string& name) const {
    write_file(softao::test::temp_path(name + ".bin"), bin);
    const std::string path = softao::test::temp_path(name + ".gltf");
    write_file(path, with_buffer(name + ".bin").dump());
    return path;
  }
};

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// A document with one triangle mesh on one node with the given extra node members.
Doc single_triangle(json node_members = json::object()) {
  Doc doc;
  const int pos = doc.positions(kTriangle);
  const int mesh = doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}}}));
  node_members["mesh"] = mesh;
  doc.node(node_members);
  doc.scene({0});
  return doc;
}

Scene load_ok(const std::string& path) {
  Scene scene;
  Status status = softao::load_gltf(path, scene);
  INFO(path << ": " << status.message());
  REQUIRE(status.ok());
  REQUIRE(scene.validate().ok());
  return scene;
}

// A refusal: one non-empty line naming the file, and nothing left in the scene.
std::string load_error(const std::string& path) {
  Scene scene;
  Status status = softao::load_gltf(path, scene);
  INFO(path << " -> " << status.message());
  REQUIRE_FALSE(status.ok());
  CHECK_FALSE(status.message().empty());
  CHECK(status.message().find('\n') == std::string::npos);
  CHECK(status.message().find(path) != std::string::npos);
  CHECK(scene.meshes.empty());
  CHECK(scene.instances.empty());
  return status.message();
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

glm::dvec3 face_normal(const Scene& scene, std::size_t instance, std::size_t triangle) {
  const softao::Mesh& mesh = scene.meshes[scene.instances[instance].mesh];
  const glm::dmat4& world = scene.instances[instance].world;
  glm::dvec3 p[3];
  for (int k = 0; k < 3; ++k) {
    p[k] = glm::dvec3(world *
                      glm::dvec4(glm::dvec3(mesh.positions[mesh.indices[triangle * 3 + k]]), 1.0));
  }
  return glm::cross(p[1] - p[0], p[2] - p[0]);
}

}  // namespace

TEST_CASE("nested matrix and TRS transforms compose in double precision", "[gltf]") {
  Doc doc;
  const int pos = doc.positions(kTriangle);
  const int mesh = doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}}}));
  const double s = std::sqrt(0.5);
  // Parent: matrix (column-major) = translate(10,0,0) * scale(2). Child: translate(0,1,0) *
  // rotZ(90°).
  doc.node({{"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 10, 0, 0, 1}}, {"children", {1}}});
  doc.node({{"translation", {0, 1, 0}}, {"rotation", {0, 0, s, s}}, {"mesh", mesh}});
  doc.scene({0});
  const Scene scene = load_ok(doc.write_gltf("nested"));
  REQUIRE(scene.instances.size() == 1);
  REQUIRE(scene.triangle_count() == 1);
  // (0,0,0)->(10,2,0), (1,0,0)->(10,4,0), (0,1,0)->(8,2,0).
  const softao::Bounds bounds = scene.world_bounds();
  CHECK_FALSE(bounds.empty);
  CHECK(bounds.min.x == Approx(8.0));
  CHECK(bounds.min.y == Approx(2.0));
  CHECK(bounds.max.x == Approx(10.0));
  CHECK(bounds.max.y == Approx(4.0));
  CHECK(bounds.min.z == Approx(0.0).margin(1e-12));
  CHECK(bounds.max.z == Approx(0.0).margin(1e-12));
}

TEST_CASE("world bounds only count vertices that triangles use", "[gltf]") {
  Doc doc;
  const int pos = doc.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {100, 100, 100}});
  const int idx = doc.indices(std::vector<std::uint16_t>{0, 1, 2}, kU16);
  doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx}}}));
  doc.node({{"mesh", 0}});
  doc.scene({0});
  const Scene scene = load_ok(doc.write_gltf("unreferenced"));
  CHECK(scene.world_bounds().max.x == Approx(1.0));
}

TEST_CASE("strips and fans become lists with glTF winding", "[gltf]") {
  // Zigzag strip and fan in the XY plane, counter-clockwise seen from +Z.
  const std::vector<glm::vec3> strip = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}};
  const std::vector<glm::vec3> fan = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}};
  for (const bool indexed : {false, true}) {
    Doc doc;
    const int strip_pos = doc.positions(strip);
    const int fan_pos = doc.positions(fan);
    json strip_prim = {{"attributes", {{"POSITION", strip_pos}}}, {"mode", kStrip}};
    json fan_prim = {{"attributes", {{"POSITION", fan_pos}}}, {"mode", kFan}};
    if (indexed) {
      strip_prim["indices"] = doc.indices(std::vector<std::uint16_t>{0, 1, 2, 3, 4}, kU16);
      fan_prim["indices"] = doc.indices(std::vector<std::uint8_t>{0, 1, 2, 3, 4}, kU8);
    }
    doc.mesh(json::array({strip_prim, fan_prim}));
    doc.node({{"mesh", 0}});
    doc.scene({0});
    const Scene scene = load_ok(doc.write_gltf(indexed ? "strip_fan_indexed" : "strip_fan"));
    INFO("indexed " << indexed);
    REQUIRE(scene.meshes.size() == 2);
    REQUIRE(scene.instances.size() == 2);
    CHECK(scene.meshes[0].triangle_count() == 3);
    CHECK(scene.meshes[1].triangle_count() == 3);
    CHECK(scene.triangle_count() == 6);
    CHECK(scene.meshes[0].indices == std::vector<std::uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4});
    CHECK(scene.meshes[1].indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4});
    for (std::size_t instance = 0; instance < 2; ++instance) {
      for (std::size_t t = 0; t < 3; ++t) CHECK(face_normal(scene, instance, t).z > 0.0);
    }
  }
}

TEST_CASE("triangle lists drop an incomplete last triangle; points and lines are ignored",
          "[gltf]") {
  Doc doc;
  const int pos = doc.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  const int idx = doc.indices(std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 0}, kU32);
  doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx}},
                        {{"attributes", {{"POSITION", pos}}}, {"mode", 0}},
                        {{"attributes", {{"POSITION", pos}}}, {"mode", 1}},
                        {{"attributes", {{"POSITION", pos}}}, {"mode", 3}}}));
  doc.node({{"mesh", 0}});
  doc.scene({0});
  const Scene scene = load_ok(doc.write_gltf("partial_list"));
  CHECK(scene.meshes.size() == 1);
  CHECK(scene.triangle_count() == 2);
}

TEST_CASE("u8, u16, u32 and missing indices give the same triangles", "[gltf]") {
  const std::vector<glm::vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<std::uint32_t> expected = {0, 1, 2, 0, 2, 3};
  for (const int type : {0, kU8, kU16, kU32}) {
    Doc doc;
    std::vector<glm::vec3> points = quad;
    json prim = {{"attributes", json::object()}};
    if (type == 0) {
      points = {quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]};
    } else if (type == kU8) {
      prim["indices"] = doc.indices(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3}, type);
    } else if (type == kU16) {
      prim["indices"] = doc.indices(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}, type);
    } else {
      prim["indices"] = doc.indices(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}, type);
    }
    prim["attributes"]["POSITION"] = doc.positions(points);
    doc.mesh(json::array({prim}));
    doc.node({{"mesh", 0}});
    doc.scene({0});
    INFO("component type " << type);
    const Scene scene = load_ok(doc.write_split("index_type_" + std::to_string(type)));
    REQUIRE(scene.meshes.size() == 1);
    const softao::Mesh& mesh = scene.meshes[0];
    REQUIRE(mesh.triangle_count() == 2);
    for (std::size_t i = 0; i < 6; ++i) {
      const std::uint32_t want = type == 0 ? static_cast<std::uint32_t>(i) : expected[i];
      CHECK(mesh.indices[i] == want);
      CHECK(mesh.positions[mesh.indices[i]] == quad[expected[i]]);
    }
  }
}

TEST_CASE("interleaved vertex buffers honour byteStride and byteOffset", "[gltf]") {
  // Each vertex: position (3 floats) then normal (3 floats) then 8 bytes of padding: stride 32.
  const std::vector<glm::vec3> points = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  std::vector<float> interleaved;
  for (const glm::vec3& p : points) {
    interleaved.insert(interleaved.end(), {p.x, p.y, p.z, 0.0f, 0.0f, 1.0f, -1.0f, -1.0f});
  }
  Doc doc;
  const int view = doc.view(interleaved, 32);
  const int pos = doc.accessor(
      {{"bufferView", view}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}});
  const int nrm = doc.accessor({{"bufferView", view},
                                {"byteOffset", 12},
                                {"componentType", kFloat},
                                {"count", 3},
                                {"type", "VEC3"}});
  doc.mesh(json::array({{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}}}));
  doc.node({{"mesh", 0}});
  doc.scene({0});
  const Scene scene = load_ok(doc.write_gltf("interleaved"));
  REQUIRE(scene.meshes.size() == 1);
  CHECK(scene.meshes[0].positions == points);

  // The same accessor with a stride smaller than a VEC3 is refused.
  doc.j["bufferViews"][0]["byteStride"] = 8;
  const std::string message = load_error(doc.write_gltf("stride_too_small"));
  CHECK(contains(message, "byteStride"));
}

TEST_CASE("sparse accessors are applied, with and without a base bufferView", "[gltf]") {
  Doc doc;
  const int pos = doc.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  const int sparse_indices = doc.view(std::vector<std::uint16_t>{1, 3});
  const int sparse_values = doc.view(std::vector<glm::vec3>{{5, 0, 0}, {5, 5, 0}});
  doc.j["accessors"][pos]["sparse"] = {
      {"count", 2},
      {"indices", {{"bufferView", sparse_indices}, {"componentType", kU16}}},
      {"values", {{"bufferView", sparse_values}}}};
  // A zero-filled accessor whose second vertex is set by sparse data only.
  const int zero_indices = doc.view(std::vector<std::uint8_t>{2, 0, 0, 0});
  const int zero_values = doc.view(std::vector<glm::vec3>{{0, 7, 0}});
  const int zeros =
      doc.accessor({{"componentType", kFloat},
                    {"count", 3},
                    {"type", "VEC3"},
                    {"sparse",
                     {{"count", 1},
                      {"indices", {{"bufferView", zero_indices}, {"componentType", kU8}}},
                      {"values", {{"bufferView", zero_values}}}}}});
  doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}, {"mode", kStrip}},
                        {{"attributes", {{"POSITION", zeros}}}}}));
  doc.node({{"mesh", 0}});
  doc.scene({0});
  const Scene scene = load_ok(doc.write_glb("sparse"));
  REQUIRE(scene.meshes.size() == 2);
  CHECK(scene.meshes[0].positions ==
        std::vector<glm::vec3>{{0, 0, 0}, {5, 0, 0}, {0, 1, 0}, {5, 5, 0}});
  CHECK(scene.meshes[1].positions == std::vector<glm::vec3>{{0, 0, 0}, {0, 0, 0}, {0, 7, 0}});

  // A sparse index past the accessor's count is refused.
  Doc bad = doc;
  bad.j["accessors"][zeros]["sparse"]["count"] = 1;
  bad.bin[static_cast<std::size_t>(bad.j["bufferViews"][zero_indices]["byteOffset"].get<int>())] =
      9;
  CHECK(contains(load_error(bad.write_glb("sparse_bad_index")), "sparse index 9"));
}

TEST_CASE("a mirroring node keeps its negative determinant", "[gltf]") {
  const Scene scene = load_ok(single_triangle({{"scale", {-1, 1, 1}}}).write_gltf("mirror"));
  REQUIRE(scene.instances.size() == 1);
  CHECK(glm::determinant(scene.instances[0].world) == Approx(-1.0));
  CHECK(face_normal(scene, 0, 0).z < 0.0);  // the mesh-space CCW triangle now winds clockwise
  CHECK(scene.world_bounds().min.x == Approx(-1.0));
}

TEST_CASE("a file without scenes draws every root node", "[gltf]") {
  Doc doc;
  const int pos = doc.positions(kTriangle);
  doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}}}));
  doc.node({{"mesh", 0}, {"children", {1}}});
  doc.node({{"mesh", 0}, {"translation", {0, 0, 5}}});
  doc.node({{"mesh", 0}, {"translation", {0, 0, -5}}});
  // No "scenes": roots are nodes 0 and 2; node 1 is drawn once, as node 0's child.
  const Scene scene = load_ok(doc.write_gltf("no_scenes"));
  CHECK(scene.meshes.size() == 1);
  CHECK(scene.instances.size() == 3);
  CHECK(scene.world_bounds().min.z == Approx(-5.0));
  CHECK(scene.world_bounds().max.z == Approx(5.0));
}

TEST_CASE("the named default scene is the one drawn", "[gltf]") {
  Doc doc = single_triangle();
  doc.node({{"mesh", 0}, {"translation", {0, 0, 9}}});
  doc.j["scenes"].push_back({{"nodes", {1}}});
  doc.j["scene"] = 1;
  const Scene scene = load_ok(doc.write_gltf("scene_one"));
  REQUIRE(scene.instances.size() == 1);
  CHECK(scene.world_bounds().min.z == Approx(9.0));
  doc.j["scene"] = 7;
  CHECK(contains(load_error(doc.write_gltf("scene_missing")), "scene 7"));
}

TEST_CASE("one Mesh per glTF primitive, shared by every node that uses it", "[gltf]") {
  Doc doc;
  const int pos = doc.positions(kTriangle);
  doc.mesh(
      json::array({{{"attributes", {{"POSITION", pos}}}}, {{"attributes", {{"POSITION", pos}}}}}));
  doc.node({{"mesh", 0}});
  doc.node({{"mesh", 0}, {"translation", {3, 0, 0}}});
  doc.scene({0, 1});
  const Scene scene = load_ok(doc.write_gltf("shared_mesh"));
  CHECK(scene.meshes.size() == 2);
  CHECK(scene.instances.size() == 4);
  CHECK(scene.triangle_count() == 4);
}

TEST_CASE("materials: baseColorFactor, doubleSided, glTF's default material", "[gltf]") {
  Doc doc;
  const int pos = doc.positions(kTriangle);
  doc.j["materials"] =
      json::array({{{"name", "red"},
                    {"doubleSided", true},
                    {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 0.5}}}}}});
  doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}, {"material", 0}},
                        {{"attributes", {{"POSITION", pos}}}}}));
  doc.node({{"mesh", 0}});
  doc.scene({0});
  const Scene scene = load_ok(doc.write_gltf("materials"));
  REQUIRE(scene.materials.size() == 2);
  REQUIRE(scene.meshes.size() == 2);
  const softao::Material& red = scene.materials[scene.meshes[0].material];
  CHECK(red.name == "red");
  CHECK(red.double_sided);
  CHECK(red.base_color == glm::vec4(1, 0, 0, 0.5f));
  const softao::Material& fallback = scene.materials[scene.meshes[1].material];
  CHECK(scene.meshes[1].material == 1);
  CHECK_FALSE(fallback.double_sided);
  CHECK(fallback.base_color == glm::vec4(1.0f));

  // Without any material the scene still has exactly one (the default).
  const Scene plain = load_ok(single_triangle().write_gltf("no_material"));
  REQUIRE(plain.materials.size() == 1);
  CHECK_FALSE(plain.materials[0].double_sided);

  doc.j["meshes"][0]["primitives"][0]["material"] = 4;
  CHECK(contains(load_error(doc.write_gltf("material_missing")), "material 4"));
}

TEST_CASE("perspective camera nodes become scene cameras", "[gltf]") {
  Doc doc = single_triangle();
  doc.j["cameras"] = json::array(
      {{{"type", "perspective"}, {"name", "cam"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}},
       {{"type", "orthographic"},
        {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}}});
  doc.node({{"name", "viewpoint"}, {"camera", 0}, {"translation", {1, 2, 3}}});
  doc.node({{"camera", 1}});
  doc.node({{"camera", 0}, {"children", json::array()}});
  doc.j["nodes"][0]["children"] = {1, 2, 3};
  const Scene scene = load_ok(doc.write_gltf("cameras"));
  REQUIRE(scene.cameras.size() == 2);  // the orthographic one is skipped
  const softao::SceneCamera& camera = scene.cameras[0];
  CHECK(camera.name == "viewpoint");
  CHECK(camera.yfov == Approx(0.7));
  CHECK(camera.znear == Approx(0.1));
  CHECK(camera.zfar == 0.0);  // absent: infinite
  CHECK(camera.world[3] == glm::dvec4(1, 2, 3, 1));
  CHECK(scene.cameras[1].name == "cam");  // unnamed node: the camera's own name
}

TEST_CASE("KHR_mesh_quantization integer positions", "[gltf]") {
  Doc doc;
  const int view = doc.view(std::vector<std::int16_t>{0, 0, 0, 0, 0, 32767, 0, 0, -32767, 0, 0, 0});
  const int pos = doc.accessor({{"bufferView", view},
                                {"componentType", 5122},
                                {"normalized", true},
                                {"count", 3},
                                {"type", "VEC3"},
                                {"byteOffset", 0}});
  doc.j["bufferViews"][view]["byteStride"] = 8;
  doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}}}));
  doc.node({{"mesh", 0}});
  doc.scene({0});
  // Without the extension declared, integer positions are refused, naming the extension.
  CHECK(contains(load_error(doc.write_gltf("quantized_undeclared")), "KHR_mesh_quantization"));
  doc.j["extensionsUsed"] = {"KHR_mesh_quantization"};
  doc.j["extensionsRequired"] = {"KHR_mesh_quantization"};
  const Scene scene = load_ok(doc.write_gltf("quantized"));
  REQUIRE(scene.meshes.size() == 1);
  CHECK(scene.meshes[0].positions == std::vector<glm::vec3>{{0, 0, 0}, {0, 1, 0}, {-1, 0, 0}});
}

TEST_CASE("baked vertex AO comes from _AO, else COLOR_0's red channel", "[gltf]") {
  Doc doc;
  const int pos = doc.positions(kTriangle);
  const int ao = doc.accessor({{"bufferView", doc.view(std::vector<float>{0.25f, 0.5f, 2.0f})},
                               {"componentType", kFloat},
                               {"count", 3},
                               {"type", "SCALAR"}});
  const int colour = doc.accessor(
      {{"bufferView", doc.view(std::vector<std::uint8_t>{255, 0, 0, 255, 0, 9, 9, 9, 51, 1, 1, 1})},
       {"componentType", kU8},
       {"normalized", true},
       {"count", 3},
       {"type", "VEC4"}});
  doc.mesh(json::array({{{"attributes", {{"POSITION", pos}, {"_AO", ao}, {"COLOR_0", colour}}}},
                        {{"attributes", {{"POSITION", pos}, {"COLOR_0", colour}}}},
                        {{"attributes", {{"POSITION", pos}}}}}));
  doc.node({{"mesh", 0}});
  doc.scene({0});
  const Scene scene = load_ok(doc.write_gltf("vertex_ao"));
  REQUIRE(scene.meshes.size() == 3);
  CHECK(scene.meshes[0].vertex_ao == std::vector<float>{0.25f, 0.5f, 1.0f});  // clamped to [0, 1]
  CHECK(scene.meshes[1].vertex_ao == std::vector<float>{1.0f, 0.0f, 0.2f});
  CHECK(scene.meshes[2].vertex_ao.empty());

  doc.j["accessors"][ao]["count"] = 2;
  CHECK(contains(load_error(doc.write_gltf("vertex_ao_count")), "_AO"));
}

TEST_CASE("GLB files and in-memory data load like their JSON twins", "[gltf]") {
  Doc doc = single_triangle({{"translation", {0, 0, 2}}});
  const Scene from_glb = load_ok(doc.write_glb("twin"));
  const Scene from_json = load_ok(doc.write_gltf("twin"));
  CHECK(from_glb.triangle_count() == 1);
  CHECK(from_glb.meshes[0].positions == from_json.meshes[0].positions);
  CHECK(from_glb.instances[0].world == from_json.instances[0].world);

  const std::vector<unsigned char> glb = doc.glb();
  Scene scene;
  // binary=false, but the GLB magic says otherwise.
  REQUIRE(softao::load_gltf_from_memory(glb.data(), glb.size(), "", false, scene).ok());
  CHECK(scene.triangle_count() == 1);
  const std::string text = doc.gltf_text();
  REQUIRE(softao::load_gltf_from_memory(reinterpret_cast<const unsigned char*>(text.data()),
                                        text.size(), "", false, scene)
              .ok());
  CHECK(scene.triangle_count() == 1);
  CHECK_FALSE(softao::load_gltf_from_memory(nullptr, 0, "", true, scene).ok());
}

TEST_CASE("hostile GLB containers are refused before parsing", "[gltf]") {
  const std::vector<unsigned char> glb = single_triangle().glb();
  const auto refuse = [](std::vector<unsigned char> bytes, const std::string& name) {
    const std::string path = softao::test::temp_path(name + ".glb");
    write_file(path, bytes);
    return load_error(path);
  };
  const auto patch_u32 = [](std::vector<unsigned char>& bytes, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
      bytes[at + static_cast<std::size_t>(i)] = static_cast<unsigned char>(v >> (8 * i));
    }
  };
  std::vector<unsigned char> bytes = glb;
  patch_u32(bytes, 8, 0xFFFFFFF0u);  // declared length beyond the file
  CHECK(contains(refuse(bytes, "glb_length"), "exceeds the file size"));
  bytes = glb;
  patch_u32(bytes, 12, 0x7FFFFFF0u);  // JSON chunk longer than the file
  CHECK(contains(refuse(bytes, "glb_json_chunk"), "JSON chunk"));
  bytes = glb;
  const std::uint32_t json_length =
      glb[12] | (glb[13] << 8) | (glb[14] << 16) | (static_cast<std::uint32_t>(glb[15]) << 24);
  patch_u32(bytes, 20 + json_length, 0x7FFFFFF0u);  // BIN chunk longer than the file
  CHECK(contains(refuse(bytes, "glb_bin_chunk"), "BIN chunk"));
  bytes.assign(glb.begin(), glb.begin() + 10);
  CHECK(contains(refuse(bytes, "glb_short"), "too short"));

  // Every truncation and a deterministic set of byte corruptions: never a crash.
  Scene scene;
  for (std::size_t length = 0; length < glb.size(); ++length) {
    CHECK_FALSE(softao::load_gltf_from_memory(glb.data(), length, "", true, scene).ok());
  }
  std::uint32_t seed = 12345;
  for (int trial = 0; trial < 3000; ++trial) {
    bytes = glb;
    for (int flips = 0; flips < 3; ++flips) {
      seed = seed * 1664525u + 1013904223u;
      bytes[(seed >> 8) % bytes.size()] = static_cast<unsigned char>(seed >> 24);
    }
    Status status = softao::load_gltf_from_memory(bytes.data(), bytes.size(), "", true, scene);
    if (!status.ok()) {
      CHECK(status.message().find('\n') == std::string::npos);
    } else {
      CHECK(scene.validate().ok());
    }
  }
}

TEST_CASE("refusals name the file and the culprit in one line", "[gltf]") {
  SECTION("missing file") {
    CHECK(contains(load_error(softao::test::temp_path("does_not_exist.gltf")), "cannot open"));
  }
  SECTION("malformed JSON") {
    const std::string path = softao::test::temp_path("malformed.gltf");
    write_file(path, std::string("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {] }"));
    CHECK(contains(load_error(path), "malformed JSON"));
  }
  SECTION("absurdly nested JSON") {
    const std::string path = softao::test::temp_path("deep_json.gltf");
    write_file(path, "{\"asset\": {\"version\": \"2.0\"}, \"extras\": " + std::string(100000, '[') +
                         std::string(100000, ']') + "}");
    CHECK(contains(load_error(path), "nested deeper"));
  }
  SECTION("unsupported required extensions are named") {
    Doc doc = single_triangle();
    doc.j["extensionsUsed"] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression"};
    doc.j["extensionsRequired"] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression"};
    const std::string message = load_error(doc.write_gltf("draco"));
    CHECK(contains(message, "KHR_draco_mesh_compression"));
    CHECK(contains(message, "EXT_meshopt_compression"));
  }
  SECTION("non-finite positions") {
    for (const float bad :
         {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
          -std::numeric_limits<float>::infinity()}) {
      Doc doc;
      doc.positions({{0, 0, 0}});  // accessor 0, unused
      const int pos = doc.positions({{0, 0, 0}, {1, bad, 0}, {0, 1, 0}});
      doc.mesh(json::array({{{"attributes", {{"POSITION", 0}}}}}));
      doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}}}));
      doc.node({{"mesh", 1}});
      doc.scene({0});
      CHECK(contains(load_error(doc.write_glb("nonfinite")),
                     "non-finite position in accessor 1 of mesh 1"));
    }
  }
  SECTION("accessor beyond its bufferView, even with a huge count") {
    for (const std::uint64_t count :
         {std::uint64_t{4}, std::uint64_t{1} << 40, std::uint64_t{0xFFFFFFFFFFFFull}}) {
      Doc doc = single_triangle();
      doc.j["accessors"][0]["count"] = count;
      CHECK(contains(load_error(doc.write_gltf("accessor_range")), "out of range of bufferView"));
    }
    Doc doc = single_triangle();
    doc.j["accessors"][0]["byteOffset"] = 8;
    CHECK(contains(load_error(doc.write_gltf("accessor_offset")), "out of range"));
  }
  SECTION("zero-filled accessor with an absurd count") {
    Doc doc = single_triangle();
    doc.j["accessors"][0].erase("bufferView");
    doc.j["accessors"][0]["count"] = std::uint64_t{1} << 40;
    CHECK(contains(load_error(doc.write_gltf("zero_count")), "without a bufferView"));
  }
  SECTION("bufferView beyond its buffer") {
    Doc doc = single_triangle();
    doc.j["bufferViews"][0]["byteLength"] = 4096;
    CHECK(contains(load_error(doc.write_glb("view_range")), "bufferView 0"));
  }
  SECTION("index values past the vertex count") {
    Doc doc;
    const int pos = doc.positions(kTriangle);
    const int idx = doc.indices(std::vector<std::uint16_t>{0, 1, 3}, kU16);
    doc.mesh(json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx}}}));
    doc.node({{"mesh", 0}});
    doc.scene({0});
    CHECK(contains(load_error(doc.write_gltf("index_range")), "index value 3 >= vertex count 3"));
  }
  SECTION("bad component types") {
    Doc doc = single_triangle();
    doc.j["accessors"][0]["componentType"] = 5130;  // double: not glTF
    CHECK(contains(load_error(doc.write_gltf("bad_position_type")), "component type 5130"));
    Doc indexed;
    const int pos = indexed.positions(kTriangle);
    const int idx = indexed.indices(std::vector<std::uint32_t>{0, 1, 2}, kU32);
    indexed.j["accessors"][idx]["componentType"] = kFloat;
    indexed.mesh(json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx}}}));
    indexed.node({{"mesh", 0}});
    indexed.scene({0});
    CHECK(contains(load_error(indexed.write_gltf("bad_index_type")), "component type 5126"));
  }
  SECTION("cyclic and doubly-parented node graphs") {
    Doc doc = single_triangle({{"children", {1}}});
    doc.node({{"children", {0}}});
    CHECK(contains(load_error(doc.write_gltf("cycle")), "cyclic node graph at node 0"));
    Doc self = single_triangle({{"children", {0}}});
    CHECK(contains(load_error(self.write_gltf("self_cycle")), "cyclic"));
    Doc twice = single_triangle({{"children", {1, 1}}});
    twice.node(json::object());
    CHECK(contains(load_error(twice.write_gltf("two_parents")), "node 1"));
  }
  SECTION("absurdly deep hierarchies") {
    Doc doc = single_triangle({{"children", {1}}});
    for (int n = 1; n < 3000; ++n) {
      doc.node(n + 1 < 3000 ? json{{"children", {n + 1}}} : json::object());
    }
    CHECK(contains(load_error(doc.write_gltf("deep")), "deeper than"));
  }
  SECTION("non-finite node transforms") {
    Doc doc = single_triangle({{"scale", {1e300, 1, 1}}, {"children", {1}}});
    doc.node({{"scale", {1e300, 1, 1}}, {"mesh", 0}});
    CHECK(contains(load_error(doc.write_gltf("overflow")), "non-finite"));
    Doc zero = single_triangle({{"rotation", {0, 0, 0, 0}}});
    CHECK(contains(load_error(zero.write_gltf("zero_quat")), "rotation"));
  }
  SECTION("data URIs with bad base64") {
    Doc doc = single_triangle();
    std::string text = doc.gltf_text();
    const std::size_t at = text.find("base64,") + 7 + 5;
    text[at] = '*';
    const std::string path = softao::test::temp_path("bad_base64.gltf");
    write_file(path, text);
    load_error(path);
  }
  SECTION("external files outside the scene folder, or missing") {
    for (const char* uri :
         {"../outside.bin", "sub/../../outside.bin", "/etc/passwd", "%2e%2e/outside.bin"}) {
      Doc doc = single_triangle();
      json j = doc.with_buffer(uri);
      const std::string path = softao::test::temp_path("escape.gltf");
      write_file(path, j.dump());
      INFO(uri);
      CHECK(contains(load_error(path), "refused"));
    }
    Doc doc = single_triangle();
    const std::string path = softao::test::temp_path("missing_bin.gltf");
    write_file(path, doc.with_buffer("nothing_here.bin").dump());
    CHECK(contains(load_error(path), "nothing_here.bin"));
  }
  SECTION("members of the wrong type") {
    Doc doc = single_triangle();
    doc.j["nodes"][0]["mesh"] = "zero";
    CHECK(contains(load_error(doc.write_gltf("wrong_type")), "nodes[0].mesh"));
  }
}

TEST_CASE("a POSITION accessor with no elements is refused without undefined behaviour", "[gltf]") {
  // Found by fuzz_gltf (CI, 2026-12-16): count 0 made the loader memcpy from a null pointer,
  // which UBSan reports even for 0 bytes. Under the sanitizer build this test fails without the
  // guard; everywhere it checks the one-line refusal.
  const std::string text =
      R"json({"accessors":[{"bufferView":0,"componentType":5126,"count":0,"type":"VEC3","max":[0.5,0.5,0.0],"min":[-0.5,-0.5,0.0],"name":"Positions Accessor"},{"bufferView":1,"componentType":5125,"count":6,"type":"SCALAR","name":"Indices Accessor"}],"asset":{"generator":"glTF Asset Generator","version":"2.0"},"buffers":[{"uri":"data:application/octet-stream;base64,AAAAPwAAAL8AAAAAAAAAvwAAAL8AAAAAAAAAvwAAAD8AAAAAAAAAPwAAAD8AAAAAAQAAAAAAAAADAAAAAQAAAAMAAAACAAAA","byteLength":72}],"bufferViews":[{"buffer":0,"byteLength":48,"name":"Positions"},{"buffer":0,"byteOffset":48,"byteLength":24,"name":"Indices"}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"nodes":[{"mesh":0}],"scene":0,"scenes":[{"nodes":[0]}]})json";
  Scene scene;
  const Status status = softao::load_gltf_from_memory(
      reinterpret_cast<const unsigned char*>(text.data()), text.size(), "", false, scene);
  REQUIRE_FALSE(status.ok());
  INFO(status.message());
  REQUIRE(status.message().find("index value 1 >= vertex count 0") != std::string::npos);
  REQUIRE(status.message().find('\n') == std::string::npos);
}

TEST_CASE("external buffers next to the file load from the scene folder", "[gltf]") {
  const Scene scene = load_ok(single_triangle().write_split("split"));
  CHECK(scene.triangle_count() == 1);
}

#ifdef SOFTAO_HAVE_ASSIMP_MODELS
// Debian's assimp-testmodels glTF2 files. The expected triangle counts were derived
// independently by a small Python script (json + struct): walk the default scene's node tree
// (all root nodes without scenes), count TRIANGLES as indexCount/3 and STRIP/FAN as
// indexCount-2 (vertex count without indices), skip points/lines, and check index ranges and
// finite positions. The "error" rows were each inspected by hand; the comment says why.
TEST_CASE("Debian assimp glTF2 test models", "[gltf][assimp]") {
  struct Expected {
    const char* file;
    long triangles;  // -1: must be refused
    const char* why;
  };
  const Expected kTable[] = {
      {"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 121496, ""},
      {"BoxBadNormals-glTF-Binary/BoxBadNormals.glb", 12, ""},
      {"BoxTexcoords-glTF/boxTexcoords.gltf", 12, ""},
      {"BoxTextured-glTF-Binary/BoxTextured.glb", 12, ""},
      {"BoxTextured-glTF-Embedded/BoxTextured.gltf", 12, ""},
      {"BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", 12, ""},
      {"BoxTextured-glTF/BoxTextured.gltf", 12, ""},
      {"ClearCoat-glTF/ClearCoatTest.gltf", 37116, ""},
      {"TestNoRootNode/NoScene.gltf", 0, ""},
      {"TestNoRootNode/SceneWithoutNodes.gltf", 0, ""},
      {"cameras/Cameras.gltf", 2, ""},
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", 0, ""},  // points
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf", 0, ""},  // lines
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_02.gltf", 0, ""},  // line loop
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_03.gltf", 0, ""},  // line strip
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf", 2,
       ""},  // triangle strip
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", 2,
       ""},  // triangle fan
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", 2, ""},  // triangles
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_07.gltf", 0,
       ""},  // points, u32 indices
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_08.gltf", 0,
       ""},  // lines, u32 indices
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_09.gltf", 0,
       ""},  // line loop, u32 indices
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_10.gltf", 0,
       ""},  // line strip, u32 indices
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_11.gltf", 2,
       ""},  // strip, u32 indices
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf", 2,
       ""},  // fan, u32 indices
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", 2,
       ""},  // triangles, u32
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_14.gltf", 2,
       ""},  // triangles, u8
      {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_15.gltf", 2,
       ""},  // triangles, u16
      {"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", 12, ""},
      {"issue_3269/texcoord_crash.gltf", 10, ""},
      {"simple_skin/simple_skin.gltf", 8, ""},
      {"textureTransform/TextureTransformTest.gltf", 24, ""},
      {"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", -1,
       "KHR_technique_webgl"},  // required, unsupported
      {"draco/2CylinderEngine.gltf", -1, "KHR_draco_mesh_compression"},
      {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", -1, "non-finite position"},
      {"IncorrectVertexArrays/Cube.gltf", -1, "bufferView 2"},  // views past the 514-byte buffer
      {"IndexOutOfRange/IndexOutOfRange.gltf", -1, "index value"},
      {"IndexOutOfRange/AllIndicesOutOfRange.gltf", -1, "index value"},
      {"MissingBin/BoxTextured.gltf", -1, "BoxTextured0.bin"},
      {"RecursiveNodes/RecursiveNodes.gltf", -1, "cyclic"},
      {"SchemaFailures/sceneWrongType.gltf", -1, "'scene'"},          // "scene": "hello"
      {"wrongTypes/badArray.gltf", -1, "primitives"},                 // primitives is an object
      {"wrongTypes/badExtension.gltf", -1, "KHR_texture_transform"},  // extension is a string
      {"wrongTypes/badNumber.gltf", -1, "scale"},                 // normalTexture.scale is a string
      {"wrongTypes/badObject.gltf", -1, "pbrMetallicRoughness"},  // an array
      {"wrongTypes/badString.gltf", -1, "name"},                  // "name": 42
      {"wrongTypes/badUint.gltf", -1, "index"},                   // texture index -1
  };
  for (const Expected& expected : kTable) {
    const std::string path = std::string(SOFTAO_ASSIMP_GLTF_DIR) + "/" + expected.file;
    INFO(path);
    if (expected.triangles >= 0) {
      const Scene scene = load_ok(path);
      CHECK(static_cast<long>(scene.triangle_count()) == expected.triangles);
      const softao::Bounds bounds = scene.world_bounds();
      CHECK(bounds.empty == (expected.triangles == 0));
    } else {
      CHECK(contains(load_error(path), expected.why));
    }
  }
  // The primitive-mode models all draw a square facing the viewer on +Z: winding must agree.
  for (const char* number : {"04", "05", "06", "11", "12", "13", "14", "15"}) {
    const std::string path = std::string(SOFTAO_ASSIMP_GLTF_DIR) +
                             "/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_" +
                             number + ".gltf";
    INFO(path);
    const Scene scene = load_ok(path);
    for (std::size_t instance = 0; instance < scene.instances.size(); ++instance) {
      const softao::Mesh& mesh = scene.meshes[scene.instances[instance].mesh];
      for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        CHECK(face_normal(scene, instance, t).z > 0.0);
      }
    }
  }
  // Cameras.gltf: one perspective camera (yfov 0.7) at (0.5, 0.5, 3); the orthographic one is
  // skipped.
  const Scene cameras = load_ok(std::string(SOFTAO_ASSIMP_GLTF_DIR) + "/cameras/Cameras.gltf");
  REQUIRE(cameras.cameras.size() == 1);
  CHECK(cameras.cameras[0].yfov == Approx(0.7));
  CHECK(cameras.cameras[0].zfar == Approx(100.0));
  CHECK(cameras.cameras[0].world[3] == glm::dvec4(0.5, 0.5, 3.0, 1.0));
}
#endif
