// softao view — camera motion for the viewer: orbit, pan, dolly (zoom) and fly, as pure math on
// softao::Camera so it can be tested without a window.
#pragma once
#include <glm/glm.hpp>

#include "softao/camera.hpp"
#include "softao/scene.hpp"
#include "softao/status.hpp"

namespace softao::view {

// The camera's orthonormal frame in world space.
struct CameraBasis {
  glm::dvec3 forward;  // eye -> target
  glm::dvec3 right;
  glm::dvec3 up;  // the camera's own up, perpendicular to forward
};
CameraBasis camera_basis(const Camera& camera);

// How close the view direction may come to camera.up when orbiting (radians), so the view
// never becomes degenerate (up parallel to the view).
inline constexpr double kMinPoleAngle = 0.01;

// Rotates the eye around the target: `yaw` radians about camera.up, then `pitch` radians
// towards camera.up (positive raises the eye). The distance to the target is kept.
void orbit(Camera& camera, double yaw, double pitch);

// Moves eye and target together in the view plane so that a point at the target's depth
// follows the cursor: dx, dy are the drag in pixels (x right, y down) of an image of
// `image_height` pixels.
void pan(Camera& camera, double dx_pixels, double dy_pixels, int image_height);

// Scales the eye-target distance by `factor` (< 1 moves closer), never below `min_distance`.
void dolly(Camera& camera, double factor, double min_distance);

// Moves eye and target together: `forward` along the view direction, `right` along the
// camera's right, `up` along camera.up (world units).
void fly(Camera& camera, double forward, double right, double up);

// The eye-target distance.
double target_distance(const Camera& camera);

// Near and far from CONTRACT.md's framing rule for the camera's current eye, target, up and
// fov, as `softao render` would choose them for these flags; explicit planes in `fixed` (the
// user's --near / --far) are kept.
Status refit_clip_planes(const Scene& scene, const Bounds& bounds, const CameraRequest& fixed,
                         int width, int height, Camera& camera);

}  // namespace softao::view
