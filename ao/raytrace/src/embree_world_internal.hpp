// softao — shared by the vertex-AO baker and the --ao baked pass: an Embree scene of every
// instance's triangles flattened in world space, and the reference's hemisphere sampling.
//
// Vertices are stored as float relative to the centre of the world bounds (as in embree_ao.cpp,
// so far-from-origin scenes keep their precision); rays are shifted by the same centre in double.
#pragma once
#include <embree3/rtcore.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "softao/camera.hpp"
#include "softao/context.hpp"
#include "softao/gbuffer.hpp"
#include "softao/scene.hpp"
#include "softao/status.hpp"

namespace softao::vertex_ao_detail {

// ---- sampling (the same sequence family as the reference: rotated Hammersley, cosine lift) ----

// splitmix64 finaliser.
inline std::uint64_t mix64(std::uint64_t value) {
  value += 0x9E3779B97F4A7C15ull;
  value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
  value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
  return value ^ (value >> 31);
}

// A primary ray query from `origin` along `direction`, hits beyond near_t (unbounded far).
inline RTCRayHit primary_ray(const glm::dvec3& origin, const glm::dvec3& direction, double near_t) {
  RTCRayHit query{};
  query.ray.org_x = static_cast<float>(origin.x);
  query.ray.org_y = static_cast<float>(origin.y);
  query.ray.org_z = static_cast<float>(origin.z);
  query.ray.dir_x = static_cast<float>(direction.x);
  query.ray.dir_y = static_cast<float>(direction.y);
  query.ray.dir_z = static_cast<float>(direction.z);
  query.ray.tnear = static_cast<float>(near_t);
  query.ray.tfar = std::numeric_limits<float>::infinity();
  query.ray.mask = 0xFFFFFFFFu;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return query;
}

// An occlusion (shadow) ray from `origin` along `direction` over [near_t, far_t].
inline RTCRay occlusion_ray(const glm::dvec3& origin, const glm::dvec3& direction, float near_t,
                            float far_t) {
  RTCRay ray{};
  ray.org_x = static_cast<float>(origin.x);
  ray.org_y = static_cast<float>(origin.y);
  ray.org_z = static_cast<float>(origin.z);
  ray.dir_x = static_cast<float>(direction.x);
  ray.dir_y = static_cast<float>(direction.y);
  ray.dir_z = static_cast<float>(direction.z);
  ray.tnear = near_t;
  ray.tfar = far_t;
  ray.mask = 0xFFFFFFFFu;
  return ray;
}

inline double to_unit(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

inline double radical_inverse_base2(std::uint32_t index) {
  index = (index << 16) | (index >> 16);
  index = ((index & 0x00FF00FFu) << 8) | ((index & 0xFF00FF00u) >> 8);
  index = ((index & 0x0F0F0F0Fu) << 4) | ((index & 0xF0F0F0F0u) >> 4);
  index = ((index & 0x33333333u) << 2) | ((index & 0xCCCCCCCCu) >> 2);
  index = ((index & 0x55555555u) << 1) | ((index & 0xAAAAAAAAu) >> 1);
  return static_cast<double>(index) * 0x1.0p-32;
}

// An N-point Hammersley set with a Cranley-Patterson rotation hashed from `key`.
struct RotatedHammersley {
  double shift_u = 0.0;
  double shift_v = 0.0;
  int count = 1;
  RotatedHammersley(std::uint64_t key, int samples) : count(samples) {
    const std::uint64_t first = mix64(key);
    shift_u = to_unit(first);
    shift_v = to_unit(mix64(first ^ 0x5851F42D4C957F2Dull));
  }
  glm::dvec2 point(int index) const {
    double u = (static_cast<double>(index) + 0.5) / static_cast<double>(count) + shift_u;
    double v = radical_inverse_base2(static_cast<std::uint32_t>(index)) + shift_v;
    if (u >= 1.0) u -= 1.0;
    if (v >= 1.0) v -= 1.0;
    return {u, v};
  }
};

// Concentric square-to-disk map lifted to the hemisphere (+Z): cosine-weighted.
glm::dvec3 cosine_direction_local(const glm::dvec2& square);
// Orthonormal tangents of a unit normal (Duff et al. 2017).
void tangent_basis(const glm::dvec3& n, glm::dvec3& t1, glm::dvec3& t2);

// ---- the Embree scene ----------------------------------------------------------------------

class EmbreeWorld {
 public:
  EmbreeWorld() = default;
  ~EmbreeWorld();
  EmbreeWorld(const EmbreeWorld&) = delete;
  EmbreeWorld& operator=(const EmbreeWorld&) = delete;

  // Flattens every instance of `scene` (which must validate) and builds the BVH on a device with
  // the context's thread count. `who` prefixes messages ("bake", "--ao baked").
  Status build(Context& context, const Scene& scene, const std::string& who);

  RTCScene scene() const { return scene_; }
  const glm::dvec3& origin() const { return origin_; }   // world position of the BVH's (0,0,0)
  double scene_radius() const { return scene_radius_; }  // bounds half-diagonal (> 0)
  // The flattened triangle a hit's primID names: its instance and its triangle in that mesh.
  std::uint32_t triangle_instance(std::uint32_t prim) const { return triangle_instance_[prim]; }
  std::uint32_t triangle_in_mesh(std::uint32_t prim) const { return triangle_in_mesh_[prim]; }
  std::size_t triangle_count() const { return triangle_instance_.size(); }

 private:
  static void on_error(void* self, RTCError code, const char* message);
  std::string take_error();
  void release();

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  glm::dvec3 origin_{0.0};
  double scene_radius_ = 1.0;
  std::vector<float> vertices_;  // xyz relative to origin_, + 1 pad float
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint32_t> triangle_instance_;
  std::vector<std::uint32_t> triangle_in_mesh_;
  std::mutex error_mutex_;
  std::string error_;
};

inline bool finite3(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

inline glm::dvec3 to_world(const glm::dmat4& world, const glm::vec3& p) {
  return glm::dvec3(world * glm::dvec4(glm::dvec3(p), 1.0));
}

// ---- compute() of the screen-driven ray-traced passes (reference and --ao baked) -------------

// The checks their compute() starts with (`who` prefixes each message): prepared, and for this
// scene ...
inline Status check_prepared(const char* who, bool prepared, bool same_scene) {
  if (!prepared) return Status::error(std::string(who) + ": compute() called before prepare()");
  if (!same_scene) {
    return Status::error(std::string(who) +
                         ": compute() called for a scene other than the prepared one");
  }
  return Status();
}

// ... and a G-buffer with depth that matches the projection.
inline Status check_frame(const char* who, const GBuffer& gbuffer, const Projection& projection) {
  const int width = gbuffer.width, height = gbuffer.height;
  if (width <= 0 || height <= 0 || gbuffer.depth.size() != gbuffer.pixel_count() ||
      projection.width != width || projection.height != height) {
    return Status::error(std::string(who) + ": G-buffer " + std::to_string(width) + "x" +
                         std::to_string(height) + " does not match the projection " +
                         std::to_string(projection.width) + "x" +
                         std::to_string(projection.height) + " or its depth channel");
  }
  return Status();
}

// Eye rays through pixel centres, in double, with the eye relative to the BVH origin.
struct PixelRays {
  glm::dmat3 rotation;  // view to world
  glm::dvec3 eye;
  double tan_x, tan_y, znear;
  int width, height;
  PixelRays(const Camera& camera, const Projection& projection, const glm::dvec3& origin) {
    const glm::dmat4 camera_to_world = glm::inverse(camera.view());
    rotation = glm::dmat3(camera_to_world);
    eye = glm::dvec3(camera_to_world[3]) - origin;
    tan_x = static_cast<double>(projection.tan_half_fov_x);
    tan_y = static_cast<double>(projection.tan_half_fov_y);
    znear = static_cast<double>(projection.znear);
    width = projection.width;
    height = projection.height;
  }
  // Unit direction through pixel (x, y), and the ray's length per unit of view depth.
  glm::dvec3 direction(int x, int y, double& per_depth) const {
    const double ndc_x = (x + 0.5) * 2.0 / width - 1.0;
    const double ndc_y = 1.0 - (y + 0.5) * 2.0 / height;
    const glm::dvec3 unnormalised = rotation * glm::dvec3(ndc_x * tan_x, ndc_y * tan_y, -1.0);
    per_depth = glm::length(unnormalised);
    return unnormalised / per_depth;
  }
};

}  // namespace softao::vertex_ao_detail
