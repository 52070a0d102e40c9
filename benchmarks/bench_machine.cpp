// The machine's floor, for judging how far each kernel is from it: peak 8-lane FMA rate and
// streaming memory bandwidth, on one thread and on all of them (via the softao pool).
#include <immintrin.h>

#include "bench_common.hpp"

namespace {

// 8 independent FMA chains (enough to cover the FMA latency), 8 lanes each.
__attribute__((target("avx2,fma"))) float fma_burst(std::size_t iterations, float seed) {
  __m256 acc[8];
  for (int k = 0; k < 8; ++k) acc[k] = _mm256_set1_ps(seed + static_cast<float>(k));
  const __m256 a = _mm256_set1_ps(0.999999f), b = _mm256_set1_ps(1e-7f);
  for (std::size_t i = 0; i < iterations; ++i) {
    for (int k = 0; k < 8; ++k) acc[k] = _mm256_fmadd_ps(acc[k], a, b);
  }
  __m256 sum = acc[0];
  for (int k = 1; k < 8; ++k) sum = _mm256_add_ps(sum, acc[k]);
  return _mm256_cvtss_f32(sum);
}

}  // namespace

static void BM_FmaPeak(benchmark::State& state) {
  if (!softao::cpu_has_avx2()) {
    state.SkipWithError("no AVX2");
    return;
  }
  const int threads = static_cast<int>(state.range(0));
  softao::Context& ctx = bench::context(threads, true);
  constexpr std::size_t kIterations = 1 << 22;
  std::vector<float> sink(static_cast<std::size_t>(threads));
  for (auto _ : state) {
    ctx.pool().parallel_for(static_cast<std::size_t>(threads), [&](std::size_t i, int) {
      sink[i] = fma_burst(kIterations, static_cast<float>(i));
    });
    benchmark::DoNotOptimize(sink.data());
  }
  // 8 chains × 8 lanes × 2 flops per iteration per thread.
  state.counters["GFLOPs"] =
      benchmark::Counter(static_cast<double>(kIterations) * 8 * 8 * 2 * threads / 1e9,
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FmaPeak)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Read + write of a 256 MiB buffer (far beyond the caches), split over the pool.
static void BM_MemoryBandwidth(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  softao::Context& ctx = bench::context(threads, softao::cpu_has_avx2());
  const std::size_t n = (256u << 20) / sizeof(float);
  std::vector<float> src(n, 1.0f), dst(n, 0.0f);
  const std::size_t pieces = 64;
  for (auto _ : state) {
    ctx.pool().parallel_for(pieces, [&](std::size_t p, int) {
      const std::size_t begin = p * n / pieces, end = (p + 1) * n / pieces;
      for (std::size_t i = begin; i < end; ++i) dst[i] = src[i] * 1.5f;
    });
    benchmark::DoNotOptimize(dst.data());
  }
  state.counters["GBps"] = benchmark::Counter(2.0 * n * sizeof(float) / 1e9,
                                              benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MemoryBandwidth)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
