// softao — writing a Scene as a binary glTF 2.0 file (.glb), e.g. the output of `softao bake`.
#pragma once
#include <string>

#include "softao/scene.hpp"
#include "softao/status.hpp"

namespace softao {

// Writes `scene` (which must validate) to `path` as GLB: one glTF mesh per softao Mesh with one
// TRIANGLES primitive (POSITION with min/max, UNSIGNED_INT indices, and — when the mesh has
// vertex_ao — COLOR_0 as float vec4 (ao, ao, ao, 1) plus the scalar float attribute `_AO`), one
// node per instance (its world matrix, omitted when identity), the materials (baseColorFactor,
// doubleSided) and the perspective cameras as nodes. Empty meshes and the instances drawing them
// are left out. Written through a temporary file renamed into place: a failure leaves no file.
Status write_glb(const std::string& path, const Scene& scene);

}  // namespace softao
