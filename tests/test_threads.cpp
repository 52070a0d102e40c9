// Thread pool and context: every index runs exactly once, the caller's FP mode is restored.
#include <xmmintrin.h>
#include <catch2/catch.hpp>

#include <atomic>
#include <vector>

#include "softao/context.hpp"
#include "test_util.hpp"

using namespace softao;

TEST_CASE("parallel_for runs every index exactly once, for any pool size", "[threads]") {
  for (int threads : {1, 2, 7}) {
    auto context = test::make_context(threads);
    REQUIRE(context->threads() == threads);
    for (std::size_t count : {std::size_t(0), std::size_t(1), std::size_t(5), std::size_t(1000)}) {
      std::vector<std::atomic<int>> hits(count);
      std::atomic<int> bad_worker{0};
      context->pool().parallel_for(count, [&](std::size_t i, int worker) {
        hits[i].fetch_add(1);
        if (worker < 0 || worker >= threads) bad_worker.fetch_add(1);
      });
      for (std::size_t i = 0; i < count; ++i) REQUIRE(hits[i].load() == 1);
      REQUIRE(bad_worker.load() == 0);
    }
  }
}

TEST_CASE("the pool is reused across many calls", "[threads]") {
  auto context = test::make_context(3);
  std::atomic<long> sum{0};
  for (int round = 0; round < 200; ++round) {
    context->pool().parallel_for(64,
                                 [&](std::size_t i, int) { sum.fetch_add(static_cast<long>(i)); });
  }
  REQUIRE(sum.load() == 200L * (63 * 64 / 2));
}

TEST_CASE("workers and the caller run with FTZ/DAZ; the caller's mode is restored", "[threads]") {
  auto context = test::make_context(2);
  const unsigned before = _mm_getcsr();
  REQUIRE((before & 0x8040u) == 0u);  // the test process starts without FTZ/DAZ
  std::atomic<int> without_ftz{0};
  context->pool().parallel_for(32, [&](std::size_t, int) {
    if ((_mm_getcsr() & 0x8040u) != 0x8040u) without_ftz.fetch_add(1);
  });
  REQUIRE(without_ftz.load() == 0);
  REQUIRE(_mm_getcsr() == before);
}

TEST_CASE("context options are checked", "[threads]") {
  std::unique_ptr<Context> context;
  ContextOptions options;
  options.threads = -1;
  const Status status = Context::create(options, context);
  REQUIRE_FALSE(status.ok());
  REQUIRE(status.message().find("threads") != std::string::npos);
  options.threads = 1;
  options.simd = SimdRequest::kScalar;
  REQUIRE(Context::create(options, context).ok());
  REQUIRE(context->simd() == SimdPath::kScalar);
  options.simd = SimdRequest::kAvx2;
  REQUIRE(Context::create(options, context).ok() == cpu_has_avx2());
  options.simd = SimdRequest::kAvx512;
  const Status avx512 = Context::create(options, context);
  REQUIRE(avx512.ok() == cpu_has_avx512());
  if (avx512.ok()) {
    REQUIRE(context->simd() == SimdPath::kAvx512);
    REQUIRE(to_string(context->simd()) == "avx512");
  } else {
    REQUIRE(avx512.message().find("avx512") != std::string::npos);
  }
  // auto is the contract's: AVX2 where present, else scalar; AVX-512 only when asked for.
  options.simd = SimdRequest::kAuto;
  REQUIRE(Context::create(options, context).ok());
  REQUIRE(context->simd() == (cpu_has_avx2() ? SimdPath::kAvx2 : SimdPath::kScalar));
}
