#include "test_util.hpp"

#include <sys/wait.h>

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace softao::test {

std::vector<SimdRequest> available_simd() {
  std::vector<SimdRequest> paths = {SimdRequest::kScalar};
  const std::vector<SimdRequest> wide = vector_simd();
  paths.insert(paths.end(), wide.begin(), wide.end());
  return paths;
}

std::vector<SimdRequest> vector_simd() {
  std::vector<SimdRequest> paths;
  if (cpu_has_avx2()) paths.push_back(SimdRequest::kAvx2);
  if (cpu_has_avx512()) paths.push_back(SimdRequest::kAvx512);
  return paths;
}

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

std::string read_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

CommandRun run_command(const std::string& executable, const std::string& args,
                       const std::string& tag) {
  static int counter = 0;
  const std::string base = temp_path(tag + "_run_" + std::to_string(counter++));
  const std::string command = shell_quote(executable) + " " + args + " >" +
                              shell_quote(base + ".out") + " 2>" + shell_quote(base + ".err");
  const int status = std::system(command.c_str());
  CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_text(base + ".out");
  run.err = read_text(base + ".err");
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return run;
}

bool is_one_error_line(const std::string& err) {
  return err.rfind("softao: ", 0) == 0 && err.find('\n') == err.size() - 1;
}

}  // namespace softao::test
