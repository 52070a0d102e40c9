// softao — scene description: meshes in their own space, placed by instances.
//
// Meshes keep float positions in mesh space; instances carry a double-precision world matrix.
// The rasterizer composes view × world in double per instance (camera-relative), so a scene
// placed 1e6 units from the origin keeps its precision.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "softao/status.hpp"

namespace softao {

struct Material {
  std::string name;
  glm::vec4 base_color{1.0f};  // glTF baseColorFactor (linear RGBA)
  bool double_sided = false;   // false: back faces are culled
};

// One triangle list. Strips and fans are converted to lists at load time, with glTF's winding.
struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;    // mesh space
  std::vector<std::uint32_t> indices;  // 3 per triangle, each < positions.size()
  std::uint32_t material = 0;          // index into Scene::materials
  // Baked ambient occlusion per vertex (k_A in [0, 1]), aligned with `positions`; empty when the
  // mesh has none. Filled by the glTF loader from a `_AO` attribute (or COLOR_0's red channel)
  // and by `softao bake`; only `--ao baked` reads it.
  std::vector<float> vertex_ao;
  std::size_t triangle_count() const { return indices.size() / 3; }
};

struct Instance {
  std::uint32_t mesh = 0;
  glm::dmat4 world{1.0};  // mesh space -> world space; a negative determinant flips the winding
};

// A glTF camera node (perspective only), for --camera.
struct SceneCamera {
  std::string name;
  glm::dmat4 world{1.0};  // camera -> world; the camera looks down its local -Z, up is local +Y
  double yfov = 0.0;      // radians
  double znear = 0.0;
  double zfar = 0.0;  // 0 = infinite (glTF: absent)
};

struct Bounds {
  glm::dvec3 min{0.0};
  glm::dvec3 max{0.0};
  bool empty = true;
  glm::dvec3 centre() const { return (min + max) * 0.5; }
  double half_diagonal() const { return glm::length(max - min) * 0.5; }
  void extend(const glm::dvec3& p);
};

struct Scene {
  std::vector<Material> materials;  // never empty once loaded (glTF's default material is added)
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<SceneCamera> cameras;

  std::size_t triangle_count() const;  // over instances
  // World bounding box of the drawn (indexed) vertices of every instance.
  Bounds world_bounds() const;
  // Checks every index and material reference; names the first culprit.
  Status validate() const;
  // The part of validate() that costs one comparison per mesh and instance: their material and
  // mesh references. (Rasterizer::render makes the same checks, and checks vertex indices, as it
  // reads them, so a hand-built scene that breaks them gets an error, not an out-of-bounds read.)
  Status validate_references() const;
  // Its first half: every mesh's material reference.
  Status validate_mesh_materials() const;
};

// Loads a .gltf or .glb file (default scene, node hierarchy, TRIANGLES/STRIP/FAN primitives).
// Textures are never decoded. Errors name the file and what is wrong.
Status load_gltf(const std::string& path, Scene& out);
// The same from memory (for fuzzing and embedders); base_dir resolves external URIs.
Status load_gltf_from_memory(const unsigned char* data, std::size_t size,
                             const std::string& base_dir, bool binary, Scene& out);

// Scenes generated in code. Names: "default", "cornell", "spheres", "city:N".
Status make_builtin_scene(const std::string& name, Scene& out);
// The names with a one-line description each, for --list-builtins.
std::vector<std::pair<std::string, std::string>> builtin_scene_list();

}  // namespace softao
