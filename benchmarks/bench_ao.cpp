// AO and blur on the sponza G-buffer (CameraMain view) or the builtin default scene.
// HBAO arguments: directions, steps, image height (16:9), threads, simd (0 scalar, 1 avx2,
// 2 avx512).
#include "bench_common.hpp"

namespace {

struct Frame {
  softao::GBuffer gbuffer;
  softao::Projection projection;
};

const Frame& frame(int h) {
  static std::map<int, Frame> frames;
  auto it = frames.find(h);
  if (it != frames.end()) return it->second;
  const bool sponza = bench::have_sponza();
  const softao::Scene& s = bench::scene(sponza ? SOFTAO_BENCH_SCENE : "builtin:default");
  const int w = h * 16 / 9;
  const softao::Camera cam = bench::camera_for(s, w, h, sponza);
  softao::Rasterizer rasterizer(
      bench::context(2, softao::cpu_has_avx2() ? bench::kAvx2 : bench::kScalar));
  Frame f;
  softao::RasterStats stats;
  softao::GBufferChannels channels;
  channels.normals = true;
  if (!rasterizer.render(s, cam, w, h, channels, f.gbuffer, stats)) std::abort();
  f.projection = softao::make_projection(cam, w, h);
  return frames.emplace(h, std::move(f)).first->second;
}

float radius() {
  return bench::have_sponza() ? 0.5f : 0.1f;
}

}  // namespace

static void BM_Hbao(benchmark::State& state) {
  const int simd = static_cast<int>(state.range(4));
  if (!bench::simd_ok(state, simd)) return;
  const Frame& f = frame(static_cast<int>(state.range(2)));
  softao::HbaoSettings settings;
  settings.directions = static_cast<int>(state.range(0));
  settings.steps = static_cast<int>(state.range(1));
  settings.radius = radius();
  softao::Context& ctx = bench::context(static_cast<int>(state.range(3)), simd);
  std::vector<float> ao;
  if (!softao::compute_hbao(ctx, f.gbuffer, f.projection, settings, ao)) {
    state.SkipWithError("warm-up failed");
  }
  for (auto _ : state) {
    if (!softao::compute_hbao(ctx, f.gbuffer, f.projection, settings, ao)) {
      state.SkipWithError("hbao failed");
    }
  }
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(f.gbuffer.pixel_count()) * settings.directions * settings.steps,
      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Hbao)
    ->ArgNames({"dirs", "steps", "height", "threads", "simd"})
    ->Args({4, 4, 1080, 2, 1})
    ->Args({8, 6, 1080, 2, 1})
    ->Args({16, 8, 1080, 2, 1})
    ->Args({8, 6, 720, 2, 1})
    ->Args({8, 6, 2160, 2, 1})
    ->Args({8, 6, 1080, 1, 1})
    ->Args({8, 6, 1080, 1, 0})
    ->Args({8, 6, 1080, 2, 0})
    ->Args({4, 4, 1080, 2, 2})
    ->Args({8, 6, 1080, 2, 2})
    ->Args({16, 8, 1080, 2, 2})
    ->Args({8, 6, 1080, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

static void BM_Ssao(benchmark::State& state) {
  const int simd = static_cast<int>(state.range(1));
  if (!bench::simd_ok(state, simd)) return;
  const Frame& f = frame(1080);
  softao::SsaoSettings settings;
  settings.samples = static_cast<int>(state.range(0));
  settings.radius = radius();
  softao::Context& ctx = bench::context(2, simd);
  std::vector<float> ao;
  if (!softao::compute_ssao(ctx, f.gbuffer, f.projection, settings, ao)) {
    state.SkipWithError("warm-up failed");
  }
  for (auto _ : state) {
    if (!softao::compute_ssao(ctx, f.gbuffer, f.projection, settings, ao)) {
      state.SkipWithError("ssao failed");
    }
  }
}
BENCHMARK(BM_Ssao)
    ->ArgNames({"samples", "simd"})
    ->ArgsProduct({{16, 32}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

static void BM_Blur(benchmark::State& state) {
  const int simd = static_cast<int>(state.range(1));
  if (!bench::simd_ok(state, simd)) return;
  const Frame& f = frame(1080);
  softao::BlurSettings settings;
  settings.mode = state.range(0) != 0 ? softao::BlurMode::kBilateral : softao::BlurMode::kGaussian;
  softao::Context& ctx = bench::context(static_cast<int>(state.range(2)), simd);
  std::vector<float> ao(f.gbuffer.pixel_count(), 0.5f), scratch;
  if (!softao::blur_ao(ctx, f.gbuffer, settings, ao, scratch)) {
    state.SkipWithError("warm-up failed");
  }
  for (auto _ : state) {
    if (!softao::blur_ao(ctx, f.gbuffer, settings, ao, scratch)) state.SkipWithError("blur failed");
  }
}
BENCHMARK(BM_Blur)
    ->ArgNames({"bilateral", "simd", "threads"})
    ->ArgsProduct({{0, 1}, {0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
