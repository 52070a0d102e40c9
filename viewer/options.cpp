// softao CLI — parsing and checking the render flags (see ../shared/CONTRACT.md).
#include "options.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>

#include "softao/rasterizer.hpp"

namespace softao::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::optional<ParseError> fail(std::string_view flag, std::string_view value,
                               std::string_view what) {
  return ParseError{std::string(flag) + ": '" + std::string(value) + "' " + std::string(what)};
}

std::string format_number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

// An interval with open or closed ends, printed as in the messages: "(0, 180)", "[1, 64]".
struct Range {
  double low;
  double high;
  bool low_open;
  bool high_open;
  const char* text = nullptr;  // overrides the printed form (e.g. "[0, pi/2)")

  bool contains(double v) const {
    const bool above = low_open ? v > low : v >= low;
    const bool below = high_open ? v < high : v <= high;
    return above && below;
  }
  std::string describe() const {
    if (text != nullptr) return text;
    return std::string(low_open ? "(" : "[") + format_number(low) + ", " + format_number(high) +
           (high_open ? ")" : "]");
  }
};

constexpr Range positive() {
  return {0.0, kInf, true, true};
}
constexpr Range non_negative() {
  return {0.0, kInf, false, true};
}

// Whole text must be a number: no spaces, no trailing garbage; NaN and infinities refused.
bool parse_finite(std::string_view text, double& out) {
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = first + text.size();
  if (*first == '+') ++first;  // from_chars does not take a leading '+'
  const auto [end, error] = std::from_chars(first, last, out);
  return error == std::errc() && end == last && std::isfinite(out);
}

bool parse_integer(std::string_view text, long long& out) {
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = first + text.size();
  if (*first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, out);
  return error == std::errc() && end == last;
}

std::optional<ParseError> parse_double_in(std::string_view flag, std::string_view text,
                                          const Range& range, double& out) {
  double value = 0.0;
  if (!parse_finite(text, value)) return fail(flag, text, "is not a finite number");
  if (!range.contains(value)) return fail(flag, text, "is not in " + range.describe());
  out = value;
  return std::nullopt;
}

std::optional<ParseError> parse_float_in(std::string_view flag, std::string_view text,
                                         const Range& range, float& out) {
  double value = 0.0;
  if (auto error = parse_double_in(flag, text, range, value)) return error;
  const float narrowed = static_cast<float>(value);
  // The check again after rounding to float: 1e-60 must not become a radius of 0.
  if (!std::isfinite(narrowed) || !range.contains(static_cast<double>(narrowed))) {
    return fail(flag, text, "is out of range for a float in " + range.describe());
  }
  out = narrowed;
  return std::nullopt;
}

std::optional<ParseError> parse_int_in(std::string_view flag, std::string_view text, int low,
                                       int high, int& out) {
  long long value = 0;
  // Built by appending: GCC 12 gives a false -Wrestrict for "literal" + std::string&&.
  std::string range = "[";
  range += std::to_string(low);
  range += ", ";
  range += std::to_string(high);
  range += "]";
  if (!parse_integer(text, value)) return fail(flag, text, "is not an integer in " + range);
  if (value < low || value > high) return fail(flag, text, "is not in " + range);
  out = static_cast<int>(value);
  return std::nullopt;
}

std::optional<ParseError> parse_vector(std::string_view flag, std::string_view text,
                                       glm::dvec3& out) {
  std::array<double, 3> parts{};
  std::size_t start = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    const bool last = i == 2;
    if (last != (comma == std::string_view::npos)) {
      return fail(flag, text, "is not X,Y,Z (three numbers separated by commas)");
    }
    const std::string_view part = text.substr(start, last ? std::string_view::npos : comma - start);
    if (!parse_finite(part, parts[i])) {
      return fail(flag, text, "is not X,Y,Z (three finite numbers separated by commas)");
    }
    start = comma + 1;
  }
  out = glm::dvec3(parts[0], parts[1], parts[2]);
  return std::nullopt;
}

