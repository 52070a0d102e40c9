// Shared helpers for the softao tests.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "softao/context.hpp"

namespace softao {
struct Camera;  // softao/camera.hpp; not included, so test files keep their own `Scene` types
}  // namespace softao

namespace softao::test {

// A context with `threads` threads on the requested SIMD path (aborts the test on failure).
std::unique_ptr<Context> make_context(int threads, SimdRequest simd = SimdRequest::kAuto);
// Every SIMD path this CPU runs, scalar first: tests cover each one, not just the widest.
std::vector<SimdRequest> available_simd();
// The SIMD paths beyond scalar this CPU runs (AVX2, AVX-512), each compared with scalar.
std::vector<SimdRequest> vector_simd();
// Camera at the origin looking down -Z with a 90° vertical field of view by default: on the
// plane z = -1 a square image of side S maps pixel centre (px + 0.5) to x = (px + 0.5) * 2 / S - 1
// exactly.
Camera origin_camera(double znear = 0.01, double zfar = 100.0, double fov = 90.0);
// Standard base64 (with padding), for glTF data URIs written by the tests.
std::string base64(const std::vector<unsigned char>& bytes);
// A fresh path under the build tree's test scratch folder.
std::string temp_path(const std::string& name);
bool file_exists(const std::string& path);
// Same size and the same bit patterns (so NaNs compare equal to themselves).
bool same_bits(std::span<const float> a, std::span<const float> b);

// Exit status and captured output of one run of a command line.
struct CommandRun {
  int exit_code = -1;  // -1 when killed by a signal: never a clean exit
  std::string out;
  std::string err;
};
// The whole file as bytes ("" when missing).
std::string read_text(const std::string& path);
// Single-quoted for /bin/sh.
std::string shell_quote(const std::string& text);
// Runs `executable args` through the shell, capturing stdout and stderr via scratch files
// named after `tag`.
CommandRun run_command(const std::string& executable, const std::string& args,
                       const std::string& tag);
// True for exactly one line that starts with "softao: " (the contract's error form).
bool is_one_error_line(const std::string& err);

}  // namespace softao::test
