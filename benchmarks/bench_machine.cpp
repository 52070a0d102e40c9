// The machine's floor, for judging how far each kernel is from it: peak FMA rate (8 and 16
// lanes), random-gather rate (the HBAO march's limit) and streaming memory bandwidth, on one
// thread and on all of them (via the softao pool).
#include <immintrin.h>

#include <chrono>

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

// Lane 0 (GCC 12's _mm512_reduce_add_ps trips -Wuninitialized, bug 105593).
__attribute__((target("avx512f"))) float first_lane(__m512 v) {
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, v);
  return lanes[0];
}

// The same with 16-lane AVX-512 FMAs.
__attribute__((target("avx512f,fma"))) float fma_burst_512(std::size_t iterations, float seed) {
  __m512 acc[8];
  for (int k = 0; k < 8; ++k) acc[k] = _mm512_set1_ps(seed + static_cast<float>(k));
  const __m512 a = _mm512_set1_ps(0.999999f), b = _mm512_set1_ps(1e-7f);
  for (std::size_t i = 0; i < iterations; ++i) {
    for (int k = 0; k < 8; ++k) acc[k] = _mm512_fmadd_ps(acc[k], a, b);
  }
  __m512 sum = acc[0];
  for (int k = 1; k < 8; ++k) sum = _mm512_add_ps(sum, acc[k]);
  return first_lane(sum);
}

// Gathers of random indices into a 2 MiB table (an HBAO depth window is about this size and
// stays in L2/L3): four independent gathers per iteration, 8 or 16 lanes.
__attribute__((target("avx2,fma"))) float gather_burst_256(const float* table,
                                                           const std::int32_t* index,
                                                           std::size_t count) {
  __m256 acc = _mm256_setzero_ps();
  for (std::size_t i = 0; i + 32 <= count; i += 32) {
    for (int k = 0; k < 4; ++k) {
      const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(index + i + 8 * k));
      acc = _mm256_add_ps(acc, _mm256_i32gather_ps(table, idx, 4));
    }
  }
  return _mm256_cvtss_f32(acc);
}

__attribute__((target("avx512f"))) float gather_burst_512(const float* table,
                                                          const std::int32_t* index,
                                                          std::size_t count) {
  __m512 acc = _mm512_setzero_ps();
  for (std::size_t i = 0; i + 64 <= count; i += 64) {
    for (int k = 0; k < 4; ++k) {
      const __m512i idx = _mm512_loadu_si512(index + i + 16 * k);
      acc =
          _mm512_add_ps(acc, _mm512_mask_i32gather_ps(_mm512_setzero_ps(), 0xFFFF, idx, table, 4));
    }
  }
  return first_lane(acc);
}

}  // namespace

static void BM_FmaPeak512(benchmark::State& state) {
  if (!softao::cpu_has_avx512()) {
    state.SkipWithError("no AVX-512");
    return;
  }
  const int threads = static_cast<int>(state.range(0));
  softao::Context& ctx = bench::context(threads, bench::kAvx512);
  constexpr std::size_t kIterations = 1 << 22;
  std::vector<float> sink(static_cast<std::size_t>(threads));
  for (auto _ : state) {
    ctx.pool().parallel_for(static_cast<std::size_t>(threads), [&](std::size_t i, int) {
      sink[i] = fma_burst_512(kIterations, static_cast<float>(i));
    });
    benchmark::DoNotOptimize(sink.data());
  }
  // 8 chains × 16 lanes × 2 flops per iteration per thread.
  state.counters["GFLOPs"] =
      benchmark::Counter(static_cast<double>(kIterations) * 8 * 16 * 2 * threads / 1e9,
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FmaPeak512)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arguments: threads, lanes (8 = AVX2, 16 = AVX-512). Reports gathered elements per second.
static void BM_GatherRate(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const bool wide = state.range(1) == 16;
  if (!bench::simd_ok(state, wide ? bench::kAvx512 : bench::kAvx2)) return;
  softao::Context& ctx = bench::context(threads, wide ? bench::kAvx512 : bench::kAvx2);
  constexpr std::size_t kTable = (2u << 20) / sizeof(float), kCount = 1u << 20;
  std::vector<float> table(kTable, 1.0f);
  std::vector<std::int32_t> index(kCount);
  std::uint32_t state_bits = 12345u;
  for (std::int32_t& i : index) {
    state_bits = state_bits * 1664525u + 1013904223u;
    i = static_cast<std::int32_t>((state_bits >> 8) % kTable);
  }
  std::vector<float> sink(static_cast<std::size_t>(threads));
  for (auto _ : state) {
    ctx.pool().parallel_for(static_cast<std::size_t>(threads), [&](std::size_t i, int) {
      sink[i] = wide ? gather_burst_512(table.data(), index.data(), kCount)
                     : gather_burst_256(table.data(), index.data(), kCount);
    });
    benchmark::DoNotOptimize(sink.data());
  }
  state.counters["Gelem_per_s"] = benchmark::Counter(static_cast<double>(kCount) * threads / 1e9,
                                                     benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GatherRate)
    ->ArgNames({"threads", "lanes"})
    ->ArgsProduct({{1, 2}, {8, 16}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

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

// One parallel_for of 4 tasks of ~20 us each, after a 5 us serial gap: the shape of a frame's
// stages. Its time above 45 us (two threads) is the pool's dispatch cost: waking a worker that
// sleeps, and waking the caller when the worker finishes last.
static void BM_PoolDispatch(benchmark::State& state) {
  softao::Context& ctx = bench::context(static_cast<int>(state.range(0)), softao::cpu_has_avx2());
  const auto busy = [](std::chrono::microseconds duration) {
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < duration) {
    }
  };
  for (auto _ : state) {
    busy(std::chrono::microseconds(5));
    ctx.pool().parallel_for(4, [&](std::size_t, int) { busy(std::chrono::microseconds(20)); });
  }
}
BENCHMARK(BM_PoolDispatch)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
