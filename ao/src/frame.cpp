// softao — the frame pipeline: raster -> AO -> blur -> shade, computing only what is needed.
#include "softao/frame.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace softao {

namespace {

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

bool needs_normals(AoMode mode) {
  return mode == AoMode::kHbao || mode == AoMode::kSsao;
}

// The screen-space passes; ray-traced and baked AO always run at full resolution.
bool reduces_resolution(AoMode mode) {
  return mode == AoMode::kHbao || mode == AoMode::kSsao || mode == AoMode::kUnsharp;
}

std::string number(double v) {
  return std::to_string(v);
}

}  // namespace

int ao_resolution_factor(AoResolution resolution) {
  switch (resolution) {
    case AoResolution::kFull:
      return 1;
    case AoResolution::kHalf:
      return 2;
    case AoResolution::kQuarter:
      return 4;
  }
  return 1;
}

Status validate(const FrameSettings& s) {
  if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide) {
    return Status::error("--size: " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                         " is not within 1x1 .. " + std::to_string(kMaxImageSide) + "x" +
                         std::to_string(kMaxImageSide));
  }
  if (Status c = s.camera.validate(); !c) return c;
  const AoSettings& ao = s.ao;
  if (!(ao.radius > 0.0f) || !std::isfinite(ao.radius)) {
    return Status::error("--radius: " + number(static_cast<double>(ao.radius)) +
                         " must be a positive finite distance");
  }
  if (ao.mode == AoMode::kHbao) {
    if (ao.hbao.directions < 1 || ao.hbao.directions > 64) {
      return Status::error("--directions: " + std::to_string(ao.hbao.directions) +
                           " is not in [1, 64]");
    }
    if (ao.hbao.steps < 1 || ao.hbao.steps > 64) {
      return Status::error("--steps: " + std::to_string(ao.hbao.steps) + " is not in [1, 64]");
    }
    if (!(ao.hbao.angle_bias >= 0.0f && ao.hbao.angle_bias < 1.5707963f)) {
      return Status::error("--angle-bias: " + number(static_cast<double>(ao.hbao.angle_bias)) +
                           " is not in [0, pi/2)");
    }
    if (!(ao.hbao.attenuation >= 0.0f) || !std::isfinite(ao.hbao.attenuation)) {
      return Status::error("--attenuation: " + number(static_cast<double>(ao.hbao.attenuation)) +
                           " must be finite and >= 0");
    }
    if (!(ao.hbao.contrast >= 0.0f) || !std::isfinite(ao.hbao.contrast)) {
      return Status::error("--contrast: " + number(static_cast<double>(ao.hbao.contrast)) +
                           " must be finite and >= 0");
    }
  }
  if (ao.mode == AoMode::kSsao && (ao.ssao.samples < 1 || ao.ssao.samples > 256)) {
    return Status::error("--samples: " + std::to_string(ao.ssao.samples) +
                         " is not in [1, 256] for ssao");
  }
  if (ao.mode == AoMode::kRaytrace && (ao.raytrace_samples < 1 || ao.raytrace_samples > 65536)) {
    return Status::error("--samples: " + std::to_string(ao.raytrace_samples) +
                         " is not in [1, 65536] for raytrace");
  }
  if (ao.resolution != AoResolution::kFull && ao.resolution != AoResolution::kHalf &&
      ao.resolution != AoResolution::kQuarter) {
    return Status::error("--ao-resolution: " + std::to_string(static_cast<int>(ao.resolution)) +
                         " is not full, half or quarter");
  }
  if (s.blur.radius < 0 || s.blur.radius > 64) {
    return Status::error("--blur-radius: " + std::to_string(s.blur.radius) + " is not in [0, 64]");
  }
  return {};
}

Renderer::Renderer(Context& context) : context_(context), rasterizer_(context) {}
Renderer::~Renderer() = default;

