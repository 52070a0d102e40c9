// softao — glTF 2.0 loader (.gltf / .glb) on top of tinygltf 2.7.
//
// tinygltf parses the JSON and resolves buffers; everything it does not check (accessor and
// bufferView ranges, strides, sparse data, index values, the node graph) is checked here before
// any data is read, because inputs may be hostile (fuzzing). Textures are never decoded and
// external files are only read from inside the scene's folder.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "softao/scene.hpp"

// tinygltf: header-only build, no image codec, no image files, no JSON schema magic.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <tiny_gltf.h>
#pragma GCC diagnostic pop

namespace softao {
namespace {

constexpr std::uint64_t kMaxFileBytes = 1ull << 30;       // 1 GiB: .gltf, .glb and .bin alike
constexpr std::size_t kMaxNodeDepth = 1024;               // deeper hierarchies are refused
constexpr std::size_t kMaxZeroFilledElements = 1u << 24;  // accessors without a bufferView
constexpr std::size_t kMaxMessageChars = 240;  // data URIs can make tinygltf's errors huge

// ---------------------------------------------------------------------------------------------
// Messages

// The first non-empty line of a (possibly multi-line) tinygltf message, trimmed and capped.
std::string first_line(const std::string& text) {
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    std::size_t lead = 0;
    while (lead < line.size() && std::isspace(static_cast<unsigned char>(line[lead]))) ++lead;
    line.erase(0, lead);
    if (!line.empty()) {
      if (line.size() > kMaxMessageChars) line = line.substr(0, kMaxMessageChars) + "...";
      for (char& c : line) {
        if (c == '\r' || c == '\t') c = ' ';
      }
      return line;
    }
    begin = end + 1;
  }
  return std::string();
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ---------------------------------------------------------------------------------------------
// File system callbacks: external URIs resolve inside the scene's folder only.

struct FileAccess {
  std::string base_dir;  // empty: no external files at all
  std::string refusal;   // why the last external URI was refused (tinygltf only says "not found")
};

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void*) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) {
    if (err) *err += "cannot open file\n";
    return false;
  }
  const std::streamoff size = file.tellg();
  if (size < 0 || static_cast<std::uint64_t>(size) > kMaxFileBytes) {
    if (err) *err += "file larger than " + std::to_string(kMaxFileBytes) + " bytes\n";
    return false;
  }
  out->resize(static_cast<std::size_t>(size));
  file.seekg(0);
  if (size > 0 && !file.read(reinterpret_cast<char*>(out->data()), size)) {
    if (err) *err += "read error\n";
    return false;
  }
  return true;
}

// tinygltf hands us base_dir + "/" + uri (also "./" + uri, which we never allow).
bool external_file_exists(const std::string& joined, void* user) {
  auto& access = *static_cast<FileAccess*>(user);
  const std::string prefix = access.base_dir.empty() || access.base_dir.back() == '/'
                                 ? access.base_dir
                                 : access.base_dir + "/";
  if (access.base_dir.empty() || joined.compare(0, prefix.size(), prefix) != 0) {
    if (access.refusal.empty()) {
      access.refusal = "external file '" + joined + "' refused (no scene folder)";
    }
    return false;
  }
  const std::string uri = joined.substr(prefix.size());
  const bool absolute = !uri.empty() && (uri[0] == '/' || uri[0] == '\\');
  bool parent_reference = false;
  std::size_t begin = 0;
  while (begin <= uri.size()) {
    std::size_t end = uri.find_first_of("/\\", begin);
    if (end == std::string::npos) end = uri.size();
    if (uri.compare(begin, end - begin, "..") == 0 && end - begin == 2) parent_reference = true;
    begin = end + 1;
  }
  if (absolute || parent_reference || uri.find(':') != std::string::npos) {
    access.refusal = "external URI '" + uri + "' refused: it must stay inside the scene's folder";
    return false;
  }
  std::ifstream probe(joined, std::ios::binary);
  if (!probe) {
    access.refusal = "missing external file '" + uri + "'";
    return false;
  }
  return true;
}

std::string expand_nothing(const std::string& path, void*) {
  return path;
}

bool write_nothing(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is disabled\n";
  return false;
}

// Textures are never decoded: accept every image without touching its bytes.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// ---------------------------------------------------------------------------------------------
// GLB container check, against the real byte count, before tinygltf sees the data.

