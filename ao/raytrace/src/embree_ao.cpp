// softao — the Embree 3 reference AO. See softao/raytrace.hpp and docs/reference_ao.md.
#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "embree_world_internal.hpp"
#include "softao/raytrace.hpp"

namespace softao {
namespace {

// Sampling helpers shared with the vertex baker (embree_world.cpp).
using vertex_ao_detail::cosine_direction_local;
using vertex_ao_detail::mix64;
using vertex_ao_detail::radical_inverse_base2;
using vertex_ao_detail::tangent_basis;
using vertex_ao_detail::to_unit;

constexpr int kMaxSamples = 1 << 16;

// ---- sample sequence ----------------------------------------------------------------------

double wrap_unit(double value) {
  return value >= 1.0 ? value - 1.0 : value;
}

// Per-pixel Cranley-Patterson rotation of an N-point Hammersley set: stratified in both
// dimensions, and a function of the pixel index only (never of the thread that runs it).
struct PixelSequence {
  double shift_u = 0.0;
  double shift_v = 0.0;
  int count = 1;

  PixelSequence(std::uint64_t pixel_index, int samples) : count(samples) {
    const std::uint64_t first = mix64(pixel_index);
    shift_u = to_unit(first);
    shift_v = to_unit(mix64(first ^ 0x5851F42D4C957F2Dull));
  }
  glm::dvec2 point(int index) const {
    const double u = (static_cast<double>(index) + 0.5) / static_cast<double>(count);
    const double v = radical_inverse_base2(static_cast<std::uint32_t>(index));
    return {wrap_unit(u + shift_u), wrap_unit(v + shift_v)};
  }
};

// ---- Embree handles -----------------------------------------------------------------------

struct DeviceHandle {
  RTCDevice device = nullptr;
  ~DeviceHandle() { reset(); }
  void reset() {
    if (device != nullptr) rtcReleaseDevice(device);
    device = nullptr;
  }
};

struct SceneHandle {
  RTCScene scene = nullptr;
  ~SceneHandle() { reset(); }
  void reset() {
    if (scene != nullptr) rtcReleaseScene(scene);
    scene = nullptr;
  }
};

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void extend(Bounds& bounds, const glm::dvec3& p) {
  bounds.min = bounds.empty ? p : glm::min(bounds.min, p);
  bounds.max = bounds.empty ? p : glm::max(bounds.max, p);
  bounds.empty = false;
}

glm::dvec3 transform_point(const glm::dmat4& world, const glm::vec3& p) {
  return glm::dvec3(world * glm::dvec4(glm::dvec3(p), 1.0));
}

// What one pixel's hemisphere rays start from: the visible point (relative to the BVH origin)
// and its geometric normal facing the eye.
struct SurfacePoint {
  glm::dvec3 position;
  glm::dvec3 normal;
  double eye_distance = 0.0;
};

class EmbreeAo final : public RayTracedAo {
 public:
  explicit EmbreeAo(Context& context) : context_(context) {}
  ~EmbreeAo() override {
    scene_.reset();  // before the device it belongs to
    device_.reset();
  }

  Status prepare(const Scene& scene) override;
  Status compute(const Scene& scene, const Camera& camera, const GBuffer& gbuffer,
                 const Projection& projection, float radius, int samples,
                 std::vector<float>& ao) override;

  const RayTraceSceneInfo& info() const { return info_; }

 private:
  Status check_scene(const Scene& scene) const;
  Status create_device();
  void flatten(const Scene& scene);
  Status build();
  std::string take_device_error();
  static void on_device_error(void* self, RTCError code, const char* message);

  bool find_surface(const glm::dvec3& eye, const glm::dvec3& direction, double near_t,
                    SurfacePoint& out) const;
  float pixel_ao(const SurfacePoint& surface, std::uint64_t pixel_index, float radius,
                 int samples) const;

