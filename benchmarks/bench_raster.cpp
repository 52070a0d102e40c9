// Raster stage (transform + bin + tiles + resolve of depth and normals) on builtin:city:N.
// Arguments: N (city side: 29 ≈ 10k, 91 ≈ 100k, 204 ≈ 500k, 408 ≈ 2M triangles), image height
// (720, 1080, 2160 at 16:9), threads, simd (0 scalar, 1 avx2).
#include "bench_common.hpp"

static void BM_Raster(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int h = static_cast<int>(state.range(1));
  const int w = h * 16 / 9;
  const int threads = static_cast<int>(state.range(2));
  const bool avx2 = state.range(3) != 0;
  if (avx2 && !softao::cpu_has_avx2()) {
    state.SkipWithError("no AVX2");
    return;
  }
  const softao::Scene& s = bench::scene("builtin:city:" + std::to_string(n));
  softao::Context& ctx = bench::context(threads, avx2);
  softao::Rasterizer rasterizer(ctx);
  const softao::Camera cam = bench::camera_for(s, w, h, false);
  softao::GBuffer g;
  softao::RasterStats stats;
  softao::GBufferChannels channels;
  channels.normals = true;
  // One untimed frame first: buffers are allocated once and reused, as in a frame loop.
  if (!rasterizer.render(s, cam, w, h, channels, g, stats)) state.SkipWithError("render failed");
  for (auto _ : state) {
    if (!rasterizer.render(s, cam, w, h, channels, g, stats)) state.SkipWithError("render failed");
    benchmark::DoNotOptimize(g.depth.data());
  }
  state.counters["triangles"] = static_cast<double>(stats.triangles_in);
  state.counters["tris_per_s"] = benchmark::Counter(static_cast<double>(stats.triangles_in),
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Raster)
    ->ArgNames({"city", "height", "threads", "avx2"})
    ->ArgsProduct({{29, 91, 204, 408}, {720, 1080, 2160}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The sponza G-buffer at 1920x1080 (the llvmpipe comparison view), when ../shared is present.
static void BM_RasterSponza(benchmark::State& state) {
  if (!bench::have_sponza()) {
    state.SkipWithError("sponza.glb not found");
    return;
  }
  const softao::Scene& s = bench::scene(SOFTAO_BENCH_SCENE);
  softao::Context& ctx = bench::context(static_cast<int>(state.range(0)), state.range(1) != 0);
  softao::Rasterizer rasterizer(ctx);
  const softao::Camera cam = bench::camera_for(s, 1920, 1080, true);
  softao::GBuffer g;
  softao::RasterStats stats;
  softao::GBufferChannels channels;
  channels.normals = true;
  if (!rasterizer.render(s, cam, 1920, 1080, channels, g, stats)) {
    state.SkipWithError("render failed");
  }
  for (auto _ : state) {
    if (!rasterizer.render(s, cam, 1920, 1080, channels, g, stats)) {
      state.SkipWithError("render failed");
    }
  }
  state.counters["triangles_rasterized"] = static_cast<double>(stats.triangles_rasterized);
}
BENCHMARK(BM_RasterSponza)
    ->ArgNames({"threads", "avx2"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
