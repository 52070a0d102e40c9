#include "softao/context.hpp"

#include "raster_internal.hpp"

#include <cpuid.h>

#include <thread>

namespace softao {

std::string_view to_string(SimdPath path) {
  switch (path) {
    case SimdPath::kAvx512:
      return "avx512";
    case SimdPath::kAvx2:
      return "avx2";
    case SimdPath::kScalar:
      break;
  }
  return "scalar";
}

namespace {

bool detect_avx2() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
  const bool osxsave = (c & bit_OSXSAVE) != 0;
  const bool fma = (c & bit_FMA) != 0;
  if (!osxsave || !fma) return false;
  // The OS must save the YMM state (XCR0 bits 1 and 2).
  unsigned xcr0_lo = 0, xcr0_hi = 0;
  __asm__("xgetbv" : "=a"(xcr0_lo), "=d"(xcr0_hi) : "c"(0));
  if ((xcr0_lo & 0x6) != 0x6) return false;
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  return (b & bit_AVX2) != 0 && (b & bit_BMI) != 0 && (b & bit_BMI2) != 0;
}

bool detect_avx512() {
  if (!cpu_has_avx2()) return false;
  // The OS must also save the opmask and both halves of ZMM state (XCR0 bits 5, 6, 7).
  unsigned xcr0_lo = 0, xcr0_hi = 0;
  __asm__("xgetbv" : "=a"(xcr0_lo), "=d"(xcr0_hi) : "c"(0));
  if ((xcr0_lo & 0xE6) != 0xE6) return false;
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  const unsigned needed = bit_AVX512F | bit_AVX512DQ | bit_AVX512BW | bit_AVX512VL;
  return (b & needed) == needed;
}

// CPUID vendor string "GenuineIntel".
bool detect_intel() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(0, &a, &b, &c, &d)) return false;
  return b == 0x756E6547u && d == 0x49656E69u && c == 0x6C65746Eu;
}

}  // namespace

bool raster::cpu_is_intel() {
  static const bool intel = detect_intel();
  return intel;
}

bool cpu_has_avx512() {
  static const bool has = detect_avx512();
  return has;
}

bool cpu_has_avx2() {
  static const bool has = detect_avx2();
  return has;
}

int hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

Status Context::create(const ContextOptions& options, std::unique_ptr<Context>& out) {
  constexpr int kMaxThreads = 1024;
  if (options.threads < 0 || options.threads > kMaxThreads) {
    return Status::error("threads: " + std::to_string(options.threads) + " is not in [1, " +
                         std::to_string(kMaxThreads) + "]");
  }
  SimdPath path = SimdPath::kScalar;
  switch (options.simd) {
    case SimdRequest::kAuto:
      path = cpu_has_avx2() ? SimdPath::kAvx2 : SimdPath::kScalar;
      break;
    case SimdRequest::kScalar:
      path = SimdPath::kScalar;
      break;
    case SimdRequest::kAvx2:
      if (!cpu_has_avx2()) {
        return Status::error("simd: avx2 was requested but this CPU lacks AVX2/FMA");
      }
      path = SimdPath::kAvx2;
      break;
    case SimdRequest::kAvx512:
      if (!cpu_has_avx512()) {
        return Status::error("simd: avx512 was requested but this CPU lacks AVX-512 F/BW/DQ/VL");
      }
      path = SimdPath::kAvx512;
      break;
  }
  const int threads = options.threads == 0 ? hardware_threads() : options.threads;
  out.reset(new Context(threads, path));
  return {};
}

}  // namespace softao
