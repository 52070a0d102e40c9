// Shared set-up for the benchmarks: contexts per (threads, simd), scenes loaded once.
#pragma once
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "softao/frame.hpp"

namespace bench {

// SIMD levels as benchmark arguments: 0 scalar, 1 AVX2, 2 AVX-512 (a bool true means AVX2).
inline constexpr int kScalar = 0, kAvx2 = 1, kAvx512 = 2;

inline softao::Context& context(int threads, int simd) {
  static std::map<std::pair<int, int>, std::unique_ptr<softao::Context>> contexts;
  auto& slot = contexts[{threads, simd}];
  if (!slot) {
    softao::ContextOptions options;
    options.threads = threads;
    options.simd = simd == kAvx512 ? softao::SimdRequest::kAvx512
                   : simd == kAvx2 ? softao::SimdRequest::kAvx2
                                   : softao::SimdRequest::kScalar;
    if (!softao::Context::create(options, slot)) std::abort();
  }
  return *slot;
}

// False (and the benchmark marked skipped) when this CPU lacks the requested SIMD level.
inline bool simd_ok(benchmark::State& state, int simd) {
  if ((simd == kAvx2 && !softao::cpu_has_avx2()) ||
      (simd == kAvx512 && !softao::cpu_has_avx512())) {
    state.SkipWithError(simd == kAvx2 ? "no AVX2" : "no AVX-512");
    return false;
  }
  return true;
}

inline const softao::Scene& scene(const std::string& name) {
  static std::map<std::string, softao::Scene> scenes;
  auto it = scenes.find(name);
  if (it != scenes.end()) return it->second;
  softao::Scene s;
  const bool builtin = name.rfind("builtin:", 0) == 0;
  const softao::Status status =
      builtin ? softao::make_builtin_scene(name.substr(8), s) : softao::load_gltf(name, s);
  if (!status) {
    std::fprintf(stderr, "bench: %s\n", status.message().c_str());
    std::abort();
  }
  return scenes.emplace(name, std::move(s)).first->second;
}

// The AO benchmark scene: ../shared sponza with its CameraMain view, else the builtin default.
inline bool have_sponza() {
  return std::filesystem::exists(SOFTAO_BENCH_SCENE);
}

inline softao::Camera camera_for(const softao::Scene& s, int w, int h, bool sponza_view) {
  softao::Camera c;
  if (sponza_view) {
    c.eye = {15.4646, 4.3879, 0.4524};
    c.target = {5.6934, 6.3645, -0.3338};
    c.fov_y_deg = 45;
    c.znear = 0.01;
    c.zfar = 50;
    return c;
  }
  if (!softao::resolve_camera(s, s.world_bounds(), {}, w, h, c)) std::abort();
  return c;
}

}  // namespace bench
