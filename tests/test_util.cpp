#include "test_util.hpp"

#include <catch2/catch.hpp>
#include <filesystem>

namespace softao::test {

std::unique_ptr<Context> make_context(int threads, SimdRequest simd) {
  std::unique_ptr<Context> context;
  ContextOptions options;
  options.threads = threads;
  options.simd = simd;
  Status status = Context::create(options, context);
  INFO(status.message());
  REQUIRE(status.ok());
  return context;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(SOFTAO_TEST_TMP) / name).string();
}

bool file_exists(const std::string& path) {
  return std::filesystem::exists(path);
}

}  // namespace softao::test