Status Renderer::render(const Scene& scene, const FrameSettings& settings, FrameResult& result,
                        FrameTimings& timings, ImageView<std::uint8_t> shaded_target) {
  if (Status s = validate(settings); !s) return s;
  const AoMode mode = settings.ao.mode;
  if (mode == AoMode::kRaytrace && raytracer_ == nullptr) {
    return Status::error("--ao raytrace: no ray tracer is available in this build");
  }
  if (mode == AoMode::kBaked && raytracer_ == nullptr) {
    return Status::error("--ao baked: no baked-AO pass was set (make_embree_baked_ao)");
  }
  timings = FrameTimings{};
  const auto frame_start = std::chrono::steady_clock::now();

  // Only the channels some consumer reads. A reduced-resolution pass takes its normals from the
  // reduced G-buffer, which the rasterizer resolves from its visibility buffer directly.
  const int factor = reduces_resolution(mode) ? ao_resolution_factor(settings.ao.resolution) : 1;
  GBufferChannels channels;
  channels.normals =
      (needs_normals(mode) && factor == 1) || settings.outputs.shaded || settings.outputs.normals;
  channels.materials = settings.outputs.shaded;
  // The pass and the blur see only the reduced G-buffer. The rasterizer makes it from its
  // visibility buffer, as downsample_gbuffer would from the full one (whichever channels that
  // holds), so the result does not depend on the other requested outputs.
  if (factor > 1) {
    channels.reduced_factor = factor;
    channels.reduced_normals = needs_normals(mode);
  }
  channels.visibility = false;  // nothing here reads it after the frame
  // A full-resolution screen-space pass gathers depth right after the raster.
  channels.depth_read_next = reduces_resolution(mode) && factor == 1;
  auto start = std::chrono::steady_clock::now();
  if (Status s = rasterizer_.render(scene, settings.camera, settings.width, settings.height,
                                    channels, result.gbuffer, timings.raster, &reduced_gbuffer_);
      !s) {
    return s;
  }
  result.projection = make_projection(settings.camera, settings.width, settings.height);
  timings.raster_ms = elapsed_ms(start);

  // AO runs for every mode but kNone (benchmarks time it without writing it); kNone costs nothing
  // unless the caller asked to see the all-ones term.
  bool have_ao = false;
  const GBuffer& ao_gbuffer = factor > 1 ? reduced_gbuffer_ : result.gbuffer;
  const Projection ao_projection =
      factor > 1 ? reduced_projection(result.projection, ao_gbuffer.width, ao_gbuffer.height)
                 : result.projection;
  std::vector<float>& ao_target = factor > 1 ? reduced_ao_ : result.ao;
  start = std::chrono::steady_clock::now();
  switch (mode) {
    case AoMode::kNone:
      if (settings.outputs.ao) {
        result.ao.assign(result.gbuffer.pixel_count(), 1.0f);
        have_ao = true;
      }
      break;
    case AoMode::kHbao: {
      HbaoSettings hbao = settings.ao.hbao;
      hbao.radius = settings.ao.radius;
      if (Status s = compute_hbao(context_, ao_gbuffer, ao_projection, hbao, ao_target); !s) {
        return s;
      }
      have_ao = true;
      break;
    }
    case AoMode::kSsao: {
      SsaoSettings ssao = settings.ao.ssao;
      ssao.radius = settings.ao.radius;
      if (Status s = compute_ssao(context_, ao_gbuffer, ao_projection, ssao, ao_target); !s) {
        return s;
      }
      have_ao = true;
      break;
    }
    case AoMode::kUnsharp: {
      UnsharpSettings unsharp = settings.ao.unsharp;
      unsharp.radius = settings.ao.radius;
      if (Status s = compute_unsharp(context_, ao_gbuffer, ao_projection, unsharp, ao_target); !s) {
        return s;
      }
      have_ao = true;
      break;
    }
    case AoMode::kRaytrace:
    case AoMode::kBaked:  // the hook interpolates Mesh::vertex_ao instead of casting AO rays
      if (Status s =
              raytracer_->compute(scene, settings.camera, result.gbuffer, result.projection,
                                  settings.ao.radius, settings.ao.raytrace_samples, result.ao);
          !s) {
        return s;
      }
      have_ao = true;
      break;
  }
  if (!have_ao) result.ao.clear();
  timings.ao_ms = (mode == AoMode::kNone) ? 0.0 : elapsed_ms(start);

  if (have_ao && mode != AoMode::kNone && settings.blur.mode != BlurMode::kNone) {
    start = std::chrono::steady_clock::now();
    BlurSettings blur = settings.blur;
    // The same footprint in full-resolution pixels, but never less than one tap when asked.
    blur.radius = (blur.radius + factor - 1) / factor;
    if (Status s = blur_ao(context_, ao_gbuffer, blur, ao_target, blur_scratch_); !s) return s;
    timings.blur_ms = elapsed_ms(start);
  }

  if (factor > 1) {
    start = std::chrono::steady_clock::now();
    const float tolerance = upsample_depth_tolerance(result.projection, factor);
    if (Status s = upsample_ao(context_, reduced_gbuffer_, reduced_ao_, result.gbuffer, result.ao,
                               tolerance);
        !s) {
      return s;
    }
    timings.ao_upsample_ms = elapsed_ms(start);
    timings.ao_ms += timings.ao_upsample_ms;
  }

  if (settings.outputs.shaded) {
    start = std::chrono::steady_clock::now();
    ImageView<std::uint8_t> target = shaded_target;
    if (target.data == nullptr) {
      result.rgb.resize(result.gbuffer.pixel_count() * 3);
      target = {result.rgb.data(), settings.width, settings.height,
                static_cast<std::size_t>(3 * settings.width)};
    }
    if (Status s = shade(context_, result.gbuffer, result.projection, scene,
                         have_ao ? result.ao.data() : nullptr, settings.shade, target);
        !s) {
      return s;
    }
    timings.shade_ms = elapsed_ms(start);
  }
  timings.frame_ms = elapsed_ms(frame_start);
  return {};
}

}  // namespace softao
