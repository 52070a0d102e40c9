// Hostile input and stiff numerics (issue 6).
//
// Every hostile glTF is written by the test itself (JSON text, GLB bytes built in code) and must
// be refused with one line naming the file, from disk and from memory, and by `softao render`
// with a non-zero exit and no output file. The numerics cases render through the whole
// Renderer and check that nothing turns into NaN, leaves [0, 1] or loses precision.
// docs/robustness.md lists which test covers which case.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <xmmintrin.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "softao/camera.hpp"
#include "softao/frame.hpp"
#include "softao/scene.hpp"
#include "test_util.hpp"

using nlohmann::json;
using softao::Scene;
using softao::Status;
using softao::test::base64;
using softao::test::file_exists;
using softao::test::temp_path;

namespace {

using Bytes = std::vector<unsigned char>;

constexpr int kU16 = 5123, kFloat = 5126;

// ---------------------------------------------------------------------------------------------
// Building files

Bytes to_bytes(const std::string& text) {
  return Bytes(text.begin(), text.end());
}
std::string to_bytes_text(const Bytes& bytes) {
  return std::string(bytes.begin(), bytes.end());
}

template <typename T>
Bytes raw_bytes(const std::vector<T>& values) {
  const auto* p = reinterpret_cast<const unsigned char*>(values.data());
  return Bytes(p, p + values.size() * sizeof(T));
}

void write_file(const std::string& path, const Bytes& bytes) {
  std::ofstream file(path, std::ios::binary);
  file.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

std::string data_uri(const Bytes& bytes) {
  return "data:application/octet-stream;base64," + base64(bytes);
}

const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

// A one-triangle document; `edit` changes it before it is written. The buffer is a data URI
// unless `glb_buffer` (then it has no uri, for a GLB BIN chunk).
json triangle_doc(bool glb_buffer = false) {
  const Bytes bin = raw_bytes(kTriangle);
  json buffer = {{"byteLength", bin.size()}};
  if (!glb_buffer) buffer["uri"] = data_uri(bin);
  return {{"asset", {{"version", "2.0"}}},
          {"scene", 0},
          {"scenes", json::array({{{"nodes", {0}}}})},
          {"nodes", json::array({{{"mesh", 0}}})},
          {"meshes",
           json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", 0}}}}})}}})},
          {"accessors",
           json::array(
               {{{"bufferView", 0}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}}})},
          {"bufferViews", json::array({{{"buffer", 0}, {"byteLength", bin.size()}}})},
          {"buffers", json::array({buffer})}};
}

// GLB container; each length can be overridden to lie about the data.
struct GlbLies {
  std::optional<std::uint32_t> total, json_length, bin_length, version;
};

Bytes glb_bytes(std::string text, Bytes bin, const GlbLies& lies = {}) {
  while (text.size() % 4) text += ' ';
  while (bin.size() % 4) bin.push_back(0);
  Bytes out;
  const auto u32 = [&out](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  const std::size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
  out.reserve(total + 16);  // also keeps GCC 12's -Wstringop-overflow false positive away
  for (const char c : {'g', 'l', 'T', 'F'}) out.push_back(static_cast<unsigned char>(c));
  u32(lies.version.value_or(2));
  u32(lies.total.value_or(static_cast<std::uint32_t>(total)));
  u32(lies.json_length.value_or(static_cast<std::uint32_t>(text.size())));
  u32(0x4E4F534Au);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  if (!bin.empty()) {
    u32(lies.bin_length.value_or(static_cast<std::uint32_t>(bin.size())));
    u32(0x004E4942u);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

Bytes triangle_glb(const GlbLies& lies = {}) {
  return glb_bytes(triangle_doc(true).dump(), raw_bytes(kTriangle), lies);
}

// A chain of `depth` nodes, each the only child of the one before, the last holding the mesh.
json deep_chain(std::size_t depth) {
  json doc = triangle_doc();
  json nodes = json::array();
  for (std::size_t i = 0; i < depth; ++i) {
    json node = json::object();
    if (i + 1 < depth) {
      node["children"] = {i + 1};
    } else {
      node["mesh"] = 0;
    }
    nodes.push_back(node);
  }
  doc["nodes"] = nodes;
  return doc;
}

// A folder of its own for each test case family, emptied first.
std::string fresh_folder(const std::string& name) {
  const std::string folder = temp_path(name);
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

// ---------------------------------------------------------------------------------------------
// The hostile files

struct HostileFile {
  std::string name;  // file name, with the extension that decides how it is read
  Bytes bytes;
  std::string mention;      // a substring the message must contain (empty: any)
  bool from_memory = true;  // also refused by load_gltf_from_memory (false: depends on the name)
};

std::vector<HostileFile> hostile_files() {
  std::vector<HostileFile> files;
  const auto add = [&files](std::string name, Bytes bytes, std::string mention = {},
                            bool memory = true) {
    files.push_back({std::move(name), std::move(bytes), std::move(mention), memory});
  };
  const auto edited = [](auto edit) {
    json doc = triangle_doc();
    edit(doc);
    return to_bytes(doc.dump());
  };

  // Not glTF at all.
  add("empty.gltf", {}, "empty");
  add("empty.glb", {}, "empty");
  add("not_json.gltf", to_bytes("this is not JSON at all \x01\x02\x03"));
  add("json_array.gltf", to_bytes("[1, 2, 3]"));
  add("json_in.glb", to_bytes(triangle_doc().dump()), "GLB", /*memory=*/false);
  add("glb_in.gltf", triangle_glb(), "", /*memory=*/false);
  add("deep_json.gltf",
      to_bytes("{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(100000, '[') +
               std::string(100000, ']') + "}"),
      "nested");
  add("wrong_type.gltf", edited([](json& d) { d["nodes"] = 5; }), "nodes");

  // Huge declared counts and sizes backed by a few bytes.
  add("count_2e31.gltf", edited([](json& d) { d["accessors"][0]["count"] = 2147483648u; }),
      "accessor 0");
  add("count_2e31_no_view.gltf", edited([](json& d) {
        d["accessors"][0].erase("bufferView");
        d["accessors"][0]["count"] = 2147483648u;
      }),
      "count");
  add("buffer_1e12.gltf",
      edited([](json& d) { d["buffers"][0]["byteLength"] = 1000000000000ull; }));
  add("view_1e12.gltf",
      edited([](json& d) { d["bufferViews"][0]["byteLength"] = 1000000000000ull; }));
  add("offset_max.gltf",
      edited([](json& d) { d["accessors"][0]["byteOffset"] = 18446744073709551612ull; }));
  add("stride_huge.gltf", edited([](json& d) { d["bufferViews"][0]["byteStride"] = 2147483644u; }));
  {
    json doc = triangle_doc(true);
    doc["buffers"][0]["byteLength"] = 1000000000000ull;
    add("buffer_1e12.glb", glb_bytes(doc.dump(), raw_bytes(kTriangle)));
  }

  // GLB containers that lie about their lengths.
  const auto lie = [](auto set) {
    GlbLies lies;
    set(lies);
    return triangle_glb(lies);
  };
  add("glb_total_too_long.glb", lie([](GlbLies& l) { l.total = 1u << 30; }), "length");
  add("glb_json_absurd.glb", lie([](GlbLies& l) { l.json_length = 0xFFFFFFF0u; }), "JSON");
  add("glb_json_short.glb", lie([](GlbLies& l) { l.json_length = 8; }));
  add("glb_json_zero.glb", lie([](GlbLies& l) { l.json_length = 0; }), "JSON");
  add("glb_bin_too_long.glb", lie([](GlbLies& l) { l.bin_length = 0x7FFFFFF0u; }), "BIN");
  add("glb_version_1.glb", lie([](GlbLies& l) { l.version = 1; }), "version");
  {
    Bytes header_only = triangle_glb();
    header_only.resize(12);
    add("glb_header_only.glb", header_only, "short");
  }
  {
    Bytes truncated = triangle_glb();
    truncated.resize(truncated.size() -
                     20);  // inside the BIN chunk, the header's total still says more
    add("glb_truncated.glb", truncated);
  }

  // Accessors and indices out of range.
  add("accessor_past_view.gltf", edited([](json& d) { d["accessors"][0]["byteOffset"] = 4; }),
      "accessor 0");
  add("view_past_buffer.gltf", edited([](json& d) { d["bufferViews"][0]["byteOffset"] = 8; }),
      "bufferView 0");
  add("missing_accessor.gltf",
      edited([](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7; }),
      "accessor");
  {
    // Index 60000 into 3 vertices.
    json doc = triangle_doc();
    const std::vector<std::uint16_t> indices = {0, 1, 60000, 0};
    Bytes bin = raw_bytes(kTriangle);
    const Bytes index_bytes = raw_bytes(indices);
    bin.insert(bin.end(), index_bytes.begin(), index_bytes.end());
    doc["buffers"][0] = {{"byteLength", bin.size()}, {"uri", data_uri(bin)}};
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}});
    doc["accessors"].push_back(
        {{"bufferView", 1}, {"componentType", kU16}, {"count", 3}, {"type", "SCALAR"}});
    doc["meshes"][0]["primitives"][0]["indices"] = 1;
    add("index_past_vertices.gltf", to_bytes(doc.dump()), "60000");
  }
  add("sparse_count.gltf", edited([](json& d) {
        d["accessors"][0]["sparse"] = {{"count", 1000},
                                       {"indices", {{"bufferView", 0}, {"componentType", kU16}}},
                                       {"values", {{"bufferView", 0}}}};
      }),
      "sparse");
  add("sparse_index.gltf", edited([](json& d) {
        // The sparse index is the u16 at byte 14: the high half of 1.0f, 0x3F80 = 16256 >= 3.
        d["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 14}, {"byteLength", 2}});
        d["accessors"][0]["sparse"] = {{"count", 1},
                                       {"indices", {{"bufferView", 1}, {"componentType", kU16}}},
                                       {"values", {{"bufferView", 0}}}};
      }),
      "sparse index");
  {
    // NaN and Inf positions in the buffer.
    std::vector<float> bad = kTriangle;
    bad[4] = std::numeric_limits<float>::quiet_NaN();
    bad[8] = std::numeric_limits<float>::infinity();
    json doc = triangle_doc();
    doc["buffers"][0]["uri"] = data_uri(raw_bytes(bad));
    add("nan_positions.gltf", to_bytes(doc.dump()), "non-finite");
  }

  // Broken references and graphs.
  add("missing_mesh.gltf", edited([](json& d) { d["nodes"][0]["mesh"] = 3; }), "mesh");
  add("missing_material.gltf",
      edited([](json& d) { d["meshes"][0]["primitives"][0]["material"] = 2; }), "material");
  add("bad_mode.gltf", edited([](json& d) { d["meshes"][0]["primitives"][0]["mode"] = 9; }),
      "mode");
  add("missing_scene.gltf", edited([](json& d) { d["scene"] = 4; }), "scene");
  add("missing_child.gltf", edited([](json& d) { d["nodes"][0]["children"] = {99999}; }), "99999");
  add("self_child.gltf", edited([](json& d) { d["nodes"][0]["children"] = {0}; }), "node 0");
  add("mutual_children.gltf", edited([](json& d) {
        d["nodes"][0]["children"] = {1};
        d["nodes"].push_back({{"children", {0}}});
      }),
      "node");
  add("cycle_without_root.gltf", edited([](json& d) {
        // No scenes: roots are nodes nobody names as a child, and here there are none.
        d.erase("scenes");
        d.erase("scene");
        d["nodes"][0]["children"] = {1};
        d["nodes"].push_back({{"children", {0}}, {"mesh", 0}});
      }));
  add("deep_100000.gltf", to_bytes(deep_chain(100000).dump()), "deeper");

  // Non-finite and overflowing transforms.
  add("matrix_overflow.gltf", edited([](json& d) {
        const json huge = {1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1};
        d["nodes"][0].erase("mesh");
        d["nodes"][0]["matrix"] = huge;
        d["nodes"][0]["children"] = {1};
        d["nodes"].push_back({{"matrix", huge}, {"mesh", 0}});
      }),
      "non-finite");
  add("matrix_1e400.gltf",
      to_bytes(
          R"({"asset":{"version":"2.0"},"nodes":[{"matrix":[1e400,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]}]})"));
  add("scale_overflow.gltf", edited([](json& d) {
        d["nodes"][0]["scale"] = {1e200, 1e200, 1e200};
        d["nodes"][0]["translation"] = {1e200, 0, 0};
        d["nodes"][0].erase("mesh");
        d["nodes"][0]["children"] = {1};
        d["nodes"].push_back({{"scale", {1e200, 1e200, 1e200}}, {"mesh", 0}});
      }),
      "non-finite");
  add("zero_quaternion.gltf", edited([](json& d) {
        d["nodes"][0]["rotation"] = {0, 0, 0, 0};
      }),
      "rotation");
  {
    // 1e400 overflows to infinity where the JSON is parsed (the text, not a C++ constant).
    std::string text = to_bytes_text(edited([](json& d) {
      d["cameras"] = json::array(
          {{{"type", "perspective"}, {"perspective", {{"yfov", 12345.0}, {"znear", 0.1}}}}});
      d["nodes"][0]["camera"] = 0;
    }));
    text.replace(text.find("12345.0"), 7, "1e400");
    add("camera_1e400.gltf", to_bytes(text));
  }

  // Bad data URIs.
  add("base64_garbage.gltf", edited([](json& d) {
        d["buffers"][0]["uri"] = "data:application/octet-stream;base64,!!!!****";
      }));
  add("base64_short.gltf",
      edited([](json& d) { d["buffers"][0]["uri"] = data_uri(Bytes(20, 7)); }));
  add("base64_truncated.gltf", edited([](json& d) {
        std::string uri = d["buffers"][0]["uri"];
        d["buffers"][0]["uri"] = uri.substr(0, uri.size() - 5);
      }));
  add("data_uri_no_base64.gltf",
      edited([](json& d) { d["buffers"][0]["uri"] = "data:application/octet-stream,AAAA"; }));
  return files;
}

// External URIs that leave the scene folder. `secret.bin` exists next to the folder, so a loader
// that followed the path would find a valid buffer: the refusal is the only way to fail.
std::vector<std::string> escaping_uris(const std::string& folder) {
  return {"../secret.bin",           "sub/../../secret.bin", "..\\secret.bin",
          folder + "/../secret.bin", "/etc/passwd",          "file:///etc/passwd"};
}

Bytes with_buffer_uri(const std::string& uri) {
  json doc = triangle_doc();
  doc["buffers"][0]["uri"] = uri;
  return to_bytes(doc.dump());
}

// A refusal: one non-empty line naming the file, and nothing left in the scene.
void check_refusal(const Status& status, const Scene& scene, const std::string& must_mention) {
  INFO("message: " << status.message());
  REQUIRE_FALSE(status.ok());
  CHECK_FALSE(status.message().empty());
  CHECK(status.message().find('\n') == std::string::npos);
  CHECK(status.message().size() < 1024);
  if (!must_mention.empty()) CHECK(status.message().find(must_mention) != std::string::npos);
  CHECK(scene.meshes.empty());
  CHECK(scene.instances.empty());
}

// ---------------------------------------------------------------------------------------------
// Running the `softao` binary

using softao::test::is_one_error_line;
using softao::test::read_text;
const auto quote = softao::test::shell_quote;
using Run = softao::test::CommandRun;

Run softao_cli(const std::string& args) {
  return softao::test::run_command(SOFTAO_CLI_PATH, args, "hostile");
}

// `softao render FILE` with every output requested: must fail cleanly and write nothing.
void check_cli_refuses(const std::string& scene_path, const std::string& folder,
                       const std::string& extra = "") {
  const std::string out = folder + "/cli_out.ppm";
  const std::string ao = folder + "/cli_ao.pfm";
  const std::string stats = folder + "/cli_stats.json";
  const Run run =
      softao_cli("render " + quote(scene_path) + " --size 32x24 --threads 2 -o " + quote(out) +
                 " --ao-out " + quote(ao) + " --stats-json " + quote(stats) + " " + extra);
  INFO(scene_path << " " << extra << " -> exit " << run.exit_code << ", stderr: " << run.err);
  CHECK(run.exit_code > 0);
  CHECK(is_one_error_line(run.err));
  CHECK_FALSE(file_exists(out));
  CHECK_FALSE(file_exists(ao));
  CHECK_FALSE(file_exists(stats));
}

// ---------------------------------------------------------------------------------------------
// Rendering through the whole frame pipeline

struct Frame {
  softao::FrameResult result;
  softao::FrameTimings timings;
};

softao::FrameSettings settings_for(const Scene& scene, int width, int height, softao::AoMode mode) {
  softao::FrameSettings settings;
  settings.width = width;
  settings.height = height;
  const Status camera =
      softao::resolve_camera(scene, scene.world_bounds(), {}, width, height, settings.camera);
  REQUIRE(camera.ok());
  settings.ao.mode = mode;
  settings.ao.radius = static_cast<float>(0.04 * scene.world_bounds().half_diagonal());
  settings.outputs.ao = true;
  settings.outputs.normals = true;
  settings.outputs.shaded = true;
  return settings;
}

Frame render_frame(const Scene& scene, const softao::FrameSettings& settings, int threads = 2) {
  auto context = softao::test::make_context(threads);
  softao::Renderer renderer(*context);
  Frame frame;
  const Status status = renderer.render(scene, settings, frame.result, frame.timings);
  INFO(status.message());
  REQUIRE(status.ok());
  return frame;
}

Scene builtin(const std::string& name) {
  Scene scene;
  REQUIRE(softao::make_builtin_scene(name, scene).ok());
  return scene;
}

// Every buffer of the frame is finite and in range: depth >= 0, AO in [0, 1] and exactly 1 on
// background, normals unit length on geometry and zero on background.
void check_frame_sane(const Frame& frame) {
  const softao::GBuffer& g = frame.result.gbuffer;
  const std::vector<float>& ao = frame.result.ao;
  REQUIRE(ao.size() == g.pixel_count());
  REQUIRE(g.has_normals());
  REQUIRE(frame.result.rgb.size() == 3 * g.pixel_count());
  std::size_t bad_depth = 0, bad_ao = 0, bad_normal = 0;
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    const float z = g.depth[i];
    if (!std::isfinite(z) || z < 0.0f) ++bad_depth;
    if (!(ao[i] >= 0.0f && ao[i] <= 1.0f) || (z == 0.0f && ao[i] != 1.0f)) ++bad_ao;
    const glm::dvec3 n(softao::decode_normal(g.normal[i]));
    const double length = glm::length(n);
    if (z > 0.0f ? !(std::abs(length - 1.0) < 1e-3) : length != 0.0) ++bad_normal;
  }
  CHECK(bad_depth == 0);
  CHECK(bad_ao == 0);
  CHECK(bad_normal == 0);
}

std::size_t covered_pixels(const softao::GBuffer& g) {
  std::size_t covered = 0;
  for (float z : g.depth) covered += z > 0.0f ? 1 : 0;
  return covered;
}

// Pixels whose coverage or depth (relative) differs between two G-buffers of the same size.
std::size_t depth_mismatches(const softao::GBuffer& a, const softao::GBuffer& b, float relative) {
  REQUIRE(a.pixel_count() == b.pixel_count());
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i) {
    const float za = a.depth[i];
    const float zb = b.depth[i];
    if ((za > 0.0f) != (zb > 0.0f)) {
      ++mismatches;
    } else if (za > 0.0f && std::abs(za - zb) > relative * za) {
      ++mismatches;
    }
  }
  return mismatches;
}

// A small frame from the origin looking down -Z with every output on, for hand-built scenes.
softao::FrameSettings origin_settings(int width, int height) {
  softao::FrameSettings settings;
  settings.width = width;
  settings.height = height;
  settings.camera.eye = {0, 0, 0};
  settings.camera.target = {0, 0, -1};
  settings.ao.radius = 0.5f;
  settings.outputs = {true, true, true};
  return settings;
}

Scene triangles_scene(const std::vector<glm::vec3>& positions, bool double_sided = true) {
  Scene scene;
  softao::Material material;
  material.double_sided = double_sided;
  scene.materials.push_back(material);
  softao::Mesh mesh;
  mesh.positions = positions;
  for (std::uint32_t i = 0; i < positions.size(); ++i) mesh.indices.push_back(i);
  scene.meshes.push_back(mesh);
  scene.instances.push_back({0, glm::dmat4(1.0)});
  return scene;
}

}  // namespace

// =============================================================================================
// Hostile glTF

TEST_CASE("hostile glTF files are refused with one line, from disk and from memory", "[hostile]") {
  const std::string folder = fresh_folder("hostile_files");
  for (const HostileFile& file : hostile_files()) {
    const std::string path = folder + "/" + file.name;
    write_file(path, file.bytes);
    INFO("case " << file.name);
    {
      Scene scene;
      const Status status = softao::load_gltf(path, scene);
      check_refusal(status, scene, file.mention);
      CHECK(status.message().find(path) != std::string::npos);
    }
    if (file.from_memory) {
      Scene scene;
      const bool binary = file.name.ends_with(".glb");
      const Status status = softao::load_gltf_from_memory(file.bytes.data(), file.bytes.size(),
                                                          folder, binary, scene);
      check_refusal(status, scene, file.mention);
    }
  }
}

TEST_CASE("hostile glTF files through the CLI: non-zero exit, one line, no output file",
          "[hostile][cli]") {
  const std::string folder = fresh_folder("hostile_cli");
  for (const HostileFile& file : hostile_files()) {
    const std::string path = folder + "/" + file.name;
    write_file(path, file.bytes);
    check_cli_refuses(path, folder);
  }
  // Nothing but the scenes was created.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder)) ++entries;
  CHECK(entries == hostile_files().size());
}

TEST_CASE("external URIs outside the scene folder are refused, inside it they load", "[hostile]") {
  const std::string root = fresh_folder("hostile_uris");
  const std::string folder = root + "/scene";
  std::filesystem::create_directories(folder + "/sub");
  write_file(root + "/secret.bin", raw_bytes(kTriangle));  // a valid buffer, one level up
  write_file(folder + "/inside.bin", raw_bytes(kTriangle));

  int index = 0;
  for (const std::string& uri : escaping_uris(folder)) {
    INFO("uri " << uri);
    const std::string path = folder + "/escape" + std::to_string(index++) + ".gltf";
    const Bytes bytes = with_buffer_uri(uri);
    write_file(path, bytes);
    Scene scene;
    check_refusal(softao::load_gltf(path, scene), scene, "");
    check_refusal(softao::load_gltf_from_memory(bytes.data(), bytes.size(), folder, false, scene),
                  scene, "");
    // No folder at all: nothing external is read.
    check_refusal(softao::load_gltf_from_memory(bytes.data(), bytes.size(), "", false, scene),
                  scene, "");
    check_cli_refuses(path, folder);
  }
  // The same file with the buffer inside the folder loads.
  const std::string good = folder + "/good.gltf";
  write_file(good, with_buffer_uri("inside.bin"));
  Scene scene;
  const Status status = softao::load_gltf(good, scene);
  INFO(status.message());
  REQUIRE(status.ok());
  CHECK(scene.triangle_count() == 1);
  // ... but not from memory without a folder.
  const Bytes bytes = with_buffer_uri("inside.bin");
  check_refusal(softao::load_gltf_from_memory(bytes.data(), bytes.size(), "", false, scene), scene,
                "");
}

TEST_CASE("URIs and names holding control characters give one escaped line", "[hostile]") {
  // Found by fuzz_gltf: a URI is quoted in the refusal, and JSON lets it hold "\n".
  const std::string folder = fresh_folder("hostile_control_uri");
  for (const std::string& uri :
       {std::string("a\nb.bin"), std::string("x\r\ty\x1b[31m.bin"), std::string("../\nup.bin")}) {
    const Bytes bytes = with_buffer_uri(uri);
    Scene scene;
    for (const std::string& base : {std::string(), folder}) {
      const Status status =
          softao::load_gltf_from_memory(bytes.data(), bytes.size(), base, false, scene);
      check_refusal(status, scene, "");
      for (char c : status.message()) CHECK(static_cast<unsigned char>(c) >= 0x20);
    }
  }
  const Status escaped = Status::error("mesh 'a\nb\x01'");
  CHECK(escaped.message() == "mesh 'a\\nb\\x01'");
}

TEST_CASE("image bombs are never decoded: huge declared images load instantly", "[hostile]") {
  // A PNG header declaring 65535 x 65535 RGBA (16 GiB decoded) with a truncated body, as a data
  // URI and as an external file (also outside the folder): textures are never decoded nor read.
  const std::string folder = fresh_folder("hostile_images");
  const Bytes png = {0x89, 'P',  'N', 'G', '\r', '\n', 0x1A, '\n', 0,    0,    0,
                     13,   'I',  'H', 'D', 'R',  0,    0,    0xFF, 0xFF, 0,    0,
                     0xFF, 0xFF, 8,   6,   0,    0,    0,    0x12, 0x34, 0x56, 0x78};
  write_file(folder + "/bomb.png", png);
  for (const std::string& uri :
       {std::string("data:image/png;base64,") + base64(png), std::string("bomb.png"),
        std::string("../bomb.png"), std::string("/etc/passwd")}) {
    INFO("image uri " << uri.substr(0, 40));
    json doc = triangle_doc();
    doc["images"] = json::array({{{"uri", uri}}});
    doc["textures"] = json::array({{{"source", 0}}});
    doc["materials"] =
        json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
    doc["meshes"][0]["primitives"][0]["material"] = 0;
    const std::string path = folder + "/scene.gltf";
    write_file(path, to_bytes(doc.dump()));
    Scene scene;
    const Status status = softao::load_gltf(path, scene);
    INFO(status.message());
    REQUIRE(status.ok());
    CHECK(scene.triangle_count() == 1);
    const std::string out = folder + "/bomb_out.ppm";
    std::filesystem::remove(out);
    const Run run =
        softao_cli("render " + quote(path) + " --size 32x24 --threads 2 -o " + quote(out));
    INFO(run.err);
    CHECK(run.exit_code == 0);
    CHECK(file_exists(out));
  }
}

TEST_CASE("deep hierarchies: 1000 levels load, 100000 are refused without a stack overflow",
          "[hostile]") {
  const std::string folder = fresh_folder("hostile_deep");
  const std::string ok_path = folder + "/deep_1000.gltf";
  write_file(ok_path, to_bytes(deep_chain(1000).dump()));
  Scene scene;
  const Status status = softao::load_gltf(ok_path, scene);
  INFO(status.message());
  REQUIRE(status.ok());
  CHECK(scene.instances.size() == 1);
  // The 100000-level case is in hostile_files(); here the same without "scenes", where the root
  // is found by the loader itself.
  json doc = deep_chain(100000);
  doc.erase("scenes");
  doc.erase("scene");
  const std::string bad_path = folder + "/deep_100000_no_scene.gltf";
  write_file(bad_path, to_bytes(doc.dump()));
  check_refusal(softao::load_gltf(bad_path, scene), scene, "deeper");
}

// =============================================================================================
// Resource bounds on the command line

TEST_CASE("resource bounds: absurd sizes and counts are clear errors", "[hostile][cli]") {
  const std::string folder = fresh_folder("hostile_bounds");
  struct Case {
    std::string args;
    std::string flag;
  };
  const std::vector<Case> cases = {
      {"--size 16385x16", "--size"},
      {"--size 16x16385", "--size"},
      {"--size 16384x16385", "--size"},
      {"--size 100000x100000", "--size"},
      {"--size 99999999999999999999x1", "--size"},
      {"--size -1x-1", "--size"},
      {"--directions 1000000000", "--directions"},
      {"--directions 99999999999999999999", "--directions"},
      {"--steps 1000000", "--steps"},
      {"--steps -5", "--steps"},
      {"--samples 1000000000", "--samples"},
      {"--samples 1e9", "--samples"},
      {"--ao ssao --samples 100000", "--samples"},
      {"--ao raytrace --samples 99999999999", "--samples"},
      {"--threads 1000000", "--threads"},
      {"--repeat 1000000000000", "--repeat"},
      {"--blur-radius 1000000", "--blur-radius"},
      {"--radius 1e39", "--radius"},
      {"--radius 1e-46", "--radius"},
      {"--fov 1e-320", ""},  // the framing rule would put the eye at infinity
  };
  for (const Case& c : cases) {
    const std::string out = folder + "/out.ppm";
    const Run run = softao_cli("render builtin:default -o " + quote(out) + " " + c.args);
    INFO(c.args << " -> exit " << run.exit_code << ", stderr: " << run.err);
    CHECK(run.exit_code == 2);
    CHECK(is_one_error_line(run.err));
    if (!c.flag.empty()) CHECK(run.err.find(c.flag) != std::string::npos);
    CHECK_FALSE(file_exists(out));
  }
  // The documented maximum itself is accepted (as a thin strip, to stay cheap).
  for (const std::string size : {"16384x1", "1x16384"}) {
    const std::string out = folder + "/strip.pfm";
    std::filesystem::remove(out);
    const Run run =
        softao_cli("render builtin:default --threads 2 --size " + size + " --ao-out " + quote(out));
    INFO(size << ": " << run.err);
    CHECK(run.exit_code == 0);
    CHECK(file_exists(out));
  }
}

// =============================================================================================
// Stiff and extreme numerics through the Renderer

TEST_CASE("a scene offset by 1e6 renders the same depth image as at the origin",
          "[hostile][numerics]") {
  const Scene scene = builtin("default");
  softao::FrameSettings settings = settings_for(scene, 160, 120, softao::AoMode::kHbao);
  const Frame at_origin = render_frame(scene, settings);

  for (const glm::dvec3 offset : {glm::dvec3(1e6, 0, 0), glm::dvec3(-1e6, 1e6, 1e6)}) {
    INFO("offset " << offset.x << "," << offset.y << "," << offset.z);
    Scene moved = scene;
    for (softao::Instance& instance : moved.instances) {
      instance.world[3] += glm::dvec4(offset, 0.0);
    }
    softao::FrameSettings moved_settings = settings;
    moved_settings.camera.eye += offset;
    moved_settings.camera.target += offset;
    const Frame far_away = render_frame(moved, moved_settings);
    check_frame_sane(far_away);
    // Composition in double keeps the camera-relative vertices identical up to float rounding:
    // the depth agrees to 1e-5 relative on all but a few edge pixels.
    CHECK(depth_mismatches(at_origin.result.gbuffer, far_away.result.gbuffer, 1e-5f) <= 5);
    std::size_t ao_far = 0;
    for (std::size_t i = 0; i < at_origin.result.ao.size(); ++i) {
      ao_far += std::abs(at_origin.result.ao[i] - far_away.result.ao[i]) > 1e-3f ? 1 : 0;
    }
    CHECK(ao_far <= at_origin.result.ao.size() / 200);
  }
}

TEST_CASE("near/far 1e-3/1e4 (ratio 1e7) keeps depth and AO", "[hostile][numerics]") {
  const Scene scene = builtin("default");
  softao::FrameSettings settings = settings_for(scene, 160, 120, softao::AoMode::kHbao);
  const Frame framed = render_frame(scene, settings);
  check_frame_sane(framed);
  softao::FrameSettings stiff = settings;
  stiff.camera.znear = 1e-3;
  stiff.camera.zfar = 1e4;
  const Frame stiff_frame = render_frame(scene, stiff);
  check_frame_sane(stiff_frame);
  REQUIRE(covered_pixels(framed.result.gbuffer) > 1000);
  // Reverse depth on 1/w: the linear depth is still accurate to ~1e-4 relative.
  CHECK(depth_mismatches(framed.result.gbuffer, stiff_frame.result.gbuffer, 1e-4f) <= 5);
  // HBAO uses linear depth only, so its term is (nearly) unchanged too.
  std::size_t ao_far = 0;
  for (std::size_t i = 0; i < framed.result.ao.size(); ++i) {
    ao_far += std::abs(framed.result.ao[i] - stiff_frame.result.ao[i]) > 1e-2f ? 1 : 0;
  }
  CHECK(ao_far <= framed.result.ao.size() / 100);
}

TEST_CASE("AO radius from 1e-6 to 1e6 of the scene size stays in [0, 1] without NaN",
          "[hostile][numerics]") {
  const Scene scene = builtin("default");
  const double size = 2.0 * scene.world_bounds().half_diagonal();
  for (const softao::AoMode mode :
       {softao::AoMode::kHbao, softao::AoMode::kSsao, softao::AoMode::kUnsharp}) {
    for (const double factor : {1e-6, 1e-3, 1.0, 1e3, 1e6}) {
      INFO("mode " << static_cast<int>(mode) << " R = " << factor << " x scene size");
      softao::FrameSettings settings = settings_for(scene, 96, 72, mode);
      settings.ao.radius = static_cast<float>(factor * size);
      const Frame frame = render_frame(scene, settings);
      check_frame_sane(frame);
      if (factor <= 1e-6 && mode != softao::AoMode::kUnsharp) {
        // A radius far below a pixel sees no occluder: the surface is open.
        double sum = 0.0;
        for (float v : frame.result.ao) sum += static_cast<double>(v);
        CHECK(sum / static_cast<double>(frame.result.ao.size()) > 0.95);
      }
    }
  }
}

TEST_CASE("slivers, needles, triangles through the eye plane and grazing views stay finite",
          "[hostile][numerics]") {
  softao::FrameSettings settings = origin_settings(128, 96);
  settings.camera.znear = 0.01;
  settings.camera.zfar = 100.0;

  SECTION("needles and slivers") {
    std::vector<glm::vec3> p;
    for (int i = 0; i < 200; ++i) {
      const float x = -2.0f + 0.02f * static_cast<float>(i);
      const float width = std::pow(10.0f, -1.0f - 0.03f * static_cast<float>(i));  // 1e-1 .. 1e-7
      // A needle 10 units long along -Z and a sliver across the view.
      p.insert(p.end(), {{x, -0.5f, -1.0f}, {x + width, -0.5f, -1.0f}, {x, -0.5f, -11.0f}});
      p.insert(p.end(), {{-3.0f, 0.2f + width, -3.0f},
                         {3.0f, 0.2f + 0.01f * x, -3.0f},
                         {3.0f, 0.2f + 0.01f * x + width, -3.0f}});
    }
    p.insert(p.end(), {{-50, -50, -20}, {50, -50, -20}, {0, 50, -20}});  // backdrop
    for (const softao::AoMode mode : {softao::AoMode::kHbao, softao::AoMode::kSsao}) {
      settings.ao.mode = mode;
      check_frame_sane(render_frame(triangles_scene(p), settings));
    }
  }
  SECTION("triangles through the eye plane and through the eye") {
    const std::vector<glm::vec3> p = {
        {-1, -1, 1},     {1, -1, 1},     {0, 1, -5},     // crosses z = 0 (behind and in front)
        {0, 0, 0},       {2, -1, -3},    {-2, -1, -3},   // one vertex exactly at the eye
        {-5, 0.5f, 0},   {5, 0.5f, 0},   {0, 0.5f, -8},  // two vertices in the eye plane
        {-50, -50, -20}, {50, -50, -20}, {0, 50, -20}};
    for (const softao::AoMode mode : {softao::AoMode::kHbao, softao::AoMode::kSsao}) {
      settings.ao.mode = mode;
      const Frame frame = render_frame(triangles_scene(p), settings);
      check_frame_sane(frame);
      for (float z : frame.result.gbuffer.depth) {
        if (z > 0.0f) REQUIRE((z >= 0.01f * 0.999f && z <= 100.0f * 1.001f));
      }
    }
  }
  SECTION("grazing views of a huge floor") {
    const std::vector<glm::vec3> floor = {{-1e4f, 0, 1e4f}, {1e4f, 0, 1e4f},  {1e4f, 0, -1e4f},
                                          {-1e4f, 0, 1e4f}, {1e4f, 0, -1e4f}, {-1e4f, 0, -1e4f}};
    for (const double height : {1e-2, 1e-4}) {
      settings.camera.eye = {0, height, 0};
      settings.camera.target = {0, 0,
                                -1e3};  // the eye ray meets the floor at ~0.06 degrees and less
      settings.camera.znear = height * 1e-2;  // the floor below the eye is closer than `height`
      settings.camera.zfar = 1e4;
      for (const softao::AoMode mode : {softao::AoMode::kHbao, softao::AoMode::kSsao}) {
        settings.ao.mode = mode;
        const Frame frame = render_frame(triangles_scene(floor), settings);
        check_frame_sane(frame);
        CHECK(covered_pixels(frame.result.gbuffer) > frame.result.gbuffer.pixel_count() / 4);
      }
    }
  }
}

TEST_CASE("NaN and Inf vertices through the library API are dropped, never drawn",
          "[hostile][numerics]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<glm::vec3> p = {{nan, 0, -2}, {1, 0, -2},      {0, 1, -2},     {-1, 0, -2},
                                    {inf, 0, -2}, {0, 1, -2},      {0, 0, -inf},   {1, 1, -2},
                                    {0, -1, -2},  {-50, -50, -20}, {50, -50, -20}, {0, 50, -20}};
  const softao::FrameSettings settings = origin_settings(64, 48);
  const Frame frame = render_frame(triangles_scene(p), settings);
  check_frame_sane(frame);
  CHECK(frame.timings.raster.triangles_dropped == 3);
  // Only the backdrop at depth 20 is visible.
  for (float z : frame.result.gbuffer.depth) {
    if (z > 0.0f) REQUIRE(std::abs(z - 20.0f) < 1e-3f);
  }
}

