// softao — scene bookkeeping: bounds, triangle counts, validation.
#include "softao/scene.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace softao {

void Bounds::extend(const glm::dvec3& p) {
  if (empty) {
    min = p;
    max = p;
    empty = false;
    return;
  }
  min = glm::min(min, p);
  max = glm::max(max, p);
}

std::size_t Scene::triangle_count() const {
  std::size_t total = 0;
  for (const Instance& instance : instances) {
    if (instance.mesh < meshes.size()) total += meshes[instance.mesh].triangle_count();
  }
  return total;
}

namespace {

// The vertices a mesh's triangles actually use, each once: unreferenced vertices are not drawn,
// so they must not widen the bounds (and hence the default framing).
std::vector<std::uint32_t> referenced_vertices(const Mesh& mesh) {
  std::vector<char> used(mesh.positions.size(), 0);
  const std::size_t index_count = mesh.triangle_count() * 3;
  for (std::size_t i = 0; i < index_count; ++i) {
    const std::uint32_t index = mesh.indices[i];
    if (index < used.size()) used[index] = 1;
  }
  std::vector<std::uint32_t> vertices;
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (used[v]) vertices.push_back(static_cast<std::uint32_t>(v));
  }
  return vertices;
}

bool is_finite(const glm::dvec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

bool is_finite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  return true;
}

std::string mesh_label(const Scene& scene, std::size_t index) {
  const std::string& name = scene.meshes[index].name;
  return "mesh " + std::to_string(index) + (name.empty() ? "" : " '" + name + "'");
}

}  // namespace

Bounds Scene::world_bounds() const {
  std::vector<std::vector<std::uint32_t>> used(meshes.size());
  std::vector<char> used_known(meshes.size(), 0);
  Bounds bounds;
  for (const Instance& instance : instances) {
    if (instance.mesh >= meshes.size()) continue;
    if (!used_known[instance.mesh]) {
      used[instance.mesh] = referenced_vertices(meshes[instance.mesh]);
      used_known[instance.mesh] = 1;
    }
    const Mesh& mesh = meshes[instance.mesh];
    for (std::uint32_t v : used[instance.mesh]) {
      // World matrices are affine (glTF node transforms), so w stays 1.
      const glm::dvec3 p =
          glm::dvec3(instance.world * glm::dvec4(glm::dvec3(mesh.positions[v]), 1.0));
      // Non-finite vertices are dropped by the rasterizer, so they do not count here either.
      if (is_finite(p)) bounds.extend(p);
    }
  }
  return bounds;
}

Status Scene::validate() const {
  if (Status s = validate_references(); !s) return s;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const Mesh& mesh = meshes[m];
    if (mesh.indices.size() % 3 != 0) {
      return Status::error(mesh_label(*this, m) + ": index count " +
                           std::to_string(mesh.indices.size()) + " is not a multiple of 3");
    }
    if (!mesh.vertex_ao.empty() && mesh.vertex_ao.size() != mesh.positions.size()) {
      return Status::error(mesh_label(*this, m) + ": " + std::to_string(mesh.vertex_ao.size()) +
                           " baked AO values for " + std::to_string(mesh.positions.size()) +
                           " vertices");
    }
    for (std::size_t i = 0; i < mesh.indices.size(); ++i) {
      if (mesh.indices[i] >= mesh.positions.size()) {
        return Status::error(mesh_label(*this, m) + ": index " + std::to_string(i) + " = " +
                             std::to_string(mesh.indices[i]) + " >= vertex count " +
                             std::to_string(mesh.positions.size()));
      }
    }
  }
  for (std::size_t i = 0; i < instances.size(); ++i) {
    if (!is_finite(instances[i].world)) {
      return Status::error("instance " + std::to_string(i) + " (" +
                           mesh_label(*this, instances[i].mesh) + "): non-finite world matrix");
    }
  }
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    if (!is_finite(cameras[c].world)) {
      return Status::error("camera " + std::to_string(c) + " '" + cameras[c].name +
                           "': non-finite world matrix");
    }
  }
  return Status();
}

Status Scene::validate_mesh_materials() const {
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    if (meshes[m].material >= materials.size()) {
      return Status::error(mesh_label(*this, m) + ": material " +
                           std::to_string(meshes[m].material) + " out of range (" +
                           std::to_string(materials.size()) + " materials)");
    }
  }
  return Status();
}

Status Scene::validate_references() const {
  if (Status s = validate_mesh_materials(); !s) return s;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    if (instances[i].mesh >= meshes.size()) {
      return Status::error("instance " + std::to_string(i) + ": mesh " +
                           std::to_string(instances[i].mesh) + " out of range (" +
                           std::to_string(meshes.size()) + " meshes)");
    }
  }
  return Status();
}

}  // namespace softao