  Context& context_;
  DeviceHandle device_;
  SceneHandle scene_;
  const Scene* prepared_ = nullptr;
  RayTraceSceneInfo info_;
  glm::dvec3 origin_{0.0};              // world position of the BVH's (0,0,0): the bounds centre
  double scene_radius_ = 1.0;           // bounds half-diagonal
  std::vector<float> vertices_;         // xyz per vertex relative to origin_, + 1 pad float
  std::vector<std::uint32_t> indices_;  // 3 per triangle
  std::mutex error_mutex_;
  std::string device_error_;
};

void EmbreeAo::on_device_error(void* self, RTCError code, const char* message) {
  auto* ao = static_cast<EmbreeAo*>(self);
  std::lock_guard<std::mutex> lock(ao->error_mutex_);
  if (ao->device_error_.empty()) {
    ao->device_error_ = "embree error " + std::to_string(static_cast<int>(code)) + ": " +
                        (message != nullptr ? message : "(no message)");
  }
}

std::string EmbreeAo::take_device_error() {
  std::lock_guard<std::mutex> lock(error_mutex_);
  std::string error;
  error.swap(device_error_);
  return error;
}

Status EmbreeAo::check_scene(const Scene& scene) const {
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    if (scene.instances[i].mesh >= scene.meshes.size()) {
      return Status::error("raytrace: instance " + std::to_string(i) + " refers to mesh " +
                           std::to_string(scene.instances[i].mesh) + " of " +
                           std::to_string(scene.meshes.size()));
    }
  }
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.indices.size() % 3 != 0) {
      return Status::error("raytrace: mesh '" + mesh.name + "' has " +
                           std::to_string(mesh.indices.size()) + " indices, not a multiple of 3");
    }
    for (std::uint32_t index : mesh.indices) {
      if (index >= mesh.positions.size()) {
        return Status::error("raytrace: mesh '" + mesh.name + "' index " + std::to_string(index) +
                             " is out of range (" + std::to_string(mesh.positions.size()) +
                             " positions)");
      }
    }
  }
  return {};
}

Status EmbreeAo::create_device() {
  scene_.reset();
  device_.reset();
  // The device gets exactly the context's thread budget, so a build never oversubscribes.
  const std::string config = "threads=" + std::to_string(std::max(1, context_.threads()));
  device_.device = rtcNewDevice(config.c_str());
  if (device_.device == nullptr) {
    return Status::error("raytrace: cannot create the Embree device (rtcNewDevice(\"" + config +
                         "\") failed with error " + std::to_string(rtcGetDeviceError(nullptr)) +
                         ")");
  }
  rtcSetDeviceErrorFunction(device_.device, &EmbreeAo::on_device_error, this);
  return {};
}

// All instances' triangles in world space: transformed in double, stored as float relative to
// the bounds centre, so a scene placed 1e6 units from the origin keeps its precision. Triangles
// with a non-finite world vertex are left out (and counted).
void EmbreeAo::flatten(const Scene& scene) {
  Bounds bounds;
  std::uint64_t dropped = 0;
  std::vector<glm::dvec3> world;
  auto triangle_finite = [&](const Mesh& mesh, std::size_t t) {
    return finite(world[mesh.indices[3 * t]]) && finite(world[mesh.indices[3 * t + 1]]) &&
           finite(world[mesh.indices[3 * t + 2]]);
  };
  for (const Instance& instance : scene.instances) {  // pass 1: bounds of the kept triangles
    const Mesh& mesh = scene.meshes[instance.mesh];
    world.resize(mesh.positions.size());
    for (std::size_t v = 0; v < world.size(); ++v) {
      world[v] = transform_point(instance.world, mesh.positions[v]);
    }
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      if (!triangle_finite(mesh, t)) {
        ++dropped;
        continue;
      }
      for (int corner = 0; corner < 3; ++corner) {
        extend(bounds, world[mesh.indices[3 * t + corner]]);
      }
    }
  }
  origin_ = bounds.empty ? glm::dvec3(0.0) : bounds.centre();
  scene_radius_ = bounds.empty ? 1.0 : std::max(bounds.half_diagonal(), 1e-30);

  vertices_.clear();
  indices_.clear();
  for (const Instance& instance : scene.instances) {  // pass 2: relative float vertices
    const Mesh& mesh = scene.meshes[instance.mesh];
    const auto base = static_cast<std::uint32_t>(vertices_.size() / 3);
    world.resize(mesh.positions.size());
    for (std::size_t v = 0; v < world.size(); ++v) {
      world[v] = transform_point(instance.world, mesh.positions[v]);
      // Non-finite vertices are only referenced by dropped triangles (or none): park them at 0.
      const glm::dvec3 relative = finite(world[v]) ? world[v] - origin_ : glm::dvec3(0.0);
      vertices_.push_back(static_cast<float>(relative.x));
      vertices_.push_back(static_cast<float>(relative.y));
      vertices_.push_back(static_cast<float>(relative.z));
    }
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      if (!triangle_finite(mesh, t)) continue;
      for (int corner = 0; corner < 3; ++corner) {
        indices_.push_back(base + mesh.indices[3 * t + corner]);
      }
    }
  }
  vertices_.push_back(0.0f);  // Embree may read the last vertex as 16 bytes
  info_.triangles = indices_.size() / 3;
  info_.triangles_dropped = dropped;
  info_.bounds = bounds;
}