std::uint32_t read_u32_le(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

bool has_glb_magic(const unsigned char* data, std::size_t size) {
  return size >= 4 && std::memcmp(data, "glTF", 4) == 0;
}

Status check_glb_layout(const unsigned char* data, std::size_t size) {
  if (size < 20) return Status::error("GLB too short (" + std::to_string(size) + " bytes)");
  if (!has_glb_magic(data, size)) return Status::error("not a GLB file (bad magic)");
  const std::uint32_t version = read_u32_le(data + 4);
  if (version != 2) {
    return Status::error("GLB version " + std::to_string(version) + " (only 2 is supported)");
  }
  const std::uint64_t declared = read_u32_le(data + 8);
  if (declared > size) {
    return Status::error("GLB header length " + std::to_string(declared) +
                         " exceeds the file size " + std::to_string(size));
  }
  const std::uint64_t json_length = read_u32_le(data + 12);
  if (read_u32_le(data + 16) != 0x4E4F534Au) return Status::error("GLB first chunk is not JSON");
  if (json_length == 0 || 20 + json_length > declared) {
    return Status::error("GLB JSON chunk length " + std::to_string(json_length) +
                         " exceeds the file length " + std::to_string(declared));
  }
  const std::uint64_t bin_header = 20 + json_length;
  if (bin_header == declared) return Status();
  if (bin_header + 8 > declared) return Status::error("GLB truncated after the JSON chunk");
  const std::uint64_t bin_length = read_u32_le(data + bin_header);
  if (bin_header + 8 + bin_length > declared) {
    return Status::error("GLB BIN chunk length " + std::to_string(bin_length) +
                         " exceeds the file length " + std::to_string(declared));
  }
  return Status();
}

// Required extensions we honour; the material/texture ones do not change geometry, and
// textures are never decoded, so ignoring their content is correct for this renderer.
bool extension_supported(const std::string& name) {
  static const std::array<const char*, 16> kSupported = {"KHR_mesh_quantization",
                                                         "KHR_materials_unlit",
                                                         "KHR_materials_pbrSpecularGlossiness",
                                                         "KHR_materials_emissive_strength",
                                                         "KHR_materials_clearcoat",
                                                         "KHR_materials_ior",
                                                         "KHR_materials_specular",
                                                         "KHR_materials_transmission",
                                                         "KHR_materials_volume",
                                                         "KHR_materials_sheen",
                                                         "KHR_materials_iridescence",
                                                         "KHR_materials_anisotropy",
                                                         "KHR_materials_variants",
                                                         "KHR_texture_transform",
                                                         "KHR_texture_basisu",
                                                         "EXT_texture_webp"};
  return std::find(kSupported.begin(), kSupported.end(), name) != kSupported.end();
}

// ---------------------------------------------------------------------------------------------
// JSON pre-check: tinygltf silently skips members of the wrong type and reports unsupported
// required extensions only indirectly, so the document is checked here first.

constexpr std::size_t kMaxJsonDepth = 256;

// Nesting depth of arrays/objects, outside strings; bounds every recursive walk below.
Status check_json_depth(const char* text, std::size_t size) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        return Status::error("JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                             " levels");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return Status();
}

enum Kind : unsigned { kObject = 1, kArray = 2, kNumber = 4, kIndex = 8, kString = 16, kBool = 32 };

// Expected kinds of the glTF members whose type matters; members not listed are not checked.
unsigned expected_kinds(const std::string& key) {
  static const std::pair<const char*, unsigned> kTable[] = {
      {"name", kString},
      {"uri", kString},
      {"type", kString},
      {"mimeType", kString},
      {"alphaMode", kString},
      {"asset", kObject},
      {"attributes", kObject},
      {"pbrMetallicRoughness", kObject},
      {"normalTexture", kObject},
      {"occlusionTexture", kObject},
      {"emissiveTexture", kObject},
      {"baseColorTexture", kObject},
      {"metallicRoughnessTexture", kObject},
      {"sparse", kObject},
      {"values", kObject},
      {"perspective", kObject},
      {"orthographic", kObject},
      {"extensions", kObject},
      {"primitives", kArray},
      {"children", kArray},
      {"nodes", kArray},
      {"scenes", kArray},
      {"meshes", kArray},
      {"accessors", kArray},
      {"bufferViews", kArray},
      {"buffers", kArray},
      {"materials", kArray},
      {"matrix", kArray},
      {"translation", kArray},
      {"baseColorFactor", kArray},
      {"emissiveFactor", kArray},
      {"extensionsUsed", kArray},
      {"extensionsRequired", kArray},
      {"targets", kArray},
      {"weights", kArray},
      {"min", kArray},
      {"max", kArray},
      {"cameras", kArray},
      {"images", kArray},
      {"textures", kArray},
      {"samplers", kArray},
      {"skins", kArray},
      {"animations", kArray},
      {"joints", kArray},
      {"scale", kNumber | kArray},
      {"rotation", kNumber | kArray},
      {"indices", kIndex | kObject},
      {"strength", kNumber},
      {"metallicFactor", kNumber},
      {"roughnessFactor", kNumber},
      {"alphaCutoff", kNumber},
      {"yfov", kNumber},
      {"znear", kNumber},
      {"zfar", kNumber},
      {"aspectRatio", kNumber},
      {"xmag", kNumber},
      {"ymag", kNumber},
      {"index", kIndex},
      {"texCoord", kIndex},
      {"bufferView", kIndex},
      {"buffer", kIndex},
      {"byteOffset", kIndex},
      {"byteLength", kIndex},
      {"byteStride", kIndex},
      {"count", kIndex},
      {"componentType", kIndex},
      {"mesh", kIndex},
      {"camera", kIndex},
      {"skin", kIndex},
      {"material", kIndex},
      {"mode", kIndex},
      {"scene", kIndex},
      {"source", kIndex},
      {"sampler", kIndex},
      {"target", kIndex | kObject},
      {"POSITION", kIndex},
      {"doubleSided", kBool},
      {"normalized", kBool},
  };
  for (const auto& [name, kinds] : kTable) {
    if (key == name) return kinds;
  }
  return 0;
}

bool is_index(const nlohmann::json& value) {
  if (value.is_number_unsigned()) return true;
  if (value.is_number_integer()) return value.get<std::int64_t>() >= 0;
  if (value.is_number_float()) {
    const double v = value.get<double>();
    return v >= 0.0 && v == std::floor(v) && v < 9.0e15;
  }
  return false;
}

bool has_kind(const nlohmann::json& value, unsigned kinds) {
  return ((kinds & kObject) && value.is_object()) || ((kinds & kArray) && value.is_array()) ||
         ((kinds & kNumber) && value.is_number()) || ((kinds & kIndex) && is_index(value)) ||
         ((kinds & kString) && value.is_string()) || ((kinds & kBool) && value.is_boolean());
}

std::string kind_names(unsigned kinds) {
  std::string names;
  const std::pair<unsigned, const char*> kNames[] = {
      {kObject, "an object"}, {kArray, "an array"},
      {kNumber, "a number"},  {kIndex, "a non-negative integer"},
      {kString, "a string"},  {kBool, "a boolean"}};
  for (const auto& [kind, name] : kNames) {
    if (kinds & kind) names += (names.empty() ? "" : " or ") + std::string(name);
  }
  return names;
}

// Walks the document (not inside extras or extension bodies, whose schemas are not ours).
Status check_member_types(const nlohmann::json& node, const std::string& where) {
  if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      Status status = check_member_types(node[i], where + "[" + std::to_string(i) + "]");
      if (!status) return status;
    }
    return Status();
  }
  if (!node.is_object()) return Status();
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string& key = it.key();
    const std::string path = where.empty() ? key : where + "." + key;
    if (key == "extras") continue;
    const unsigned kinds = expected_kinds(key);
    if (kinds != 0 && !has_kind(it.value(), kinds)) {
      return Status::error("'" + path + "' must be " + kind_names(kinds));
    }
    if (key == "extensions") {
      for (auto ext = it.value().begin(); ext != it.value().end(); ++ext) {
        if (!ext.value().is_object()) {
          return Status::error("'" + path + "." + ext.key() + "' must be an object");
        }
      }
      continue;
    }
    if (key == "attributes") {
      for (auto attr = it.value().begin(); attr != it.value().end(); ++attr) {
        if (!is_index(attr.value())) {
          return Status::error("'" + path + "." + attr.key() + "' must be a non-negative integer");
        }
      }
      continue;
    }
    // Index lists; the top-level "nodes" is the node array itself and is walked instead.
    if (key == "children" || key == "joints" || (key == "nodes" && !where.empty())) {
      for (std::size_t i = 0; i < it.value().size(); ++i) {
        if (!is_index(it.value()[i])) {
          return Status::error("'" + path + "[" + std::to_string(i) +
                               "]' must be a non-negative integer");
        }
      }
      continue;
    }
    if (key == "extensionsUsed" || key == "extensionsRequired") {
      for (const auto& entry : it.value()) {
        if (!entry.is_string()) return Status::error("'" + path + "' must list strings");
      }
      continue;
    }
    Status status = check_member_types(it.value(), path);
    if (!status) return status;
  }
  return Status();
}

