// softao — `--ao baked`: per-vertex AO (Mesh::vertex_ao) shown per pixel. See vertex_ao.hpp.
//
// The rasterizer's G-buffer has no triangle ids, so each covered pixel's primary ray is traced
// with Embree: the hit names the triangle and its barycentrics (u, v), and k_A is the vertex AO
// interpolated there. Barycentrics of the exact hit on the triangle are perspective-correct by
// construction. The ray starts just before the rasterized depth, so it finds the surface the
// rasterizer kept (a back face culled by the rasterizer is never picked up in front of it).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "embree_world_internal.hpp"
#include "softao/vertex_ao.hpp"

namespace softao {
namespace {

using namespace vertex_ao_detail;

// How far before the rasterized hit distance the ray starts (relative): far above the depth
// buffer's rounding (~1e-7), far below any real gap between surfaces.
constexpr double kDepthWindow = 1e-4;

class BakedAo final : public RayTracedAo {
 public:
  explicit BakedAo(Context& context) : context_(context) {}

  Status prepare(const Scene& scene) override;
  Status compute(const Scene& scene, const Camera& camera, const GBuffer& gbuffer,
                 const Projection& projection, float radius, int samples,
                 std::vector<float>& ao) override;

 private:
  float interpolate(std::uint32_t prim, float u, float v) const {
    const float* corner = &triangle_ao_[3 * static_cast<std::size_t>(prim)];
    const float value = (1.0f - u - v) * corner[0] + u * corner[1] + v * corner[2];
    return std::clamp(value, 0.0f, 1.0f);
  }
  // The hit along `direction` from `eye` beyond `near_t`; false on a miss.
  bool trace(const glm::dvec3& eye, const glm::dvec3& direction, double near_t, float& value) const;

  Context& context_;
  EmbreeWorld world_;
  const Scene* prepared_ = nullptr;
  std::vector<float> triangle_ao_;  // 3 per flattened triangle, in its corner order
};

Status check_vertex_ao(const Scene& scene) {
  bool any = false;
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.vertex_ao.empty()) continue;
    if (mesh.vertex_ao.size() != mesh.positions.size()) {
      return Status::error("--ao baked: mesh '" + mesh.name + "' has " +
                           std::to_string(mesh.vertex_ao.size()) + " AO values for " +
                           std::to_string(mesh.positions.size()) + " vertices");
    }
    for (float value : mesh.vertex_ao) {
      if (!std::isfinite(value)) {
        return Status::error("--ao baked: mesh '" + mesh.name + "' has a non-finite AO value");
      }
    }
    any = true;
  }
  if (!any) {
    return Status::error(
        "--ao baked: the scene has no per-vertex AO (a _AO or COLOR_0 attribute); make one with "
        "'softao bake SCENE --out baked.glb'");
  }
  return {};
}

Status BakedAo::prepare(const Scene& scene) {
  prepared_ = nullptr;
  if (Status status = check_vertex_ao(scene); !status) return status;
  if (Status status = world_.build(context_, scene, "--ao baked"); !status) return status;
  triangle_ao_.resize(3 * world_.triangle_count());
  for (std::size_t prim = 0; prim < world_.triangle_count(); ++prim) {
    const auto p = static_cast<std::uint32_t>(prim);
    const Mesh& mesh = scene.meshes[scene.instances[world_.triangle_instance(p)].mesh];
    const std::size_t triangle = world_.triangle_in_mesh(p);
    for (std::size_t c = 0; c < 3; ++c) {
      triangle_ao_[3 * prim + c] =
          mesh.vertex_ao.empty() ? 1.0f : mesh.vertex_ao[mesh.indices[3 * triangle + c]];
    }
  }
  prepared_ = &scene;
  return {};
}

bool BakedAo::trace(const glm::dvec3& eye, const glm::dvec3& direction, double near_t,
                    float& value) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query = vertex_ao_detail::primary_ray(eye, direction, near_t);
  rtcIntersect1(world_.scene(), &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  value = interpolate(query.hit.primID, query.hit.u, query.hit.v);
  return true;
}

Status BakedAo::compute(const Scene& scene, const Camera& camera, const GBuffer& gbuffer,
                        const Projection& projection, float /*radius*/, int /*samples*/,
                        std::vector<float>& ao) {
  if (Status st = vertex_ao_detail::check_prepared(
          "--ao baked", prepared_ != nullptr && world_.scene() != nullptr, prepared_ == &scene);
      !st) {
    return st;
  }
  if (Status st = vertex_ao_detail::check_frame("--ao baked", gbuffer, projection); !st) return st;
  ao.assign(gbuffer.pixel_count(), 1.0f);
  const vertex_ao_detail::PixelRays rays(camera, projection, world_.origin());
  const int width = gbuffer.width;
  context_.pool().parallel_for(static_cast<std::size_t>(gbuffer.height), [&](std::size_t row, int) {
    const int y = static_cast<int>(row);
    for (int x = 0; x < width; ++x) {
      const std::size_t pixel = row * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      const double depth = static_cast<double>(gbuffer.depth[pixel]);
      if (!(depth > 0.0)) continue;  // background stays 1
      double per_depth = 0.0;        // ray length per unit view depth
      const glm::dvec3 direction = rays.direction(x, y, per_depth);
      const double raster_t = depth * per_depth;
      float value = 1.0f;
      // Where the two disagree (a silhouette pixel), fall back to the first hit from the near
      // plane; a pixel the ray misses entirely keeps 1.
      if (!trace(rays.eye, direction, raster_t * (1.0 - kDepthWindow), value)) {
        if (!trace(rays.eye, direction, rays.znear * per_depth, value)) value = 1.0f;
      }
      ao[pixel] = value;
    }
  });
  return {};
}

}  // namespace

std::unique_ptr<RayTracedAo> make_embree_baked_ao(Context& context) {
  return std::make_unique<BakedAo>(context);
}

}  // namespace softao
