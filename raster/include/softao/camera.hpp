// softao — camera and projection conventions (see ../shared/CONTRACT.md).
// View = lookAt(eye, target, up), right-handed, looking down -Z. Perspective with vertical fov,
// aspect W/H. Pixel (x, y), y = 0 at the top, samples at its centre (x + 0.5, y + 0.5).
#pragma once
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "softao/scene.hpp"

namespace softao {

// Smallest vertical field of view accepted, in degrees: below it the float projection's
// scale (1 / tan) loses the precision the snapping needs.
inline constexpr double kMinFovDeg = 1e-3;

struct Camera {
  glm::dvec3 eye{0.0, 0.0, 1.0};
  glm::dvec3 target{0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov_y_deg = 60.0;
  double znear = 0.1;
  double zfar = 100.0;

  glm::dmat4 view() const;  // world -> view
  // The camera as `softao render` flags that reproduce it.
  std::string to_flags() const;
  // Fails for a degenerate view (eye == target, up parallel to the view), fov or clip planes.
  Status validate() const;
};

// Camera settings as given by the user; each absent one is filled by the framing rule.
struct CameraRequest {
  std::optional<glm::dvec3> eye, target, up;
  std::optional<double> fov_y_deg, znear, zfar;
  std::optional<std::string> scene_camera;  // glTF camera node name or index
};

// Applies CONTRACT.md's framing rule to the absent settings of `request`.
Status resolve_camera(const Scene& scene, const Bounds& bounds, const CameraRequest& request,
                      int width, int height, Camera& out);

}  // namespace softao