Status precheck_json(const char* text, std::size_t size) {
  Status status = check_json_depth(text, size);
  if (!status) return status;
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text, text + size);
  } catch (const std::exception& e) {
    return Status::error("malformed JSON: " + first_line(e.what()));
  }
  if (!document.is_object()) return Status::error("malformed glTF: the JSON root is not an object");
  const auto required = document.find("extensionsRequired");
  if (required != document.end() && required->is_array()) {
    std::string unsupported;
    for (const auto& entry : *required) {
      if (entry.is_string() && !extension_supported(entry.get<std::string>())) {
        unsupported += (unsupported.empty() ? "" : ", ") + entry.get<std::string>();
      }
    }
    if (!unsupported.empty()) {
      return Status::error("required extension(s) not supported: " + unsupported);
    }
  }
  return check_member_types(document, "");
}

// ---------------------------------------------------------------------------------------------
// Accessors: every range is checked against the real buffer before a single element is read.

std::size_t component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

std::size_t component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

// A checked window of `count` elements of `element_bytes` each, `stride` apart.
struct ElementRange {
  const unsigned char* base = nullptr;  // nullptr: all zeros (accessor without a bufferView)
  std::size_t stride = 0;
  std::size_t count = 0;
};

// [offset, offset + (count-1)*stride + element_bytes) must fit in `limit` bytes; no overflow.
bool range_fits(std::uint64_t offset, std::uint64_t count, std::uint64_t stride,
                std::uint64_t element_bytes, std::uint64_t limit) {
  if (count == 0) return offset <= limit;
  if (offset > limit || element_bytes > limit - offset) return false;
  const std::uint64_t room = limit - offset - element_bytes;  // bytes available for the strides
  return stride == 0 || (count - 1) <= room / stride;
}

class ModelReader {
 public:
  explicit ModelReader(const tinygltf::Model& model) : model_(model) {}

