// softao view — orbit, pan, dolly and fly on softao::Camera.
#include "view_camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace softao::view {
namespace {

glm::dvec3 unit_up(const Camera& camera) {
  const double length = glm::length(camera.up);
  return length > 0.0 ? camera.up / length : glm::dvec3(0.0, 1.0, 0.0);
}

// Any unit vector perpendicular to `axis`.
glm::dvec3 any_perpendicular(const glm::dvec3& axis) {
  const glm::dvec3 helper =
      std::abs(axis.x) < 0.9 ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0);
  return glm::normalize(glm::cross(axis, helper));
}

}  // namespace

CameraBasis camera_basis(const Camera& camera) {
  CameraBasis basis;
  const glm::dvec3 offset = camera.target - camera.eye;
  const double length = glm::length(offset);
  basis.forward = length > 0.0 ? offset / length : glm::dvec3(0.0, 0.0, -1.0);
  glm::dvec3 right = glm::cross(basis.forward, unit_up(camera));
  const double right_length = glm::length(right);
  basis.right = right_length > 1e-12 ? right / right_length : any_perpendicular(basis.forward);
  basis.up = glm::cross(basis.right, basis.forward);
  return basis;
}

double target_distance(const Camera& camera) {
  return glm::length(camera.eye - camera.target);
}

// In spherical terms around the target: polar angle from camera.up, azimuth about it.
void orbit(Camera& camera, double yaw, double pitch) {
  const glm::dvec3 up = unit_up(camera);
  const glm::dvec3 offset = camera.eye - camera.target;
  const double distance = glm::length(offset);
  if (!(distance > 0.0)) return;
  const glm::dvec3 direction = offset / distance;
  const double height = std::clamp(glm::dot(direction, up), -1.0, 1.0);
  glm::dvec3 horizontal = direction - height * up;
  const double horizontal_length = glm::length(horizontal);
  horizontal = horizontal_length > 1e-12 ? horizontal / horizontal_length : any_perpendicular(up);
  const glm::dvec3 side = glm::cross(up, horizontal);

  const double azimuth_cos = std::cos(yaw);
  const double azimuth_sin = std::sin(yaw);
  const glm::dvec3 turned = horizontal * azimuth_cos + side * azimuth_sin;

  const double polar = std::acos(height) - pitch;
  const double clamped = std::clamp(polar, kMinPoleAngle, std::numbers::pi - kMinPoleAngle);
  const glm::dvec3 new_direction = up * std::cos(clamped) + turned * std::sin(clamped);
  camera.eye = camera.target + new_direction * distance;
}

void pan(Camera& camera, double dx_pixels, double dy_pixels, int image_height) {
  if (image_height <= 0) return;
  const CameraBasis basis = camera_basis(camera);
  const double half_fov = camera.fov_y_deg * std::numbers::pi / 360.0;
  const double units_per_pixel =
      2.0 * target_distance(camera) * std::tan(half_fov) / static_cast<double>(image_height);
  // Dragging right moves the scene right, so the camera moves left; likewise for down.
  const glm::dvec3 shift = (-dx_pixels * basis.right + dy_pixels * basis.up) * units_per_pixel;
  camera.eye += shift;
  camera.target += shift;
}

void dolly(Camera& camera, double factor, double min_distance) {
  const glm::dvec3 offset = camera.eye - camera.target;
  const double distance = glm::length(offset);
  if (!(distance > 0.0) || !(factor > 0.0)) return;
  const double wanted = std::max(distance * factor, min_distance);
  camera.eye = camera.target + offset * (wanted / distance);
}

void fly(Camera& camera, double forward, double right, double up) {
  const CameraBasis basis = camera_basis(camera);
  const glm::dvec3 shift = basis.forward * forward + basis.right * right + unit_up(camera) * up;
  camera.eye += shift;
  camera.target += shift;
}

Status refit_clip_planes(const Scene& scene, const Bounds& bounds, const CameraRequest& fixed,
                         int width, int height, Camera& camera) {
  CameraRequest request;
  request.eye = camera.eye;
  request.target = camera.target;
  request.up = camera.up;
  request.fov_y_deg = camera.fov_y_deg;
  request.znear = fixed.znear;
  request.zfar = fixed.zfar;
  return resolve_camera(scene, bounds, request, width, height, camera);
}

}  // namespace softao::view