std::optional<ParseError> parse_size(std::string_view flag, std::string_view text, int& width,
                                     int& height) {
  const std::string what = "is not WxH with W and H in [1, " + std::to_string(kMaxImageSide) + "]";
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string_view::npos) return fail(flag, text, what);
  long long w = 0;
  long long h = 0;
  if (!parse_integer(text.substr(0, x), w) || !parse_integer(text.substr(x + 1), h)) {
    return fail(flag, text, what);
  }
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide) return fail(flag, text, what);
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  return std::nullopt;
}

std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::optional<ParseError> parse_output(std::string_view flag, std::string_view text,
                                       std::initializer_list<std::string_view> extensions,
                                       std::string& out) {
  std::string allowed;
  for (std::string_view extension : extensions) {
    allowed += (allowed.empty() ? "" : " or ") + std::string(extension);
  }
  if (text.empty()) return fail(flag, text, "is not a file name");
  const std::string extension = lower_extension(std::string(text));
  if (std::find(extensions.begin(), extensions.end(), extension) == extensions.end()) {
    return fail(flag, text, "does not end in " + allowed);
  }
  out = std::string(text);
  return std::nullopt;
}

template <typename T>
std::optional<ParseError> parse_choice(
    std::string_view flag, std::string_view text,
    std::initializer_list<std::pair<std::string_view, T>> choices, T& out) {
  std::string names;
  for (const auto& [name, value] : choices) {
    if (name == text) {
      out = value;
      return std::nullopt;
    }
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  return fail(flag, text, "is not one of " + names);
}

}  // namespace

std::optional<ParseError> parse_ao_resolution(std::string_view flag, std::string_view text,
                                              AoResolution& out) {
  return parse_choice<AoResolution>(flag, text,
                                    {{"full", AoResolution::kFull},
                                     {"half", AoResolution::kHalf},
                                     {"quarter", AoResolution::kQuarter}},
                                    out);
}