Status EmbreeAo::build() {
  scene_.scene = rtcNewScene(device_.device);
  if (scene_.scene == nullptr) {
    return Status::error("raytrace: rtcNewScene failed: " + take_device_error());
  }
  rtcSetSceneFlags(scene_.scene, RTC_SCENE_FLAG_ROBUST);  // watertight closed meshes
  rtcSetSceneBuildQuality(scene_.scene, RTC_BUILD_QUALITY_MEDIUM);
  if (!indices_.empty()) {
    RTCGeometry geometry = rtcNewGeometry(device_.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (geometry == nullptr) {
      return Status::error("raytrace: rtcNewGeometry failed: " + take_device_error());
    }
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               vertices_.data(), 0, 3 * sizeof(float), (vertices_.size() - 1) / 3);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               indices_.data(), 0, 3 * sizeof(std::uint32_t), indices_.size() / 3);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_.scene, geometry);
    rtcReleaseGeometry(geometry);  // the scene holds it now
  }
  rtcCommitScene(scene_.scene);
  if (std::string error = take_device_error(); !error.empty()) {
    return Status::error("raytrace: building the BVH failed: " + error);
  }
  return {};
}

Status EmbreeAo::prepare(const Scene& scene) {
  prepared_ = nullptr;
  info_ = {};
  if (Status status = check_scene(scene); !status) return status;
  std::uint64_t vertex_total = 0;
  for (const Instance& instance : scene.instances) {
    vertex_total += scene.meshes[instance.mesh].positions.size();
  }
  if (vertex_total >= std::numeric_limits<std::uint32_t>::max()) {
    return Status::error("raytrace: scene too large for the ray tracer (" +
                         std::to_string(vertex_total) + " instanced vertices, limit 2^32)");
  }
  if (!device_.device) {
    if (Status status = create_device(); !status) return status;
  }
  scene_.reset();
  if (rtcGetDeviceProperty(device_.device, RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED) != 0) {
    return Status::error(
        "raytrace: this Embree build culls back faces; the reference needs all "
        "geometry to occlude");
  }
  flatten(scene);
  if (Status status = build(); !status) {
    scene_.reset();
    return status;
  }
  prepared_ = &scene;
  return {};
}

// Primary visibility: the first hit beyond the near plane, with its point refined in double on
// the triangle's plane and its face normal computed in double from the stored vertices.
bool EmbreeAo::find_surface(const glm::dvec3& eye, const glm::dvec3& direction, double near_t,
                            SurfacePoint& out) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query = vertex_ao_detail::primary_ray(eye, direction, near_t);
  rtcIntersect1(scene_.scene, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  const std::size_t triangle = query.hit.primID;
  auto vertex = [&](int corner) {
    const std::size_t v = indices_[3 * triangle + corner];
    return glm::dvec3(vertices_[3 * v], vertices_[3 * v + 1], vertices_[3 * v + 2]);
  };
  const glm::dvec3 v0 = vertex(0);
  const glm::dvec3 normal = glm::cross(vertex(1) - v0, vertex(2) - v0);
  const double length = glm::length(normal);
  if (!(length > 0.0)) return false;
  out.normal = normal / length;
  double t = static_cast<double>(query.ray.tfar);
  const double facing = glm::dot(direction, out.normal);
  if (std::abs(facing) > 1e-6) t = glm::dot(v0 - eye, out.normal) / facing;
  out.position = eye + direction * t;
  out.eye_distance = t;
  if (facing > 0.0) out.normal = -out.normal;  // turn it to the eye
  return true;
}

