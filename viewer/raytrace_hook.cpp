// softao CLI — links the Embree AO when the build has it (CMake: SOFTAO_WITH_EMBREE and the
// softao::raytrace target, which defines SOFTAO_HAVE_EMBREE).
#include "raytrace_hook.hpp"

#ifdef SOFTAO_HAVE_EMBREE
#include "softao/raytrace.hpp"
#include "softao/vertex_ao.hpp"
#endif

namespace softao::cli {

bool raytrace_available() {
#ifdef SOFTAO_HAVE_EMBREE
  return true;
#else
  return false;
#endif
}

const char* raytrace_unavailable_reason() {
  return "--ao raytrace: this build has no Embree (install libembree-dev and rebuild)";
}

Status make_raytracer([[maybe_unused]] Context& context, std::unique_ptr<RayTracedAo>& out) {
#ifdef SOFTAO_HAVE_EMBREE
  out = make_embree_ao(context);
  if (!out) return Status::error("--ao raytrace: could not create the Embree device");
  return {};
#else
  out.reset();
  return Status::error(raytrace_unavailable_reason());
#endif
}

const char* baked_unavailable_reason() {
  return "--ao baked needs Embree in this build (install libembree-dev and rebuild)";
}

Status make_baked_ao([[maybe_unused]] Context& context, std::unique_ptr<RayTracedAo>& out) {
#ifdef SOFTAO_HAVE_EMBREE
  out = make_embree_baked_ao(context);
  if (!out) return Status::error("--ao baked: could not create the Embree device");
  return {};
#else
  out.reset();
  return Status::error(baked_unavailable_reason());
#endif
}

}  // namespace softao::cli