namespace {

using Handler = std::function<std::optional<ParseError>(std::string_view flag,
                                                        std::string_view value, RenderOptions&)>;

struct FlagSpec {
  std::string_view name;
  std::string_view alias;    // e.g. "-o"; empty if none
  std::string_view metavar;  // empty: the flag takes no value
  std::string_view help;
  std::string_view default_text;
  Handler handle;
};

const std::vector<FlagSpec>& flag_table() {
  static const std::vector<FlagSpec> table = {
      {"--size", "", "WxH", "image size in pixels", "1920x1080",
       [](auto f, auto v, RenderOptions& o) { return parse_size(f, v, o.width, o.height); }},
      {"--eye", "", "X,Y,Z", "camera position, world space", "framing rule",
       [](auto f, auto v, RenderOptions& o) {
         glm::dvec3 p;
         auto e = parse_vector(f, v, p);
         if (!e) o.camera.eye = p;
         return e;
       }},
      {"--target", "", "X,Y,Z", "point the camera looks at", "bounds centre",
       [](auto f, auto v, RenderOptions& o) {
         glm::dvec3 p;
         auto e = parse_vector(f, v, p);
         if (!e) o.camera.target = p;
         return e;
       }},
      {"--up", "", "X,Y,Z", "camera up direction", "0,1,0",
       [](auto f, auto v, RenderOptions& o) -> std::optional<ParseError> {
         glm::dvec3 p;
         if (auto e = parse_vector(f, v, p)) return e;
         if (glm::length(p) == 0.0) return fail(f, v, "is the zero vector");
         o.camera.up = p;
         return std::nullopt;
       }},
      {"--camera", "", "NAME|INDEX", "glTF camera node (its yfov, znear, zfar unless given)",
       "none",
       [](auto f, auto v, RenderOptions& o) -> std::optional<ParseError> {
         if (v.empty()) return fail(f, v, "is not a camera name or index");
         o.camera.scene_camera = std::string(v);
         return std::nullopt;
       }},
      {"--fov", "", "DEG", "vertical field of view in degrees", "60",
       [](auto f, auto v, RenderOptions& o) {
         double d = 0.0;
         auto e = parse_double_in(f, v, Range{0.0, 180.0, true, true}, d);
         if (!e) o.camera.fov_y_deg = d;
         return e;
       }},
      {"--near", "", "N", "near clip plane (view-space distance)", "framing rule",
       [](auto f, auto v, RenderOptions& o) {
         double d = 0.0;
         auto e = parse_double_in(f, v, positive(), d);
         if (!e) o.camera.znear = d;
         return e;
       }},
      {"--far", "", "F", "far clip plane (view-space distance)", "framing rule",
       [](auto f, auto v, RenderOptions& o) {
         double d = 0.0;
         auto e = parse_double_in(f, v, positive(), d);
         if (!e) o.camera.zfar = d;
         return e;
       }},
      {"--ao", "", "MODE", "none, ssao, hbao, unsharp, raytrace, baked", "hbao",
       [](auto f, auto v, RenderOptions& o) {
         return parse_choice<AoMode>(f, v,
                                     {{"none", AoMode::kNone},
                                      {"ssao", AoMode::kSsao},
                                      {"hbao", AoMode::kHbao},
                                      {"unsharp", AoMode::kUnsharp},
                                      {"raytrace", AoMode::kRaytrace},
                                      {"baked", AoMode::kBaked}},
                                     o.ao);
       }},
      {"--radius", "", "R", "AO radius in world units", "0.02 x bounds diagonal",
       [](auto f, auto v, RenderOptions& o) {
         float r = 0.0f;
         auto e = parse_float_in(f, v, positive(), r);
         if (!e) o.radius = r;
         return e;
       }},
      {"--directions", "", "N", "HBAO directions", "8",
       [](auto f, auto v, RenderOptions& o) { return parse_int_in(f, v, 1, 64, o.directions); }},
      {"--steps", "", "N", "HBAO steps per direction", "6",
       [](auto f, auto v, RenderOptions& o) { return parse_int_in(f, v, 1, 64, o.steps); }},
      {"--angle-bias", "", "RAD", "HBAO tangent angle bias", "0.5236",
       [](auto f, auto v, RenderOptions& o) {
         return parse_float_in(f, v, Range{0.0, std::numbers::pi / 2, false, true, "[0, pi/2)"},
                               o.angle_bias);
       }},
      {"--attenuation", "", "W0", "HBAO attenuation W0", "1",
       [](auto f, auto v, RenderOptions& o) {
         return parse_float_in(f, v, non_negative(), o.attenuation);
       }},
      {"--contrast", "", "C", "AO contrast (HBAO, SSAO)", "1",
       [](auto f, auto v, RenderOptions& o) {
         return parse_float_in(f, v, non_negative(), o.contrast);
       }},
      {"--samples", "", "N", "SSAO kernel size (<= 256), or rays per pixel for raytrace", "16 / 64",
       [](auto f, auto v, RenderOptions& o) {
         int n = 0;
         auto e = parse_int_in(f, v, 1, kMaxSamples, n);
         if (!e) o.samples = n;
         return e;
       }},
      {"--ssao-bias", "", "B", "SSAO depth bias in world units, 0 = automatic", "0",
       [](auto f, auto v, RenderOptions& o) {
         return parse_float_in(f, v, non_negative(), o.ssao_bias);
       }},
      {"--unsharp-strength", "", "S", "unsharp-masking AO strength", "1",
       [](auto f, auto v, RenderOptions& o) {
         return parse_float_in(f, v, non_negative(), o.unsharp_strength);
       }},
      {"--ao-resolution", "", "RES",
       "full, half, quarter: AO and blur at 1, 1/2 or 1/4 of the size, depth-aware upsample",
       "full",
       [](auto f, auto v, RenderOptions& o) { return parse_ao_resolution(f, v, o.ao_resolution); }},
      {"--blur", "", "MODE", "none, gaussian, bilateral", "bilateral (none for raytrace, baked)",
       [](auto f, auto v, RenderOptions& o) {
         BlurMode mode = BlurMode::kBilateral;
         auto e = parse_choice<BlurMode>(f, v,
                                         {{"none", BlurMode::kNone},
                                          {"gaussian", BlurMode::kGaussian},
                                          {"bilateral", BlurMode::kBilateral}},
                                         mode);
         if (!e) o.blur = mode;
         return e;
       }},
      {"--blur-radius", "", "N", "blur taps each side, in pixels", "4",
       [](auto f, auto v, RenderOptions& o) { return parse_int_in(f, v, 0, 64, o.blur_radius); }},
      {"--blur-sharpness", "", "S", "bilateral depth weight", "100",
       [](auto f, auto v, RenderOptions& o) {
         return parse_float_in(f, v, non_negative(), o.blur_sharpness);
       }},
      {"--threads", "", "N", "total compute threads, the calling thread included",
       "hardware threads",
       [](auto f, auto v, RenderOptions& o) {
         return parse_int_in(f, v, 1, kMaxThreads, o.threads);
       }},
      {"--simd", "", "MODE", "auto (avx2 where the CPU has it), avx2, scalar, avx512 (opt-in)",
       "auto",
       [](auto f, auto v, RenderOptions& o) {
         return parse_choice<SimdRequest>(f, v,
                                          {{"auto", SimdRequest::kAuto},
                                           {"avx2", SimdRequest::kAvx2},
                                           {"avx512", SimdRequest::kAvx512},
                                           {"scalar", SimdRequest::kScalar}},
                                          o.simd);
       }},
      {"--repeat", "", "N", "timed frames of the same view (one warm-up first when N > 1)", "1",
       [](auto f, auto v, RenderOptions& o) {
         return parse_int_in(f, v, 1, kMaxRepeat, o.repeat);
       }},
      {"--out", "-o", "FILE", "shaded image, .ppm (P6) or .png", "none",
       [](auto f, auto v, RenderOptions& o) {
         return parse_output(f, v, {".ppm", ".png"}, o.out);
       }},
      {"--ao-out", "", "FILE", "AO term: .pfm float or .png 8-bit", "none",
       [](auto f, auto v, RenderOptions& o) {
         return parse_output(f, v, {".pfm", ".png"}, o.ao_out);
       }},
      {"--depth-out", "", "FILE", "linear view depth: .pfm, or .png normalised", "none",
       [](auto f, auto v, RenderOptions& o) {
         return parse_output(f, v, {".pfm", ".png"}, o.depth_out);
       }},
      {"--normal-out", "", "FILE", "view-space normals: .pfm (3 channels) or .png n*0.5+0.5",
       "none",
       [](auto f, auto v, RenderOptions& o) {
         return parse_output(f, v, {".pfm", ".png"}, o.normal_out);
       }},
      {"--stats-json", "", "FILE", "timings and counts as JSON (- = standard output)", "none",
       [](auto f, auto v, RenderOptions& o) -> std::optional<ParseError> {
         if (v.empty()) return fail(f, v, "is not a file name");
         o.stats_json = std::string(v);
         return std::nullopt;
       }},
      {"--list-builtins", "", "", "print the builtin scene names and exit", "",
       [](auto, auto, RenderOptions& o) -> std::optional<ParseError> {
         o.list_builtins = true;
         return std::nullopt;
       }},
      {"--verbose", "-v", "", "print a summary line (size, mode, timings) on stdout", "",
       [](auto, auto, RenderOptions& o) -> std::optional<ParseError> {
         o.verbose = true;
         return std::nullopt;
       }},
      {"--help", "-h", "", "print this help and exit", "",
       [](auto, auto, RenderOptions& o) -> std::optional<ParseError> {
         o.help = true;
         return std::nullopt;
       }},
  };
  return table;
}

const FlagSpec* find_flag(std::string_view name) {
  for (const FlagSpec& spec : flag_table()) {
    if (name == spec.name || (!spec.alias.empty() && name == spec.alias)) return &spec;
  }
  return nullptr;
}

std::optional<ParseError> check_output_folder(std::string_view flag, const std::string& path) {
  if (path.empty() || path == "-") return std::nullopt;
  std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) folder = ".";
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    return fail(flag, path, "cannot be written: folder '" + folder.string() + "' does not exist");
  }
  if (std::filesystem::is_directory(path, error)) {
    return fail(flag, path, "is a folder, not a file name");
  }
  return std::nullopt;
}

