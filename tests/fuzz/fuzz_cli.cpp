// libFuzzer target: the `softao render` command-line parser (viewer/options.cpp), without
// rendering. The input is split at NUL bytes into arguments. Output paths are only checked,
// never written, by the parser, so fuzzing it touches no files.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      args.emplace_back();
    } else {
      args.back() += static_cast<char>(data[i]);
    }
  }
  if (args.size() > 64) return 0;  // long argument lists add nothing new
  softao::cli::RenderOptions options;
  const auto error = softao::cli::parse_render_options(args, options);
  if (error) {
    if (error->message.empty()) std::abort();
    return 0;
  }
  // Accepted values must be inside the documented bounds.
  const bool in_bounds =
      options.width >= 1 && options.height >= 1 && options.width <= softao::kMaxImageSide &&
      options.height <= softao::kMaxImageSide && options.directions >= 1 && options.steps >= 1 &&
      options.repeat >= 1 && options.effective_samples() >= 1 &&
      options.effective_samples() <= softao::cli::kMaxSamples;
  if (!in_bounds) std::abort();
  (void)softao::cli::render_flags_help();
  return 0;
}
