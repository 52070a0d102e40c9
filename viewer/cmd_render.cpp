// softao render [SCENE] [options] — one view, N timed frames, the requested files and stats.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "raytrace_hook.hpp"
#include "render_setup.hpp"
#include "stats_json.hpp"

namespace softao::cli {
namespace {

void print_render_help() {
  std::cout << "usage: softao render [SCENE] [options]\n\n"
               "SCENE is a glTF 2.0 file (.gltf or .glb) or builtin:NAME (see --list-builtins);\n"
               "without one the builtin default scene is rendered. Options come in any order,\n"
               "as --flag value or --flag=value; a repeated flag: the last one wins.\n\n"
               "options:\n"
            << render_flags_help()
            << "\nexit status: 0 success, 2 bad usage or input, 1 internal failure.\n";
}

void print_builtins() {
  for (const auto& [name, description] : builtin_scene_list()) {
    std::string label = "builtin:" + name;
    if (label.size() < 20) label.resize(20, ' ');
    std::cout << label << " " << description << "\n";
  }
}

double elapsed_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// Renders one frame; frame_ms is the wall time of the whole library call (transform to
// finished buffers), which the stages add up to.
Status render_frame(Renderer& renderer, const Scene& scene, const FrameSettings& settings,
                    FrameResult& result, FrameTimings& timings) {
  const auto start = std::chrono::steady_clock::now();
  Status status = renderer.render(scene, settings, result, timings);
  const double wall = elapsed_ms(start);
  timings.frame_ms = std::max(timings.frame_ms, wall);
  return status;
}

void print_summary(const RunStats& stats) {
  std::vector<double> totals;
  for (const FrameTimings& frame : stats.frames) totals.push_back(frame.frame_ms);
  std::printf("%s: %dx%d %s, %llu triangles, %d threads %s, frame %.3f ms (median of %zu)\n",
              stats.scene.c_str(), stats.width, stats.height,
              std::string(to_string(stats.ao)).c_str(),
              static_cast<unsigned long long>(stats.counts.triangles_in), stats.threads,
              std::string(to_string(stats.simd)).c_str(), median(totals), totals.size());
}

}  // namespace

int run_render(const Args& args) {
  RenderOptions options;
  if (auto error = parse_render_options(args, options)) {
    return report_error(kExitUsage, error->message);
  }
  if (options.help) {
    print_render_help();
    return kExitOk;
  }
  if (options.list_builtins) {
    print_builtins();
    return kExitOk;
  }
  if (options.ao == AoMode::kRaytrace && !raytrace_available()) {
    return report_error(kExitUsage, raytrace_unavailable_reason());
  }
  if (options.ao == AoMode::kBaked && !raytrace_available()) {
    return report_error(kExitUsage, baked_unavailable_reason());
  }

  std::unique_ptr<Context> context;
  if (Status s = make_context(options, context); !s) return report_error(kExitUsage, s.message());
  LoadedScene loaded;
  if (Status s = load_scene(options.scene, loaded); !s) {
    return report_error(kExitUsage, s.message());
  }
  FrameSettings settings;
  if (Status s = make_frame_settings(options, loaded, settings); !s) {
    return report_error(kExitUsage, s.message());
  }

  Renderer renderer(*context);
  std::unique_ptr<RayTracedAo> raytracer;
  RunStats stats;
  if (options.ao == AoMode::kRaytrace) {
    if (Status s = make_raytracer(*context, raytracer); !s) {
      return report_error(kExitFailure, s.message());
    }
    const auto start = std::chrono::steady_clock::now();
    if (Status s = raytracer->prepare(loaded.scene); !s) {
      return report_error(kExitFailure, "--ao raytrace: " + s.message());
    }
    stats.prepare_ms = elapsed_ms(start);
    renderer.set_ray_traced_ao(raytracer.get());
  } else if (options.ao == AoMode::kBaked) {  // per-vertex AO from the scene (softao bake)
    if (Status s = make_baked_ao(*context, raytracer); !s) {
      return report_error(kExitFailure, s.message());
    }
    const auto start = std::chrono::steady_clock::now();
    if (Status s = raytracer->prepare(loaded.scene); !s) {
      return report_error(kExitUsage, s.message());
    }
    stats.prepare_ms = elapsed_ms(start);
    renderer.set_ray_traced_ao(raytracer.get());
  }

  FrameResult result;
  FrameTimings timings;
  if (options.repeat > 1) {  // untimed warm-up: caches, page faults, buffer allocation
    if (Status s = render_frame(renderer, loaded.scene, settings, result, timings); !s) {
      return report_error(kExitFailure, s.message());
    }
  }
  for (int frame = 0; frame < options.repeat; ++frame) {
    timings = FrameTimings{};
    if (Status s = render_frame(renderer, loaded.scene, settings, result, timings); !s) {
      return report_error(kExitFailure, s.message());
    }
    stats.frames.push_back(timings);
  }

  stats.scene = loaded.label;
  stats.load_ms = loaded.load_ms;
  stats.width = settings.width;
  stats.height = settings.height;
  stats.threads = context->threads();
  stats.simd = context->simd();
  stats.counts = timings.raster;
  stats.camera_flags = settings.camera.to_flags();
  stats.ao = settings.ao.mode;
  stats.radius = settings.ao.radius;
  stats.samples = options.effective_samples();
  stats.blur = settings.blur.mode;

  const std::string json =
      options.stats_json.empty() ? std::string() : stats_to_json(stats, options);
  if (Status s = write_outputs(options, result, json); !s) {
    return report_error(kExitFailure, s.message());
  }
  if (options.verbose) print_summary(stats);
  return kExitOk;
}

}  // namespace softao::cli