std::optional<ParseError> check_scene(const std::string& scene) {
  if (scene.empty()) return std::nullopt;
  constexpr std::string_view kBuiltin = "builtin:";
  if (scene.starts_with(kBuiltin)) {
    if (scene.size() == kBuiltin.size()) {
      return ParseError{"'" + scene + "': builtin scene name missing (see --list-builtins)"};
    }
    return std::nullopt;
  }
  const std::string extension = lower_extension(scene);
  if (extension != ".gltf" && extension != ".glb") {
    return ParseError{"'" + scene + "': SCENE is not a .gltf/.glb file or builtin:NAME"};
  }
  return std::nullopt;
}

}  // namespace

int RenderOptions::effective_samples() const {
  if (samples) return *samples;
  return ao == AoMode::kRaytrace ? kDefaultRaytraceSamples : kDefaultSsaoSamples;
}

BlurMode RenderOptions::effective_blur() const {
  if (blur) return *blur;
  // Ray-traced and baked AO are not screen-space noise: no blur unless asked for.
  return ao == AoMode::kRaytrace || ao == AoMode::kBaked ? BlurMode::kNone : BlurMode::kBilateral;
}

FlagToken split_flag(std::string_view arg) {
  if (!arg.starts_with("--")) return {arg, std::nullopt};
  const std::size_t equals = arg.find('=');
  if (equals == std::string_view::npos) return {arg, std::nullopt};
  return {arg.substr(0, equals), arg.substr(equals + 1)};
}