  Status check_buffer_views() const {
    for (std::size_t i = 0; i < model_.bufferViews.size(); ++i) {
      const tinygltf::BufferView& view = model_.bufferViews[i];
      if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size()) {
        return Status::error("bufferView " + std::to_string(i) + " names missing buffer " +
                             std::to_string(view.buffer));
      }
      const std::size_t buffer_bytes =
          model_.buffers[static_cast<std::size_t>(view.buffer)].data.size();
      if (!range_fits(view.byteOffset, 1, 0, view.byteLength, buffer_bytes)) {
        return Status::error(
            "bufferView " + std::to_string(i) + " (offset " + std::to_string(view.byteOffset) +
            ", length " + std::to_string(view.byteLength) + ") is out of range of buffer " +
            std::to_string(view.buffer) + " (" + std::to_string(buffer_bytes) + " bytes)");
      }
    }
    return Status();
  }

  // The element window of one bufferView-backed block (`what` names it in errors).
  Status view_range(int view_index, std::size_t byte_offset, std::size_t count,
                    std::size_t element_bytes, bool allow_stride, const std::string& what,
                    ElementRange& out) const {
    if (view_index < 0 || static_cast<std::size_t>(view_index) >= model_.bufferViews.size()) {
      return Status::error(what + " names missing bufferView " + std::to_string(view_index));
    }
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<std::size_t>(view_index)];
    std::size_t stride = element_bytes;
    if (allow_stride && view.byteStride != 0) {
      if (view.byteStride < element_bytes) {
        return Status::error(what + ": byteStride " + std::to_string(view.byteStride) +
                             " is smaller than an element (" + std::to_string(element_bytes) +
                             " bytes)");
      }
      stride = view.byteStride;
    }
    if (!range_fits(byte_offset, count, stride, element_bytes, view.byteLength)) {
      return Status::error(what + " (offset " + std::to_string(byte_offset) + ", " +
                           std::to_string(count) + " elements, stride " + std::to_string(stride) +
                           ") is out of range of bufferView " + std::to_string(view_index) + " (" +
                           std::to_string(view.byteLength) + " bytes)");
    }
    const auto& buffer = model_.buffers[static_cast<std::size_t>(view.buffer)].data;
    out.base = buffer.data() + view.byteOffset + byte_offset;
    out.stride = stride;
    out.count = count;
    return Status();
  }

  // Reads accessor `index` as `wanted_components` values per element, converted by `convert`
  // (component pointer, component type, normalized) -> T. Sparse substitution is applied.
  template <typename T, typename Convert>
  Status read(int index, std::size_t wanted_components, Convert convert,
              std::vector<T>& out) const {
    const std::string what = "accessor " + std::to_string(index);
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size()) {
      return Status::error("missing accessor " + std::to_string(index));
    }
    const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(index)];
    const std::size_t comp_bytes = component_size(accessor.componentType);
    if (comp_bytes == 0) {
      return Status::error(what + ": bad component type " + std::to_string(accessor.componentType));
    }
    if (component_count(accessor.type) != wanted_components) {
      return Status::error(what + ": type has " + std::to_string(component_count(accessor.type)) +
                           " components, expected " + std::to_string(wanted_components));
    }
    const std::size_t element_bytes = comp_bytes * wanted_components;
    ElementRange elements;
    if (accessor.bufferView >= 0) {
      Status status = view_range(accessor.bufferView, accessor.byteOffset, accessor.count,
                                 element_bytes, true, what, elements);
      if (!status) return status;
    } else {
      // No data: all zeros unless sparse. The count is not backed by bytes, so it is capped.
      if (accessor.count > kMaxZeroFilledElements) {
        return Status::error(what + ": count " + std::to_string(accessor.count) +
                             " without a bufferView exceeds " +
                             std::to_string(kMaxZeroFilledElements));
      }
      elements.count = accessor.count;
    }

    // Only now is the count known to be backed by real data.
    out.assign(elements.count * wanted_components, T{});
    if (elements.base != nullptr) {
      for (std::size_t e = 0; e < elements.count; ++e) {
        const unsigned char* element = elements.base + e * elements.stride;
        for (std::size_t c = 0; c < wanted_components; ++c) {
          out[e * wanted_components + c] =
              convert(element + c * comp_bytes, accessor.componentType, accessor.normalized);
        }
      }
    } else {
      const unsigned char zeros[8] = {};
      for (std::size_t i = 0; i < out.size(); ++i) {
        out[i] = convert(zeros, accessor.componentType, accessor.normalized);
      }
    }
    if (accessor.sparse.isSparse) {
      return apply_sparse(accessor, what, comp_bytes, wanted_components, convert, out);
    }
    return Status();
  }

 private:
  template <typename T, typename Convert>
  Status apply_sparse(const tinygltf::Accessor& accessor, const std::string& what,
                      std::size_t comp_bytes, std::size_t components, Convert convert,
                      std::vector<T>& out) const {
    const auto& sparse = accessor.sparse;
    if (sparse.count < 0 || static_cast<std::size_t>(sparse.count) > accessor.count) {
      return Status::error(what + ": sparse count " + std::to_string(sparse.count) +
                           " exceeds the accessor count " + std::to_string(accessor.count));
    }
    const std::size_t count = static_cast<std::size_t>(sparse.count);
    const std::size_t index_bytes = component_size(sparse.indices.componentType);
    if (sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      return Status::error(what + ": bad sparse index component type " +
                           std::to_string(sparse.indices.componentType));
    }
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
      return Status::error(what + ": negative sparse byteOffset");
    }
    ElementRange indices;
    ElementRange values;
    Status status =
        view_range(sparse.indices.bufferView, static_cast<std::size_t>(sparse.indices.byteOffset),
                   count, index_bytes, false, what + " sparse indices", indices);
    if (!status) return status;
    status =
        view_range(sparse.values.bufferView, static_cast<std::size_t>(sparse.values.byteOffset),
                   count, comp_bytes * components, false, what + " sparse values", values);
    if (!status) return status;
    for (std::size_t s = 0; s < count; ++s) {
      const std::uint32_t target =
          read_index(indices.base + s * indices.stride, sparse.indices.componentType);
      if (target >= accessor.count) {
        return Status::error(what + ": sparse index " + std::to_string(target) + " >= count " +
                             std::to_string(accessor.count));
      }
      const unsigned char* value = values.base + s * values.stride;
      for (std::size_t c = 0; c < components; ++c) {
        out[target * components + c] =
            convert(value + c * comp_bytes, accessor.componentType, accessor.normalized);
      }
    }
    return Status();
  }

 public:
  static std::uint32_t read_index(const unsigned char* p, int component_type) {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return p[0];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v = 0;
        std::memcpy(&v, p, 2);
        return v;
      }
      default: {
        std::uint32_t v = 0;
        std::memcpy(&v, p, 4);
        return v;
      }
    }
  }

 private:
  const tinygltf::Model& model_;
};

