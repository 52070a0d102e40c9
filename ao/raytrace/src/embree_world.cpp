// softao — the flattened world-space Embree scene and the sampling helpers shared by the
// vertex-AO baker and the --ao baked pass.
#include <algorithm>
#include <limits>

#include "embree_world_internal.hpp"

namespace softao::vertex_ao_detail {

glm::dvec3 cosine_direction_local(const glm::dvec2& square) {
  const double a = 2.0 * square.x - 1.0;
  const double b = 2.0 * square.y - 1.0;
  constexpr double kQuarterPi = 0.78539816339744830962;
  double radius = 0.0;
  double angle = 0.0;
  if (a * a > b * b) {
    radius = a;
    angle = kQuarterPi * (b / a);
  } else if (b != 0.0) {
    radius = b;
    angle = 2.0 * kQuarterPi - kQuarterPi * (a / b);
  }
  const double x = radius * std::cos(angle);
  const double y = radius * std::sin(angle);
  return {x, y, std::sqrt(std::max(0.0, 1.0 - x * x - y * y))};
}

void tangent_basis(const glm::dvec3& n, glm::dvec3& t1, glm::dvec3& t2) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double b = n.x * n.y * a;
  t1 = {1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
  t2 = {b, sign + n.y * n.y * a, -n.y};
}

EmbreeWorld::~EmbreeWorld() {
  release();
}

void EmbreeWorld::release() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);  // before the device it belongs to
  if (device_ != nullptr) rtcReleaseDevice(device_);
  scene_ = nullptr;
  device_ = nullptr;
}

void EmbreeWorld::on_error(void* self, RTCError code, const char* message) {
  auto* world = static_cast<EmbreeWorld*>(self);
  std::lock_guard<std::mutex> lock(world->error_mutex_);
  if (world->error_.empty()) {
    world->error_ = "embree error " + std::to_string(static_cast<int>(code)) + ": " +
                    (message != nullptr ? message : "(no message)");
  }
}

std::string EmbreeWorld::take_error() {
  std::lock_guard<std::mutex> lock(error_mutex_);
  std::string error;
  error.swap(error_);
  return error;
}

Status EmbreeWorld::build(Context& context, const Scene& scene, const std::string& who) {
  release();
  if (Status status = scene.validate(); !status) {
    return Status::error(who + ": " + status.message());
  }
  std::uint64_t vertex_total = 0;
  std::uint64_t triangle_total = 0;
  for (const Instance& instance : scene.instances) {
    vertex_total += scene.meshes[instance.mesh].positions.size();
    triangle_total += scene.meshes[instance.mesh].triangle_count();
  }
  if (vertex_total >= std::numeric_limits<std::uint32_t>::max() ||
      triangle_total >= std::numeric_limits<std::uint32_t>::max()) {
    return Status::error(who + ": scene too large for the ray tracer (" +
                         std::to_string(vertex_total) + " instanced vertices, limit 2^32)");
  }

  // World positions in double, once; the bounds centre becomes the BVH origin.
  std::vector<glm::dvec3> world;
  world.reserve(static_cast<std::size_t>(vertex_total));
  Bounds bounds;
  for (const Instance& instance : scene.instances) {
    for (const glm::vec3& p : scene.meshes[instance.mesh].positions) {
      world.push_back(to_world(instance.world, p));
      if (finite3(world.back())) bounds.extend(world.back());
    }
  }
  origin_ = bounds.empty ? glm::dvec3(0.0) : bounds.centre();
  scene_radius_ = bounds.empty ? 1.0 : std::max(bounds.half_diagonal(), 1e-30);

  vertices_.clear();
  vertices_.reserve(3 * world.size() + 1);
  for (const glm::dvec3& p : world) {
    const glm::dvec3 relative = finite3(p) ? p - origin_ : glm::dvec3(0.0);
    vertices_.push_back(static_cast<float>(relative.x));
    vertices_.push_back(static_cast<float>(relative.y));
    vertices_.push_back(static_cast<float>(relative.z));
  }
  vertices_.push_back(0.0f);  // Embree may read the last vertex as 16 bytes
  indices_.clear();
  triangle_instance_.clear();
  triangle_in_mesh_.clear();
  std::uint32_t base = 0;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Mesh& mesh = scene.meshes[scene.instances[i].mesh];
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      bool keep = true;
      for (int c = 0; c < 3; ++c) keep = keep && finite3(world[base + mesh.indices[3 * t + c]]);
      if (!keep) continue;  // a non-finite world vertex: left out
      for (int c = 0; c < 3; ++c) indices_.push_back(base + mesh.indices[3 * t + c]);
      triangle_instance_.push_back(static_cast<std::uint32_t>(i));
      triangle_in_mesh_.push_back(static_cast<std::uint32_t>(t));
    }
    base += static_cast<std::uint32_t>(mesh.positions.size());
  }

  // The device gets exactly the context's thread budget.
  const std::string config = "threads=" + std::to_string(std::max(1, context.threads()));
  device_ = rtcNewDevice(config.c_str());
  if (device_ == nullptr) {
    return Status::error(who + ": cannot create the Embree device (rtcNewDevice(\"" + config +
                         "\") failed)");
  }
  rtcSetDeviceErrorFunction(device_, &EmbreeWorld::on_error, this);
  scene_ = rtcNewScene(device_);
  if (scene_ == nullptr) return Status::error(who + ": rtcNewScene failed: " + take_error());
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
  if (!indices_.empty()) {
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (geometry == nullptr) return Status::error(who + ": rtcNewGeometry failed: " + take_error());
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               vertices_.data(), 0, 3 * sizeof(float), (vertices_.size() - 1) / 3);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               indices_.data(), 0, 3 * sizeof(std::uint32_t), indices_.size() / 3);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);  // the scene holds it now
  }
  rtcCommitScene(scene_);
  if (std::string error = take_error(); !error.empty()) {
    release();
    return Status::error(who + ": building the BVH failed: " + error);
  }
  return {};
}

}  // namespace softao::vertex_ao_detail