std::optional<std::string> take_flag_value(const std::vector<std::string>& args, std::size_t& index,
                                           const FlagToken& token, std::string& value) {
  if (token.value) {
    value = std::string(*token.value);
  } else if (index + 1 < args.size()) {
    value = args[++index];
  } else {
    return std::string(token.name) + ": missing value";
  }
  return std::nullopt;
}

bool consume_render_flag(const std::vector<std::string>& args, std::size_t& index,
                         RenderOptions& options, std::optional<ParseError>& error) {
  const FlagToken token = split_flag(args[index]);
  const FlagSpec* spec = find_flag(token.name);
  if (spec == nullptr) return false;
  // Messages name the flag as the user spelled it (-o or --out).
  const std::string_view flag = token.name;
  if (spec->metavar.empty()) {
    if (token.value) {
      error = fail(flag, *token.value, "given, but this flag takes no value");
    } else {
      error = spec->handle(flag, {}, options);
    }
    index += 1;
    return true;
  }
  std::string_view value;
  if (token.value) {
    value = *token.value;
    index += 1;
  } else if (index + 1 < args.size()) {
    value = args[index + 1];
    index += 2;
  } else {
    error = ParseError{std::string(flag) + ": missing value " + std::string(spec->metavar)};
    index += 1;
    return true;
  }
  error = spec->handle(flag, value, options);
  return true;
}

std::optional<ParseError> parse_render_options(const std::vector<std::string>& args,
                                               RenderOptions& options) {
  bool scene_given = false;
  bool flags_done = false;
  std::size_t index = 0;
  while (index < args.size()) {
    const std::string& arg = args[index];
    if (!flags_done && arg == "--") {
      flags_done = true;
      ++index;
      continue;
    }
    if (!flags_done && arg.size() > 1 && arg[0] == '-') {
      std::optional<ParseError> error;
      if (!consume_render_flag(args, index, options, error)) {
        return ParseError{"unknown option '" + std::string(split_flag(arg).name) +
                          "' (see softao render --help)"};
      }
      if (error) return error;
      continue;
    }
    if (scene_given) {
      return ParseError{"'" + arg + "': only one SCENE may be given (the first was '" +
                        options.scene + "')"};
    }
    options.scene = arg;
    scene_given = true;
    ++index;
  }
  if (options.help || options.list_builtins) return std::nullopt;
  return finish_render_options(options);
}

