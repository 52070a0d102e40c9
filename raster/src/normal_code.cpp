// softao — the public normal-code functions (softao/gbuffer.hpp): the kernels' own encoder and
// decoder (simd/normal_code.inl) on the scalar reference wrapper, so a caller decoding a G-buffer
// gets the bits the AO and shading passes see.
#include <cstddef>
#include <cstdint>

#include "simd_scalar.hpp"
#include "softao/gbuffer.hpp"

namespace softao {
namespace normal_code_scalar {
using namespace simd_scalar;
#include "normal_code.inl"

// Codes [0, count) in groups of kLanes, the last group padded with background.
void decode(const std::uint32_t* codes, std::size_t count, float* xyz) {
  for (std::size_t i = 0; i < count; i += kLanes) {
    const std::size_t lanes = kLanes;
    const std::size_t n = count - i < lanes ? count - i : lanes;
    vint code = splat_i(static_cast<std::int32_t>(kNoNormal));
    for (std::size_t l = 0; l < n; ++l) code.v[l] = static_cast<std::int32_t>(codes[i + l]);
    vfloat x, y, z;
    decode_normals(code, x, y, z);
    for (std::size_t l = 0; l < n; ++l) {
      xyz[3 * (i + l) + 0] = x.v[l];
      xyz[3 * (i + l) + 1] = y.v[l];
      xyz[3 * (i + l) + 2] = z.v[l];
    }
  }
}
}  // namespace normal_code_scalar

std::uint32_t encode_normal(const glm::vec3& n) {
  using namespace simd_scalar;
  const vint code = normal_code_scalar::encode_normals(splat(n.x), splat(n.y), splat(n.z));
  return static_cast<std::uint32_t>(code.v[0]);
}

std::uint32_t encode_direction(const glm::dvec3& d) {
  using namespace simd_scalar;
  const vint code = normal_code_scalar::encode_directions(splat_d(d.x), splat_d(d.y), splat_d(d.z));
  return static_cast<std::uint32_t>(code.v[0]);
}

glm::vec3 decode_normal(std::uint32_t code) {
  glm::vec3 n;
  normal_code_scalar::decode(&code, 1, &n.x);
  return n;
}

void decode_normals(const std::uint32_t* codes, std::size_t count, float* xyz) {
  normal_code_scalar::decode(codes, count, xyz);
}

}  // namespace softao