// Float positions, or KHR_mesh_quantization integers (normalized or not).
float position_component(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v = 0;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<std::int8_t>(p[0]);
      return normalized ? std::max(static_cast<float>(v) / 127.0f, -1.0f) : static_cast<float>(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? static_cast<float>(p[0]) / 255.0f : static_cast<float>(p[0]);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v = 0;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(static_cast<float>(v) / 32767.0f, -1.0f) : static_cast<float>(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v = 0;
      std::memcpy(&v, p, 2);
      return normalized ? static_cast<float>(v) / 65535.0f : static_cast<float>(v);
    }
    default:
      return 0.0f;  // rejected before reading
  }
}

std::uint32_t index_component(const unsigned char* p, int component_type, bool) {
  return ModelReader::read_index(p, component_type);
}

// ---------------------------------------------------------------------------------------------
// Scene conversion

bool uses_extension(const tinygltf::Model& model, const std::string& name) {
  const auto used = [&](const std::vector<std::string>& list) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  return used(model.extensionsUsed) || used(model.extensionsRequired);
}

bool all_finite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  return true;
}

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, Scene& scene)
      : model_(model), reader_(model), scene_(scene) {}

  Status build() {
    Status status = check_extensions();
    if (!status) return status;
    status = reader_.check_buffer_views();
    if (!status) return status;
    convert_materials();
    std::vector<int> roots;
    status = root_nodes(roots);
    if (!status) return status;
    on_path_.assign(model_.nodes.size(), 0);
    visited_.assign(model_.nodes.size(), 0);
    mesh_primitives_.assign(model_.meshes.size(), {});
    mesh_converted_.assign(model_.meshes.size(), 0);
    for (int root : roots) {
      status = visit(root, glm::dmat4(1.0), 0);
      if (!status) return status;
    }
    // Without scenes every node that is nobody's child is a root, so a node no root reached
    // lies on (or below) a cycle: refused like any cyclic graph, not silently left out.
    if (model_.scenes.empty()) {
      for (std::size_t n = 0; n < model_.nodes.size(); ++n) {
        if (!visited_[n]) {
          return Status::error("cyclic node graph at " +
                               node_label(static_cast<int>(n), model_.nodes[n]) +
                               " (no root reaches it)");
        }
      }
    }
    if (scene_.materials.empty()) default_material();
    return scene_.validate();
  }

 private:
  Status check_extensions() const {
    std::string unsupported;
    for (const std::string& name : model_.extensionsRequired) {
      if (!extension_supported(name)) unsupported += (unsupported.empty() ? "" : ", ") + name;
    }
    if (!unsupported.empty()) {
      return Status::error("required extension(s) not supported: " + unsupported);
    }
    return Status();
  }

  void convert_materials() {
    for (const tinygltf::Material& source : model_.materials) {
      Material material;
      material.name = source.name;
      const auto& factor = source.pbrMetallicRoughness.baseColorFactor;
      if (factor.size() == 4 &&
          std::all_of(factor.begin(), factor.end(), [](double v) { return std::isfinite(v); })) {
        material.base_color =
            glm::vec4(static_cast<float>(factor[0]), static_cast<float>(factor[1]),
                      static_cast<float>(factor[2]), static_cast<float>(factor[3]));
      }
      material.double_sided = source.doubleSided;
      scene_.materials.push_back(material);
    }
  }

  // glTF's default material (white, single-sided), added once on first use.
  std::uint32_t default_material() {
    if (default_material_ == kNone) {
      Material material;
      material.name = "default";
      default_material_ = static_cast<std::uint32_t>(scene_.materials.size());
      scene_.materials.push_back(material);
    }
    return default_material_;
  }

  Status root_nodes(std::vector<int>& roots) const {
    if (!model_.scenes.empty()) {
      const int chosen = model_.defaultScene < 0 ? 0 : model_.defaultScene;
      if (static_cast<std::size_t>(chosen) >= model_.scenes.size()) {
        return Status::error("default scene " + std::to_string(chosen) + " does not exist (" +
                             std::to_string(model_.scenes.size()) + " scenes)");
      }
      roots = model_.scenes[static_cast<std::size_t>(chosen)].nodes;
      return Status();
    }
    // No scenes: every node that is nobody's child.
    std::vector<char> is_child(model_.nodes.size(), 0);
    for (const tinygltf::Node& node : model_.nodes) {
      for (int child : node.children) {
        if (child >= 0 && static_cast<std::size_t>(child) < is_child.size()) {
          is_child[static_cast<std::size_t>(child)] = 1;
        }
      }
    }
    for (std::size_t n = 0; n < model_.nodes.size(); ++n) {
      if (!is_child[n]) roots.push_back(static_cast<int>(n));
    }
    return Status();
  }

  static Status local_matrix(const tinygltf::Node& node, const std::string& what, glm::dmat4& out) {
    if (!node.matrix.empty()) {
      if (node.matrix.size() != 16) {
        return Status::error(what + ": matrix has " + std::to_string(node.matrix.size()) +
                             " values");
      }
      out = glm::make_mat4(node.matrix.data());  // column-major, as glTF stores it
    } else {
      glm::dmat4 translation(1.0), rotation(1.0), scale(1.0);
      if (!node.translation.empty()) {
        if (node.translation.size() != 3) {
          return Status::error(what + ": translation needs 3 values");
        }
        translation[3] =
            glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
      }
      if (!node.rotation.empty()) {
        if (node.rotation.size() != 4) return Status::error(what + ": rotation needs 4 values");
        glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1],
                     node.rotation[2]);  // w, x, y, z
        const double length = glm::length(q);
        if (!(length > 0.0) || !std::isfinite(length)) {
          return Status::error(what + ": rotation quaternion is zero or non-finite");
        }
        rotation = glm::mat4_cast(q / length);
      }
      if (!node.scale.empty()) {
        if (node.scale.size() != 3) return Status::error(what + ": scale needs 3 values");
        scale[0][0] = node.scale[0];
        scale[1][1] = node.scale[1];
        scale[2][2] = node.scale[2];
      }
      out = translation * rotation * scale;
    }
    if (!all_finite(out)) return Status::error(what + ": non-finite transform");
    return Status();
  }

  static std::string node_label(int index, const tinygltf::Node& node) {
    return "node " + std::to_string(index) + (node.name.empty() ? "" : " '" + node.name + "'");
  }

  Status visit(int index, const glm::dmat4& parent, std::size_t depth) {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.nodes.size()) {
      return Status::error("missing node " + std::to_string(index));
    }
    const std::size_t n = static_cast<std::size_t>(index);
    const tinygltf::Node& node = model_.nodes[n];
    const std::string what = node_label(index, node);
    if (on_path_[n]) return Status::error("cyclic node graph at " + what);
    // A node reached twice without a cycle has two parents (not a tree); refusing it keeps the
    // walk linear in the node count instead of exponential on hostile DAGs.
    if (visited_[n]) return Status::error(what + " is reached twice (more than one parent)");
    if (depth >= kMaxNodeDepth) {
      return Status::error("node hierarchy deeper than " + std::to_string(kMaxNodeDepth) + " at " +
                           what);
    }
    on_path_[n] = 1;
    visited_[n] = 1;

    glm::dmat4 local;
    Status status = local_matrix(node, what, local);
    if (!status) return status;
    const glm::dmat4 world = parent * local;
    if (!all_finite(world)) return Status::error(what + ": non-finite world transform");

    if (node.mesh >= 0) {
      status = instantiate_mesh(node.mesh, world, what);
      if (!status) return status;
    }
    if (node.camera >= 0) {
      status = add_camera(node, world, what);
      if (!status) return status;
    }
    for (int child : node.children) {
      status = visit(child, world, depth + 1);
      if (!status) return status;
    }
    on_path_[n] = 0;
    return Status();
  }

  Status add_camera(const tinygltf::Node& node, const glm::dmat4& world, const std::string& what) {
    if (static_cast<std::size_t>(node.camera) >= model_.cameras.size()) {
      return Status::error(what + " names missing camera " + std::to_string(node.camera));
    }
    const tinygltf::Camera& source = model_.cameras[static_cast<std::size_t>(node.camera)];
    if (source.type != "perspective") return Status();  // orthographic cameras are not offered
    SceneCamera camera;
    camera.name = !node.name.empty() ? node.name : source.name;
    camera.world = world;
    camera.yfov = source.perspective.yfov;
    camera.znear = source.perspective.znear;
    camera.zfar = source.perspective.zfar;
    if (!std::isfinite(camera.yfov) || !std::isfinite(camera.znear) ||
        !std::isfinite(camera.zfar)) {
      return Status::error(what + ": camera " + std::to_string(node.camera) +
                           " has non-finite parameters");
    }
    scene_.cameras.push_back(camera);
    return Status();
  }

  Status instantiate_mesh(int mesh_index, const glm::dmat4& world, const std::string& what) {
    if (static_cast<std::size_t>(mesh_index) >= model_.meshes.size()) {
      return Status::error(what + " names missing mesh " + std::to_string(mesh_index));
    }
    const std::size_t m = static_cast<std::size_t>(mesh_index);
    if (!mesh_converted_[m]) {
      Status status = convert_mesh(m);
      if (!status) return status;
      mesh_converted_[m] = 1;
    }
    for (std::uint32_t mesh : mesh_primitives_[m]) {
      scene_.instances.push_back(Instance{mesh, world});
    }
    return Status();
  }

  Status convert_mesh(std::size_t m) {
    const tinygltf::Mesh& source = model_.meshes[m];
    for (std::size_t p = 0; p < source.primitives.size(); ++p) {
      const std::string what = "mesh " + std::to_string(m) +
                               (source.name.empty() ? "" : " '" + source.name + "'") +
                               " primitive " + std::to_string(p);
      Mesh mesh;
      bool drawn = false;
      Status status = convert_primitive(source.primitives[p], m, what, mesh, drawn);
      if (!status) return status;
      if (!drawn) continue;
      mesh.name =
          source.primitives.size() == 1 ? source.name : source.name + "#" + std::to_string(p);
      mesh_primitives_[m].push_back(static_cast<std::uint32_t>(scene_.meshes.size()));
      scene_.meshes.push_back(std::move(mesh));
    }
    return Status();
  }

  Status convert_primitive(const tinygltf::Primitive& primitive, std::size_t mesh_index,
                           const std::string& what, Mesh& mesh, bool& drawn) {
    drawn = false;
    switch (primitive.mode) {
      case TINYGLTF_MODE_POINTS:
      case TINYGLTF_MODE_LINE:
      case TINYGLTF_MODE_LINE_LOOP:
      case TINYGLTF_MODE_LINE_STRIP:
        return Status();  // not surfaces: ignored
      case TINYGLTF_MODE_TRIANGLES:
      case TINYGLTF_MODE_TRIANGLE_STRIP:
      case TINYGLTF_MODE_TRIANGLE_FAN:
        break;
      default:
        return Status::error(what + ": bad primitive mode " + std::to_string(primitive.mode));
    }
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) return Status();  // nothing to draw

    Status status = read_positions(position->second, mesh_index, what, mesh.positions);
    if (!status) return status;
    status = read_vertex_ao(primitive, what, mesh);
    if (!status) return status;

    std::vector<std::uint32_t> indices;
    if (primitive.indices >= 0) {
      status = read_indices(primitive.indices, what, indices);
      if (!status) return status;
    } else {
      indices.resize(mesh.positions.size());
      for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<std::uint32_t>(i);
    }
    for (std::uint32_t index : indices) {
      if (index >= mesh.positions.size()) {
        return Status::error(what + ": index value " + std::to_string(index) + " >= vertex count " +
                             std::to_string(mesh.positions.size()));
      }
    }
    triangulate(primitive.mode, indices, mesh.indices);

    if (primitive.material >= 0) {
      if (static_cast<std::size_t>(primitive.material) >= model_.materials.size()) {
        return Status::error(what + " names missing material " +
                             std::to_string(primitive.material));
      }
      mesh.material = static_cast<std::uint32_t>(primitive.material);
    } else {
      mesh.material = default_material();
    }
    drawn = true;
    return Status();
  }

  Status read_positions(int accessor_index, std::size_t mesh_index, const std::string& what,
                        std::vector<glm::vec3>& positions) const {
    if (accessor_index < 0 || static_cast<std::size_t>(accessor_index) >= model_.accessors.size()) {
      return Status::error(what + ": POSITION names missing accessor " +
                           std::to_string(accessor_index));
    }
    const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(accessor_index)];
    if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
      const bool quantized = accessor.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
                             accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                             accessor.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
                             accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      if (!quantized || !uses_extension(model_, "KHR_mesh_quantization")) {
        return Status::error(
            what + ": POSITION accessor " + std::to_string(accessor_index) +
            " has component type " + std::to_string(accessor.componentType) +
            (quantized ? " (needs KHR_mesh_quantization)" : " (bad component type)"));
      }
    }
    std::vector<float> values;
    Status status = reader_.read(accessor_index, 3, position_component, values);
    if (!status) return Status::error(what + ": POSITION " + status.message());
    for (float v : values) {
      if (!std::isfinite(v)) {
        return Status::error("non-finite position in accessor " + std::to_string(accessor_index) +
                             " of mesh " + std::to_string(mesh_index));
      }
    }
    positions.resize(values.size() / 3);
    // An accessor may hold no elements: memcpy's pointers must not be null even for 0 bytes
    // (UBSan, found by fuzz_gltf).
    if (!positions.empty()) {
      std::memcpy(positions.data(), values.data(), positions.size() * sizeof(glm::vec3));
    }
    return Status();
  }

  // Baked AO for --ao baked (softao bake writes both): the scalar attribute `_AO`, else the red
  // channel of COLOR_0; float or normalized unsigned byte/short, one value per vertex, clamped to
  // [0, 1]. A bad `_AO` is an error; a COLOR_0 that does not fit is ordinary colour data, ignored.
  Status read_vertex_ao(const tinygltf::Primitive& primitive, const std::string& what,
                        Mesh& mesh) const {
    const auto named = primitive.attributes.find("_AO");
    const bool from_named = named != primitive.attributes.end();
    const auto colour = primitive.attributes.find("COLOR_0");
    if (!from_named && colour == primitive.attributes.end()) return Status();
    const int accessor_index = from_named ? named->second : colour->second;
    const std::string label = what + (from_named ? ": _AO" : ": COLOR_0");
    auto fail = [&](const std::string& message) {
      mesh.vertex_ao.clear();
      return from_named ? Status::error(label + " " + message) : Status();
    };
    if (accessor_index < 0 || static_cast<std::size_t>(accessor_index) >= model_.accessors.size()) {
      return fail("names missing accessor " + std::to_string(accessor_index));
    }
    const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(accessor_index)];
    const std::size_t components = from_named ? 1 : component_count(accessor.type);
    const bool usable_type =
        accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
        (accessor.normalized && (accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                 accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
    if (!usable_type) {
      return fail("accessor " + std::to_string(accessor_index) +
                  " is not float or normalized unsigned");
    }
    if (components != 1 && components != 3 && components != 4) {
      return fail("has an unusable accessor type");
    }
    std::vector<float> values;
    Status status = reader_.read(accessor_index, components, position_component, values);
    if (!status) return fail(status.message());
    if (values.size() != components * mesh.positions.size()) {
      return fail("has " + std::to_string(values.size() / components) + " values for " +
                  std::to_string(mesh.positions.size()) + " vertices");
    }
    mesh.vertex_ao.resize(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.vertex_ao.size(); ++v) {
      const float value = values[v * components];
      if (!std::isfinite(value)) return fail("holds a non-finite value");
      mesh.vertex_ao[v] = std::clamp(value, 0.0f, 1.0f);
    }
    return Status();
  }

  Status read_indices(int accessor_index, const std::string& what,
                      std::vector<std::uint32_t>& indices) const {
    if (static_cast<std::size_t>(accessor_index) >= model_.accessors.size()) {
      return Status::error(what + ": indices name missing accessor " +
                           std::to_string(accessor_index));
    }
    const int type = model_.accessors[static_cast<std::size_t>(accessor_index)].componentType;
    if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      return Status::error(what + ": index accessor " + std::to_string(accessor_index) +
                           " has bad component type " + std::to_string(type));
    }
    Status status = reader_.read(accessor_index, 1, index_component, indices);
    if (!status) return Status::error(what + ": indices " + status.message());
    return Status();
  }

  // Strips and fans become lists with glTF's winding: strip triangle i is (i, i+1, i+2) for even
  // i and (i+1, i, i+2) for odd i; fan triangle i is (0, i+1, i+2).
  static void triangulate(int mode, const std::vector<std::uint32_t>& in,
                          std::vector<std::uint32_t>& out) {
    out.clear();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      out.assign(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(in.size() / 3 * 3));
      return;
    }
    if (in.size() < 3) return;
    out.reserve((in.size() - 2) * 3);
    for (std::size_t i = 0; i + 2 < in.size(); ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        const bool even = i % 2 == 0;
        out.push_back(even ? in[i] : in[i + 1]);
        out.push_back(even ? in[i + 1] : in[i]);
        out.push_back(in[i + 2]);
      } else {
        out.push_back(in[0]);
        out.push_back(in[i + 1]);
        out.push_back(in[i + 2]);
      }
    }
  }

  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const tinygltf::Model& model_;
  ModelReader reader_;
  Scene& scene_;
  std::uint32_t default_material_ = kNone;
  std::vector<char> on_path_;
  std::vector<char> visited_;
  std::vector<std::vector<std::uint32_t>> mesh_primitives_;  // glTF mesh -> softao meshes
  std::vector<char> mesh_converted_;
};