std::optional<ParseError> finish_render_options(const RenderOptions& options) {
  if (auto error = check_scene(options.scene)) return error;
  if (options.camera.znear && options.camera.zfar &&
      *options.camera.znear >= *options.camera.zfar) {
    return ParseError{"--near: '" + format_number(*options.camera.znear) +
                      "' is not less than --far '" + format_number(*options.camera.zfar) + "'"};
  }
  if (options.ao == AoMode::kSsao && options.samples && *options.samples > kMaxSsaoSamples) {
    return ParseError{"--samples: '" + std::to_string(*options.samples) + "' is not in [1, " +
                      std::to_string(kMaxSsaoSamples) + "] for --ao ssao"};
  }
  const std::array<std::pair<std::string_view, const std::string*>, 5> outputs = {{
      {"--out", &options.out},
      {"--ao-out", &options.ao_out},
      {"--depth-out", &options.depth_out},
      {"--normal-out", &options.normal_out},
      {"--stats-json", &options.stats_json},
  }};
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [flag, path] = outputs[i];
    if (path->empty()) continue;
    if (auto error = check_output_folder(flag, *path)) return error;
    for (std::size_t j = 0; j < i; ++j) {
      const auto& [other_flag, other_path] = outputs[j];
      if (other_path->empty()) continue;
      const auto a = std::filesystem::path(*path).lexically_normal();
      const auto b = std::filesystem::path(*other_path).lexically_normal();
      if (a == b) {
        return fail(flag, *path, "is also given to " + std::string(other_flag));
      }
    }
  }
  return std::nullopt;
}

std::string render_flags_help() {
  std::ostringstream text;
  for (const FlagSpec& spec : flag_table()) {
    std::string left = "  ";
    if (!spec.alias.empty()) left += std::string(spec.alias) + ", ";
    left += std::string(spec.name);
    if (!spec.metavar.empty()) {
      left += ' ';
      left += spec.metavar;
    }
    if (left.size() < 30) {
      left.resize(30, ' ');
    } else {
      left.append("\n").append(30, ' ');
    }
    text << left << spec.help;
    if (!spec.default_text.empty()) text << " [default: " << spec.default_text << "]";
    text << "\n";
  }
  return text.str();
}

std::string_view to_string(AoMode mode) {
  switch (mode) {
    case AoMode::kNone:
      return "none";
    case AoMode::kSsao:
      return "ssao";
    case AoMode::kHbao:
      return "hbao";
    case AoMode::kUnsharp:
      return "unsharp";
    case AoMode::kRaytrace:
      return "raytrace";
    case AoMode::kBaked:
      return "baked";
  }
  return "?";
}

std::string_view to_string(BlurMode mode) {
  switch (mode) {
    case BlurMode::kNone:
      return "none";
    case BlurMode::kGaussian:
      return "gaussian";
    case BlurMode::kBilateral:
      return "bilateral";
  }
  return "?";
}

std::string_view to_string(AoResolution resolution) {
  switch (resolution) {
    case AoResolution::kFull:
      return "full";
    case AoResolution::kHalf:
      return "half";
    case AoResolution::kQuarter:
      return "quarter";
  }
  return "?";
}

std::string_view to_string(SimdRequest request) {
  switch (request) {
    case SimdRequest::kAuto:
      return "auto";
    case SimdRequest::kAvx2:
      return "avx2";
    case SimdRequest::kScalar:
      return "scalar";
    case SimdRequest::kAvx512:
      return "avx512";
  }
  return "?";
}

}  // namespace softao::cli
