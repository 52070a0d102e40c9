// softao CLI — the `render` flags as a struct, shared by every subcommand that renders
// (render, sweep, view). Parsing validates each value on its own; cross-flag checks
// (near < far, samples per mode, output collisions) run in finish_render_options().
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "softao/blur.hpp"
#include "softao/camera.hpp"
#include "softao/context.hpp"
#include "softao/frame.hpp"
#include "softao/status.hpp"

namespace softao::cli {

inline constexpr int kDefaultSsaoSamples = 16;
inline constexpr int kDefaultRaytraceSamples = 64;
inline constexpr int kMaxSamples = 4096;
inline constexpr int kMaxSsaoSamples = 256;
inline constexpr int kMaxThreads = 1024;
inline constexpr int kMaxRepeat = 100000;

struct RenderOptions {
  std::string scene;  // path or builtin:NAME; empty = builtin:default
  int width = 1920;
  int height = 1080;
  CameraRequest camera;

  AoMode ao = AoMode::kHbao;
  std::optional<float> radius;  // default 0.02 × bounds diagonal
  int directions = 8;
  int steps = 6;
  float angle_bias = 0.5236f;
  float attenuation = 1.0f;
  float contrast = 1.0f;
  std::optional<int> samples;     // default 16 (ssao) / 64 (raytrace)
  float ssao_bias = 0.0f;         // extension: 0 = automatic
  float unsharp_strength = 1.0f;  // extension
  std::optional<BlurMode> blur;   // default bilateral, none for raytrace
  int blur_radius = 4;
  float blur_sharpness = 100.0f;  // extension
  // extension: AO and blur at 1, 1/2 or 1/4 of the size (--ao-resolution)
  AoResolution ao_resolution = AoResolution::kFull;

  int threads = 0;  // 0 = hardware threads
  SimdRequest simd = SimdRequest::kAuto;
  int repeat = 1;

  std::string out;         // -o / --out: .ppm or .png
  std::string ao_out;      // .pfm or .png
  std::string depth_out;   // .pfm or .png
  std::string normal_out;  // .pfm or .png
  std::string stats_json;

  bool verbose = false;  // extension: a summary line on stdout
  bool help = false;
  bool list_builtins = false;

  // Effective values after the mode-dependent defaults.
  int effective_samples() const;
  BlurMode effective_blur() const;
};

// A failed parse: the one-line message (without the "softao: " prefix).
struct ParseError {
  std::string message;
};

// Splits "--flag=value" into name and value; a bare "--flag" gives no value.
struct FlagToken {
  std::string_view name;
  std::optional<std::string_view> value;
};
FlagToken split_flag(std::string_view arg);

// The value of the flag at args[index]: its "=value", else the next argument (advancing index).
// Returns the one-line error "FLAG: missing value" when there is none.
std::optional<std::string> take_flag_value(const std::vector<std::string>& args, std::size_t& index,
                                           const FlagToken& token, std::string& value);

// Tries to consume the render flag at args[index] (with its value, from "=value" or the next
// argument). Returns false when args[index] is not a render flag, leaving index alone; on
// success advances index past what it consumed. Errors name the flag and value.
bool consume_render_flag(const std::vector<std::string>& args, std::size_t& index,
                         RenderOptions& options, std::optional<ParseError>& error);

// Parses a whole `render` command line: flags in any order, at most one SCENE, "--" ends the
// flags. Unknown flags are errors. Runs finish_render_options() at the end.
std::optional<ParseError> parse_render_options(const std::vector<std::string>& args,
                                               RenderOptions& options);

// Cross-flag checks and output-file checks (extensions, collisions, existing folders), done
// before anything is rendered or written.
std::optional<ParseError> finish_render_options(const RenderOptions& options);

// The flag table as help text (one line per flag with its default).
std::string render_flags_help();

std::string_view to_string(AoMode mode);
std::string_view to_string(BlurMode mode);
std::string_view to_string(AoResolution resolution);
// `full`, `half` or `quarter`; anything else is "FLAG: 'TEXT' is not one of full, half, quarter".
std::optional<ParseError> parse_ao_resolution(std::string_view flag, std::string_view text,
                                              AoResolution& out);
std::string_view to_string(SimdRequest request);

}  // namespace softao::cli