// Parses bytes already in memory; `label` prefixes every message.
Status parse_and_build(const unsigned char* data, std::size_t size, const std::string& base_dir,
                       bool binary, const std::string& label, Scene& out) {
  out = Scene();
  if (size > kMaxFileBytes) {
    return Status::error(label + ": larger than " + std::to_string(kMaxFileBytes) + " bytes");
  }
  const char* json_text = reinterpret_cast<const char*>(data);
  std::size_t json_size = size;
  if (binary) {
    Status layout = check_glb_layout(data, size);
    if (!layout) return Status::error(label + ": " + layout.message());
    json_text += 20;
    json_size = read_u32_le(data + 12);
  }
  Status json_status = precheck_json(json_text, json_size);
  if (!json_status) return Status::error(label + ": " + json_status.message());

  FileAccess access{base_dir, {}};
  tinygltf::TinyGLTF parser;
  parser.SetImageLoader(skip_image, nullptr);
  parser.SetFsCallbacks(tinygltf::FsCallbacks{external_file_exists, expand_nothing, read_whole_file,
                                              write_nothing, &access});
  tinygltf::Model model;
  std::string error;
  std::string warning;
  bool parsed = false;
  try {
    if (binary) {
      parsed = parser.LoadBinaryFromMemory(&model, &error, &warning, data,
                                           static_cast<unsigned int>(size), base_dir);
    } else {
      parsed =
          parser.LoadASCIIFromString(&model, &error, &warning, reinterpret_cast<const char*>(data),
                                     static_cast<unsigned int>(size), base_dir);
    }
  } catch (const std::exception& e) {
    return Status::error(label + ": glTF parser failed: " + first_line(e.what()));
  } catch (...) {
    return Status::error(label + ": glTF parser failed");
  }
  if (!parsed) {
    std::string reason = !access.refusal.empty() ? access.refusal : first_line(error);
    if (reason.empty()) reason = first_line(warning);
    if (reason.empty()) reason = "malformed glTF";
    return Status::error(label + ": " + reason);
  }

  try {
    SceneBuilder builder(model, out);
    Status status = builder.build();
    if (!status) {
      out = Scene();
      return Status::error(label + ": " + status.message());
    }
  } catch (const std::bad_alloc&) {
    out = Scene();
    return Status::error(label + ": out of memory while converting the scene");
  }
  return Status();
}

