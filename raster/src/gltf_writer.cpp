// softao — GLB writer (softao/gltf_writer.hpp). The JSON is built with nlohmann::json and the
// container written by hand: a 12-byte header, a JSON chunk padded with spaces and a BIN chunk
// padded with zeros, each to a multiple of 4 bytes (glTF 2.0, section "GLB File Format").
#include "softao/gltf_writer.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include <nlohmann/json.hpp>

namespace softao {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126;        // glTF componentType FLOAT
constexpr int kUnsignedInt = 5125;  // glTF componentType UNSIGNED_INT
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr std::uint32_t kGlbMagic = 0x46546C67u;   // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534Au;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942u;   // "BIN\0"

// The BIN chunk and the accessors/bufferViews describing it.
class BinaryBuilder {
 public:
  // Appends `bytes` as a new bufferView (4-byte aligned) and returns its index.
  int add_view(const void* bytes, std::size_t size, int target) {
    while (data_.size() % 4 != 0) data_.push_back(0);
    json view = {{"buffer", 0}, {"byteOffset", data_.size()}, {"byteLength", size}};
    if (target != 0) view["target"] = target;
    const auto* begin = static_cast<const unsigned char*>(bytes);
    data_.insert(data_.end(), begin, begin + size);
    views_.push_back(std::move(view));
    return static_cast<int>(views_.size() - 1);
  }
  int add_accessor(json accessor) {
    accessors_.push_back(std::move(accessor));
    return static_cast<int>(accessors_.size() - 1);
  }
  int add_floats(const std::vector<float>& values, int components, const char* type,
                 bool with_bounds) {
    const int view = add_view(values.data(), values.size() * sizeof(float), kArrayBuffer);
    json accessor = {{"bufferView", view},
                     {"componentType", kFloat},
                     {"count", values.size() / static_cast<std::size_t>(components)},
                     {"type", type}};
    if (with_bounds) {
      std::vector<float> lo(static_cast<std::size_t>(components),
                            std::numeric_limits<float>::max());
      std::vector<float> hi(static_cast<std::size_t>(components),
                            std::numeric_limits<float>::lowest());
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::size_t c = i % static_cast<std::size_t>(components);
        lo[c] = std::min(lo[c], values[i]);
        hi[c] = std::max(hi[c], values[i]);
      }
      accessor["min"] = lo;
      accessor["max"] = hi;
    }
    return add_accessor(std::move(accessor));
  }
  int add_indices(const std::vector<std::uint32_t>& indices) {
    const int view =
        add_view(indices.data(), indices.size() * sizeof(std::uint32_t), kElementArrayBuffer);
    return add_accessor({{"bufferView", view},
                         {"componentType", kUnsignedInt},
                         {"count", indices.size()},
                         {"type", "SCALAR"}});
  }

  std::vector<unsigned char>& data() { return data_; }
  json& views() { return views_; }
  json& accessors() { return accessors_; }

 private:
  std::vector<unsigned char> data_;
  json views_ = json::array();
  json accessors_ = json::array();
};

json material_json(const Material& material) {
  json out = {{"pbrMetallicRoughness",
               {{"baseColorFactor",
                 {material.base_color.r, material.base_color.g, material.base_color.b,
                  material.base_color.a}},
                {"metallicFactor", 0.0},
                {"roughnessFactor", 1.0}}},
              {"doubleSided", material.double_sided}};
  if (!material.name.empty()) out["name"] = material.name;
  return out;
}

json mesh_json(const Mesh& mesh, BinaryBuilder& binary) {
  std::vector<float> positions;
  positions.reserve(3 * mesh.positions.size());
  for (const glm::vec3& p : mesh.positions) positions.insert(positions.end(), {p.x, p.y, p.z});
  json attributes = {{"POSITION", binary.add_floats(positions, 3, "VEC3", true)}};
  if (!mesh.vertex_ao.empty()) {
    std::vector<float> colour;
    colour.reserve(4 * mesh.vertex_ao.size());
    for (float ao : mesh.vertex_ao) colour.insert(colour.end(), {ao, ao, ao, 1.0f});
    attributes["COLOR_0"] = binary.add_floats(colour, 4, "VEC4", false);
    attributes["_AO"] = binary.add_floats(mesh.vertex_ao, 1, "SCALAR", false);
  }
  json primitive = {{"attributes", attributes},
                    {"indices", binary.add_indices(mesh.indices)},
                    {"material", mesh.material},
                    {"mode", 4}};
  json out = {{"primitives", json::array({primitive})}};
  if (!mesh.name.empty()) out["name"] = mesh.name;
  return out;
}

bool is_identity(const glm::dmat4& m) {
  return m == glm::dmat4(1.0);
}

json matrix_json(const glm::dmat4& m) {
  json values = json::array();
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) values.push_back(m[column][row]);  // column-major
  }
  return values;
}

bool valid_camera(const SceneCamera& camera) {
  return camera.yfov > 0.0 && std::isfinite(camera.yfov) && camera.znear > 0.0 &&
         std::isfinite(camera.znear) && std::isfinite(camera.zfar) &&
         (camera.zfar == 0.0 || camera.zfar > camera.znear);
}