TEST_CASE("hand-built scenes with broken references get an error naming the culprit, not a crash",
          "[hostile]") {
  // The loaders validate what they build; an embedder's scene reaches the rasterizer as it is.
  // Under ASan an out-of-bounds read here would fail the test.
  const std::vector<glm::vec3> p = {{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}};
  const softao::FrameSettings settings = origin_settings(64, 48);
  auto context = softao::test::make_context(2);
  softao::Renderer renderer(*context);
  const auto fails_with = [&](const Scene& scene, const std::string& needle) {
    softao::FrameResult result;
    softao::FrameTimings timings;
    const Status status = renderer.render(scene, settings, result, timings);
    INFO(status.message());
    REQUIRE_FALSE(status.ok());
    REQUIRE(status.message().find(needle) != std::string::npos);
    REQUIRE(status.message().find('\n') == std::string::npos);
  };
  Scene bad_index = triangles_scene(p);
  bad_index.meshes[0].name = "wall";
  bad_index.meshes[0].indices[1] = 7;  // 3 vertices
  fails_with(bad_index, "mesh 'wall': vertex index 7 >= vertex count 3");
  Scene far_index = triangles_scene(p);
  far_index.meshes[0].indices[2] = 0xFFFFFFFFu;
  fails_with(far_index, "vertex index 4294967295 >= vertex count 3");
  Scene bad_mesh = triangles_scene(p);
  bad_mesh.instances.push_back({5, glm::dmat4(1.0)});
  fails_with(bad_mesh, "instance 1: mesh 5 out of range");
  Scene bad_material = triangles_scene(p);
  bad_material.meshes[0].material = 2;
  fails_with(bad_material, "material 2 out of range");
  // 2^15 instances of a mesh of 2^16 vertices: 2^31 vertices to transform (60 GB of vertex
  // planes), refused before any is allocated; setup indexes them in 32 bits.
  Scene too_many_vertices = triangles_scene(p);
  too_many_vertices.meshes[0].positions.resize(std::size_t{1} << 16, glm::vec3(0, 0, -3));
  too_many_vertices.instances.resize(std::size_t{1} << 15, too_many_vertices.instances[0]);
  fails_with(too_many_vertices, "2147483648 vertices over all instances");
  // The same renderer still draws a good scene afterwards.
  softao::FrameResult result;
  softao::FrameTimings timings;
  REQUIRE(renderer.render(triangles_scene(p), settings, result, timings).ok());
  REQUIRE(timings.raster.triangles_rasterized == 1);
}