float EmbreeAo::pixel_ao(const SurfacePoint& surface, std::uint64_t pixel_index, float radius,
                         int samples) const {
  const double offset = ray_trace_offset(surface.eye_distance, scene_radius_);
  const glm::dvec3 origin = surface.position + surface.normal * offset;
  glm::dvec3 tangent, bitangent;
  tangent_basis(surface.normal, tangent, bitangent);
  const PixelSequence sequence(pixel_index, samples);

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  int open = 0;
  for (int s = 0; s < samples; ++s) {
    const glm::dvec3 local = cosine_direction_local(sequence.point(s));
    const glm::dvec3 direction = tangent * local.x + bitangent * local.y + surface.normal * local.z;
    RTCRay ray =
        vertex_ao_detail::occlusion_ray(origin, direction, static_cast<float>(offset), radius);
    rtcOccluded1(scene_.scene, &context, &ray);
    if (ray.tfar >= 0.0f) ++open;  // Embree sets tfar = -inf on an occluded ray
  }
  return static_cast<float>(static_cast<double>(open) / static_cast<double>(samples));
}

Status EmbreeAo::compute(const Scene& scene, const Camera& camera, const GBuffer& gbuffer,
                         const Projection& projection, float radius, int samples,
                         std::vector<float>& ao) {
  if (Status st = vertex_ao_detail::check_prepared(
          "raytrace", prepared_ != nullptr && scene_.scene != nullptr, prepared_ == &scene);
      !st) {
    return st;
  }
  if (!(radius > 0.0f) || !std::isfinite(radius)) {
    return Status::error("raytrace: --radius must be a positive finite number, got " +
                         std::to_string(radius));
  }
  if (samples < 1 || samples > kMaxSamples) {
    return Status::error("raytrace: --samples must be in [1, " + std::to_string(kMaxSamples) +
                         "], got " + std::to_string(samples));
  }
  if (Status st = vertex_ao_detail::check_frame("raytrace", gbuffer, projection); !st) return st;
  ao.assign(gbuffer.pixel_count(), 1.0f);

  // Eye and pixel rays in double, relative to the BVH origin.
  const vertex_ao_detail::PixelRays rays(camera, projection, origin_);
  const bool has_normals = gbuffer.has_normals();
  const int width = gbuffer.width;
  context_.pool().parallel_for(static_cast<std::size_t>(gbuffer.height), [&](std::size_t row, int) {
    const int y = static_cast<int>(row);
    for (int x = 0; x < width; ++x) {
      const std::size_t pixel = row * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      const double depth = static_cast<double>(gbuffer.depth[pixel]);
      if (!(depth > 0.0)) continue;  // background stays 1
      double per_depth = 0.0;        // ray length per unit view depth
      const glm::dvec3 direction = rays.direction(x, y, per_depth);

      SurfacePoint surface;
      if (!find_surface(rays.eye, direction, rays.znear * per_depth, surface)) {
        // The rasterizer saw something the ray missed (a silhouette pixel): use its point/normal.
        surface.eye_distance = depth * per_depth;
        surface.position = rays.eye + direction * surface.eye_distance;
        glm::dvec3 normal(0.0);
        if (has_normals) {
          normal = rays.rotation * glm::dvec3(decode_normal(gbuffer.normal[pixel]));
        }
        const double length = glm::length(normal);
        surface.normal = length > 0.0 ? normal / length : -direction;
        if (glm::dot(surface.normal, direction) > 0.0) surface.normal = -surface.normal;
      }
      ao[pixel] = pixel_ao(surface, pixel, radius, samples);
    }
  });
  return {};
}

}  // namespace

double ray_trace_offset(double eye_distance, double scene_radius) {
  // Float rounding of a point is ~6e-8 of its eye distance (depth, primary t) and of its
  // coordinates relative to the bounds centre (at most the scene radius): a 100x margin over both.
  return 1e-5 * eye_distance + 1e-6 * scene_radius;
}

std::unique_ptr<RayTracedAo> make_embree_ao(Context& context) {
  return std::make_unique<EmbreeAo>(context);
}

RayTraceSceneInfo ray_trace_scene_info(const RayTracedAo& ao) {
  const auto* embree = dynamic_cast<const EmbreeAo*>(&ao);
  return embree != nullptr ? embree->info() : RayTraceSceneInfo{};
}

}  // namespace softao
