#include "test_util.hpp"

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "softao/camera.hpp"

namespace softao::test {

Camera origin_camera(double znear, double zfar, double fov) {
  Camera c;
  c.eye = {0, 0, 0};
  c.target = {0, 0, -1};
  c.up = {0, 1, 0};
  c.fov_y_deg = fov;
  c.znear = znear;
  c.zfar = zfar;
  return c;
}

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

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

bool same_bits(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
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