TEST_CASE("image sides of 1 and 16384 render, 16385 is refused", "[hostile][numerics]") {
  const Scene scene = builtin("default");
  for (const auto& [w, h] : {std::pair{1, 1}, {16384, 1}, {1, 16384}, {3, 16384}}) {
    INFO(w << "x" << h);
    const Frame frame = render_frame(scene, settings_for(scene, w, h, softao::AoMode::kHbao));
    check_frame_sane(frame);
  }
  auto context = softao::test::make_context(1);
  softao::Renderer renderer(*context);
  for (const auto& [w, h] : {std::pair{16385, 1}, {1, 16385}, {0, 1}, {-1, -1}}) {
    softao::FrameSettings settings = settings_for(scene, 8, 8, softao::AoMode::kHbao);
    settings.width = w;
    settings.height = h;
    softao::FrameResult result;
    softao::FrameTimings timings;
    const Status status = renderer.render(scene, settings, result, timings);
    CHECK_FALSE(status.ok());
    CHECK(status.message().find("--size") != std::string::npos);
  }
}

TEST_CASE("a frame leaves the caller's floating-point mode (FTZ/DAZ) as it was",
          "[hostile][numerics][threads]") {
  const Scene scene = builtin("default");
  const unsigned int saved = _mm_getcsr();
  constexpr unsigned int kFtzDaz = 0x8040;  // flush-to-zero (bit 15) | denormals-are-zero (bit 6)
  for (const unsigned int mode : {saved & ~kFtzDaz, saved | kFtzDaz}) {
    _mm_setcsr(mode);
    const Frame frame = render_frame(scene, settings_for(scene, 64, 48, softao::AoMode::kHbao), 2);
    const unsigned int after = _mm_getcsr();
    _mm_setcsr(saved);
    CHECK((after & ~0x3Fu) == (mode & ~0x3Fu));  // ignoring the sticky exception flags
    check_frame_sane(frame);
  }
}