std::string parent_folder(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

Status load_gltf(const std::string& path, Scene& out) {
  out = Scene();
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) return Status::error(path + ": cannot open file");
  const std::streamoff size = file.tellg();
  if (size < 0) return Status::error(path + ": cannot read file");
  if (static_cast<std::uint64_t>(size) > kMaxFileBytes) {
    return Status::error(path + ": file larger than " + std::to_string(kMaxFileBytes) + " bytes");
  }
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  file.seekg(0);
  if (size > 0 && !file.read(reinterpret_cast<char*>(bytes.data()), size)) {
    return Status::error(path + ": read error");
  }
  const std::string extension = lower(path);
  bool binary = has_glb_magic(bytes.data(), bytes.size());
  if (ends_with(extension, ".glb")) {
    binary = true;
  } else if (ends_with(extension, ".gltf")) {
    binary = false;
  }
  if (bytes.empty()) return Status::error(path + ": empty file");
  return parse_and_build(bytes.data(), bytes.size(), parent_folder(path), binary, path, out);
}

Status load_gltf_from_memory(const unsigned char* data, std::size_t size,
                             const std::string& base_dir, bool binary, Scene& out) {
  out = Scene();
  if (data == nullptr || size == 0) return Status::error("<memory>: empty glTF data");
  return parse_and_build(data, size, base_dir, binary || has_glb_magic(data, size), "<memory>",
                         out);
}

}  // namespace softao
