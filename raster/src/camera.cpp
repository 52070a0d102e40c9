#include "softao/camera.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

namespace softao {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite3(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Shortest text that parses back to the same double.
std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string vec_flag(const glm::dvec3& v) {
  return shortest(v.x) + "," + shortest(v.y) + "," + shortest(v.z);
}

// Index or name lookup of a glTF camera node.
const SceneCamera* find_scene_camera(const Scene& scene, const std::string& key) {
  for (const SceneCamera& c : scene.cameras) {
    if (c.name == key) return &c;
  }
  std::size_t index = 0;
  const auto [ptr, ec] = std::from_chars(key.data(), key.data() + key.size(), index);
  if (ec == std::errc() && ptr == key.data() + key.size() && index < scene.cameras.size()) {
    return &scene.cameras[index];
  }
  return nullptr;
}

}  // namespace

glm::dmat4 Camera::view() const {
  return glm::lookAt(eye, target, up);
}

std::string Camera::to_flags() const {
  return "--eye " + vec_flag(eye) + " --target " + vec_flag(target) + " --up " + vec_flag(up) +
         " --fov " + shortest(fov_y_deg) + " --near " + shortest(znear) + " --far " +
         shortest(zfar);
}

// The projection runs in single precision: a field of view or clip distance that float cannot
// hold is refused here rather than producing a silent zero or infinity downstream.
static Status validate_projection(double fov_y_deg, double znear, double zfar) {
  if (!(fov_y_deg >= kMinFovDeg && fov_y_deg < 180.0)) {
    return Status::error("--fov: " + shortest(fov_y_deg) + " is not in [" + shortest(kMinFovDeg) +
                         ", 180)");
  }
  if (!(znear > 0.0) || !std::isfinite(znear)) {
    return Status::error("--near: " + shortest(znear) + " must be a positive finite distance");
  }
  if (!(static_cast<float>(znear) >= std::numeric_limits<float>::min())) {
    return Status::error("--near: " + shortest(znear) + " is too small for single precision");
  }
  if (!(zfar > znear) || !std::isfinite(zfar)) {
    return Status::error("--far: " + shortest(zfar) + " must be finite and greater than --near " +
                         shortest(znear));
  }
  if (!(static_cast<float>(zfar) <= std::numeric_limits<float>::max())) {
    return Status::error("--far: " + shortest(zfar) + " is too large for single precision");
  }
  return {};
}

Status Camera::validate() const {
  if (Status s = validate_projection(fov_y_deg, znear, zfar); !s) return s;
  if (!finite3(eye)) return Status::error("--eye: not a finite point");
  if (!finite3(target)) return Status::error("--target: not a finite point");
  if (!finite3(up)) return Status::error("--up: not a finite vector");
  const glm::dvec3 forward = target - eye;
  const double length = glm::length(forward);
  if (!(length > 0.0) || !std::isfinite(length)) {
    return Status::error("--eye/--target: the eye and the target coincide");
  }
  const double up_length = glm::length(up);
  if (!(up_length > 0.0)) return Status::error("--up: the zero vector has no direction");
  const double sine = glm::length(glm::cross(forward / length, up / up_length));
  if (!(sine > 1e-9)) return Status::error("--up: parallel to the view direction");

  return {};
}

Status resolve_camera(const Scene& scene, const Bounds& scene_bounds, const CameraRequest& request,
                      int width, int height, Camera& out) {
  if (width <= 0 || height <= 0) return Status::error("--size: the image has no pixels");
  Bounds bounds = scene_bounds;
  if (bounds.empty) {
    bounds.empty = false;
    bounds.min = glm::dvec3(-1.0);
    bounds.max = glm::dvec3(1.0);
  }
  const double aspect = static_cast<double>(width) / height;

  Camera camera;
  std::optional<double> node_near, node_far;
  if (request.scene_camera) {
    const SceneCamera* node = find_scene_camera(scene, *request.scene_camera);
    if (node == nullptr) {
      return Status::error("--camera: no camera node named or numbered '" + *request.scene_camera +
                           "' (the scene has " + std::to_string(scene.cameras.size()) + ")");
    }
    camera.eye = glm::dvec3(node->world * glm::dvec4(0, 0, 0, 1));
    camera.target = camera.eye + glm::dvec3(node->world * glm::dvec4(0, 0, -1, 0));
    camera.up = glm::dvec3(node->world * glm::dvec4(0, 1, 0, 0));
    camera.fov_y_deg = node->yfov * 180.0 / kPi;
    if (node->znear > 0.0) node_near = node->znear;
    if (node->zfar > 0.0) node_far = node->zfar;
  } else {
    camera.fov_y_deg = 60.0;
    camera.target = bounds.centre();
    camera.up = glm::dvec3(0, 1, 0);
  }
  if (request.fov_y_deg) camera.fov_y_deg = *request.fov_y_deg;
  if (!(camera.fov_y_deg >= kMinFovDeg && camera.fov_y_deg < 180.0)) {
    return validate_projection(camera.fov_y_deg, 1.0, 2.0);  // names --fov
  }
  if (request.up) camera.up = *request.up;
  if (request.target) camera.target = *request.target;
  if (!request.scene_camera) {
    const double fov_y = camera.fov_y_deg * kPi / 180.0;
    const double fov_x = 2.0 * std::atan(std::tan(fov_y * 0.5) * aspect);
    const double distance = bounds.half_diagonal() / std::sin(std::min(fov_y, fov_x) * 0.5);
    camera.eye = camera.target + glm::normalize(glm::dvec3(1, 1, 2)) * distance;
  }
  if (request.eye) camera.eye = *request.eye;

  // Clip planes from the view depths of the box corners (each flag defaulted on its own).
  if (!finite3(camera.eye) || !finite3(camera.target) || camera.eye == camera.target) {
    return camera.validate();
  }
  const glm::dmat4 view = camera.view();
  double nearest = std::numeric_limits<double>::infinity();
  double farthest = -std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 p((corner & 1) ? bounds.max.x : bounds.min.x,
                       (corner & 2) ? bounds.max.y : bounds.min.y,
                       (corner & 4) ? bounds.max.z : bounds.min.z);
    const double depth = -(view * glm::dvec4(p, 1.0)).z;
    nearest = std::min(nearest, depth);
    farthest = std::max(farthest, depth);
  }
  double zfar = node_far.value_or(1.01 * farthest);
  if (!(zfar > 0.0)) zfar = 1.0;  // the whole box is behind the eye: any positive range works
  double znear = node_near.value_or(std::max(zfar / 1000.0, 0.99 * nearest));
  if (request.zfar) zfar = *request.zfar;
  if (request.znear) znear = *request.znear;
  if (!request.znear && !(znear < zfar)) znear = zfar / 1000.0;
  camera.znear = znear;
  camera.zfar = zfar;
  Status status = camera.validate();
  if (!status) return status;
  out = camera;
  return {};
}

}  // namespace softao
