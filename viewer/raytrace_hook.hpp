// softao CLI — the optional Embree ray-traced AO (softao::raytrace), behind one switch.
#pragma once
#include <memory>

#include "softao/context.hpp"
#include "softao/frame.hpp"

namespace softao::cli {

// True when this build links the Embree reference (SOFTAO_HAVE_EMBREE).
bool raytrace_available();
// The one-line reason `--ao raytrace` cannot run in this build.
const char* raytrace_unavailable_reason();
// Creates the ray tracer; fails (naming the cause) when unavailable.
Status make_raytracer(Context& context, std::unique_ptr<RayTracedAo>& out);
// The `--ao baked` pass (interpolates Mesh::vertex_ao at each pixel's visible point; it finds
// that point with Embree); fails naming the cause when this build has no Embree.
Status make_baked_ao(Context& context, std::unique_ptr<RayTracedAo>& out);
const char* baked_unavailable_reason();

}  // namespace softao::cli