json build_document(const Scene& scene, BinaryBuilder& binary) {
  json document;
  document["asset"] = {{"version", "2.0"}, {"generator", "softao"}};
  json materials = json::array();
  for (const Material& material : scene.materials) materials.push_back(material_json(material));

  std::vector<int> written_mesh(scene.meshes.size(), -1);  // softao mesh -> glTF mesh
  json meshes = json::array();
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    if (mesh.positions.empty() || mesh.indices.size() < 3) continue;  // glTF needs count >= 1
    written_mesh[m] = static_cast<int>(meshes.size());
    meshes.push_back(mesh_json(mesh, binary));
  }

  json nodes = json::array();
  for (const Instance& instance : scene.instances) {
    if (written_mesh[instance.mesh] < 0) continue;
    json node = {{"mesh", written_mesh[instance.mesh]}};
    if (!is_identity(instance.world)) node["matrix"] = matrix_json(instance.world);
    nodes.push_back(std::move(node));
  }
  json cameras = json::array();
  for (const SceneCamera& camera : scene.cameras) {
    if (!valid_camera(camera)) continue;
    json perspective = {{"yfov", camera.yfov}, {"znear", camera.znear}};
    if (camera.zfar > 0.0) perspective["zfar"] = camera.zfar;
    cameras.push_back({{"type", "perspective"}, {"perspective", perspective}});
    json node = {{"camera", cameras.size() - 1}};
    if (!camera.name.empty()) node["name"] = camera.name;
    if (!is_identity(camera.world)) node["matrix"] = matrix_json(camera.world);
    nodes.push_back(std::move(node));
  }

  json roots = json::array();
  for (std::size_t n = 0; n < nodes.size(); ++n) roots.push_back(n);
  document["scene"] = 0;
  document["scenes"] = json::array({json{{"nodes", roots}}});
  if (!nodes.empty()) document["nodes"] = std::move(nodes);
  if (!meshes.empty()) document["meshes"] = std::move(meshes);
  if (!materials.empty()) document["materials"] = std::move(materials);
  if (!cameras.empty()) document["cameras"] = std::move(cameras);
  if (!binary.accessors().empty()) {
    document["accessors"] = std::move(binary.accessors());
    document["bufferViews"] = std::move(binary.views());
    while (binary.data().size() % 4 != 0) binary.data().push_back(0);
    document["buffers"] = json::array({json{{"byteLength", binary.data().size()}}});
  }
  return document;
}

void append_u32(std::vector<unsigned char>& out, std::uint32_t value) {
  for (int shift = 0; shift < 32; shift += 8) {
    out.push_back(static_cast<unsigned char>(value >> shift));
  }
}

std::vector<unsigned char> glb_bytes(const std::string& json_text,
                                     const std::vector<unsigned char>& bin) {
  std::string padded = json_text;
  while (padded.size() % 4 != 0) padded.push_back(' ');
  const std::size_t total = 12 + 8 + padded.size() + (bin.empty() ? 0 : 8 + bin.size());
  std::vector<unsigned char> out;
  out.reserve(total);
  append_u32(out, kGlbMagic);
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(total));
  append_u32(out, static_cast<std::uint32_t>(padded.size()));
  append_u32(out, kJsonChunk);
  out.insert(out.end(), padded.begin(), padded.end());
  if (!bin.empty()) {
    append_u32(out, static_cast<std::uint32_t>(bin.size()));
    append_u32(out, kBinChunk);
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

Status write_file_atomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  static std::atomic<unsigned> counter{0};
  const std::string temp = path + ".tmp" + std::to_string(static_cast<long>(::getpid())) + "-" +
                           std::to_string(counter.fetch_add(1));
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) return Status::error("cannot write '" + path + "': " + std::strerror(errno));
  bool ok = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const int saved_errno = errno;
  ok = (std::fclose(file) == 0) && ok;
  std::error_code error;
  if (ok) std::filesystem::rename(temp, path, error);
  if (!ok || error) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    return Status::error("cannot write '" + path + "': " +
                         (error
                              ? error.message()
                              : std::string(std::strerror(saved_errno != 0 ? saved_errno : EIO))));
  }
  return {};
}

}  // namespace

Status write_glb(const std::string& path, const Scene& scene) {
  if (Status status = scene.validate(); !status) {
    return Status::error("'" + path + "': " + status.message());
  }
  for (const Mesh& mesh : scene.meshes) {
    if (!mesh.vertex_ao.empty() && mesh.vertex_ao.size() != mesh.positions.size()) {
      return Status::error("'" + path + "': mesh '" + mesh.name + "' has " +
                           std::to_string(mesh.vertex_ao.size()) + " AO values for " +
                           std::to_string(mesh.positions.size()) + " vertices");
    }
  }
  try {
    BinaryBuilder binary;
    const json document = build_document(scene, binary);
    const std::vector<unsigned char> bytes = glb_bytes(document.dump(), binary.data());
    if (bytes.size() > std::numeric_limits<std::uint32_t>::max()) {
      return Status::error("'" + path + "': the scene needs more than 4 GiB, the GLB limit");
    }
    return write_file_atomically(path, bytes);
  } catch (const std::bad_alloc&) {
    return Status::error("'" + path + "': out of memory while writing the scene");
  } catch (const std::exception& e) {
    return Status::error("'" + path + "': " + e.what());
  }
}

}  // namespace softao
