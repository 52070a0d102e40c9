// softao CLI — scene loading, context creation and frame settings for the render flags.
#include "render_setup.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

namespace softao::cli {

Status load_scene(const std::string& spec, LoadedScene& out) {
  const auto start = std::chrono::steady_clock::now();
  constexpr std::string_view kBuiltin = "builtin:";
  Status status;
  if (spec.empty()) {
    out.label = std::string(kBuiltin) + kDefaultBuiltin;
    status = make_builtin_scene(kDefaultBuiltin, out.scene);
  } else if (spec.starts_with(kBuiltin)) {
    out.label = spec;
    status = make_builtin_scene(spec.substr(kBuiltin.size()), out.scene);
    if (!status) {
      status = Status::error("'" + spec + "': " + status.message() + " (see --list-builtins)");
    }
  } else {
    out.label = spec;
    std::error_code error;
    if (!std::filesystem::exists(spec, error)) {
      return Status::error("'" + spec + "': no such file");
    }
    if (std::filesystem::is_directory(spec, error)) {
      return Status::error("'" + spec + "': is a folder, not a glTF file");
    }
    status = load_gltf(spec, out.scene);
  }
  if (!status) return status;
  out.bounds = out.scene.world_bounds();
  out.load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return {};
}

Status make_context(const RenderOptions& options, std::unique_ptr<Context>& out) {
  ContextOptions context_options;
  context_options.threads = options.threads;  // 0 = hardware threads
  context_options.simd = options.simd;
  Status status = Context::create(context_options, out);
  if (!status && options.simd == SimdRequest::kAvx2 && !cpu_has_avx2()) {
    return Status::error("--simd: 'avx2' is not supported by this CPU (use auto or scalar)");
  }
  if (!status && options.simd == SimdRequest::kAvx512 && !cpu_has_avx512()) {
    return Status::error(
        "--simd: 'avx512' is not supported by this CPU (use auto, avx2 or scalar)");
  }
  return status;
}

float default_radius(const Bounds& bounds) {
  const double diagonal = bounds.empty ? 2.0 * std::sqrt(3.0) : 2.0 * bounds.half_diagonal();
  const double radius = 0.02 * diagonal;
  // A flat point-like scene still needs a positive radius.
  return radius > 0.0 && std::isfinite(radius) ? static_cast<float>(radius) : 0.02f;
}

Status make_frame_settings(const RenderOptions& options, const LoadedScene& loaded,
                           FrameSettings& out) {
  out.width = options.width;
  out.height = options.height;
  if (Status s = resolve_camera(loaded.scene, loaded.bounds, options.camera, options.width,
                                options.height, out.camera);
      !s) {
    return s;
  }

  AoSettings& ao = out.ao;
  ao.mode = options.ao;
  ao.radius = options.radius ? *options.radius : default_radius(loaded.bounds);
  ao.hbao.radius = ao.radius;
  ao.hbao.directions = options.directions;
  ao.hbao.steps = options.steps;
  ao.hbao.angle_bias = options.angle_bias;
  ao.hbao.attenuation = options.attenuation;
  ao.hbao.contrast = options.contrast;
  ao.ssao.radius = ao.radius;
  ao.ssao.samples = options.ao == AoMode::kSsao ? options.effective_samples() : kDefaultSsaoSamples;
  ao.ssao.bias = options.ssao_bias;
  ao.ssao.contrast = options.contrast;
  ao.unsharp.radius = ao.radius;
  ao.unsharp.strength = options.unsharp_strength;
  ao.raytrace_samples =
      options.ao == AoMode::kRaytrace ? options.effective_samples() : kDefaultRaytraceSamples;
  ao.resolution = options.ao_resolution;

  out.blur.mode = options.effective_blur();
  out.blur.radius = options.blur_radius;
  out.blur.sharpness = options.blur_sharpness;

  out.outputs.shaded = !options.out.empty();
  out.outputs.ao = !options.ao_out.empty();
  out.outputs.normals = !options.normal_out.empty();
  return validate(out);
}

}  // namespace softao::cli
