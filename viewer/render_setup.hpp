// softao CLI — from parsed render options to a context, a loaded scene and FrameSettings.
// Shared by `render` and the subcommands that render (sweep, view). Every failure here is bad
// input (exit 2): a missing or malformed scene, an unknown camera, an unsupported --simd.
#pragma once
#include <memory>
#include <string>

#include "options.hpp"
#include "softao/context.hpp"
#include "softao/frame.hpp"
#include "softao/scene.hpp"

namespace softao::cli {

inline constexpr const char* kDefaultBuiltin = "default";

struct LoadedScene {
  Scene scene;
  Bounds bounds;      // world bounds of the drawn triangles
  std::string label;  // the SCENE as given, or builtin:default
  double load_ms = 0.0;
};

// Loads a .gltf/.glb path or builtin:NAME ("" = builtin:default).
Status load_scene(const std::string& spec, LoadedScene& out);

// The thread pool and SIMD path of --threads / --simd.
Status make_context(const RenderOptions& options, std::unique_ptr<Context>& out);

// 0.02 × the bounds diagonal ([-1,1]^3 for an empty scene).
float default_radius(const Bounds& bounds);

// Resolves the camera (framing rule, --camera) and fills every frame setting from the options.
// Outputs follow the requested files: shaded for -o, ao for --ao-out, normals for --normal-out.
Status make_frame_settings(const RenderOptions& options, const LoadedScene& loaded,
                           FrameSettings& out);

}  // namespace softao::cli
