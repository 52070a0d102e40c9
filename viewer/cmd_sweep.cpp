// softao sweep SCENE [render flags] --out-dir DIR [--repeat N] [--reference-samples N] ...
//
// Error against run time: renders the ray-traced reference once (cached in DIR), then every
// AO mode and parameter set of the sweep with one Renderer, timing the median frame and
// measuring the error against the reference. Writes DIR/sweep.csv, DIR/sweep.svg and
// DIR/sweep.png, and prints the Pareto front and the best setting per AO budget. See docs/sweep.md.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "raytrace_hook.hpp"
#include "render_setup.hpp"
#include "softao/image.hpp"
#include "softao/metrics.hpp"
#include "stats_json.hpp"
#include "sweep_plot.hpp"

namespace softao::cli {
namespace {

constexpr int kDefaultReferenceSamples = 1024;
constexpr int kDefaultSweepRepeat = 5;
constexpr double kDefaultMaxSeconds = 2.0;
constexpr double kBudgetsMs[] = {5.0, 10.0, 20.0};

constexpr const char* kSweepHelp =
    "usage: softao sweep SCENE --out-dir DIR [render flags] [options]\n\n"
    "Renders the ray-traced reference AO once (cached in DIR), then each AO setting of the sweep\n"
    "(HBAO directions x steps, SSAO kernel sizes, unsharp masking, ray tracing at low sample\n"
    "counts; each with blur none, gaussian and bilateral), and measures the median AO + blur\n"
    "time and the error against the reference over the covered pixels. Writes DIR/sweep.csv,\n"
    "DIR/sweep.svg and DIR/sweep.png (MAE against AO time, log time axis, Pareto front), and\n"
    "prints the best setting at AO budgets of 5, 10 and 20 ms.\n\n"
    "  --out-dir DIR            where the results and the cached reference go (created)\n"
    "  --repeat N               timed frames per setting, median reported [default: 5]\n"
    "  --max-seconds S          stop repeating a setting after S seconds of timed frames\n"
    "                           (at least one frame) [default: 2]\n"
    "  --reference-samples N    rays per pixel of the reference, [1, 65536] [default: 1024]\n"
    "  --modes LIST             comma-separated subset of hbao,ssao,unsharp,raytrace [all]\n"
    "  --resolutions LIST       AO resolutions of the screen-space modes, a subset of\n"
    "                           full,half,quarter (ray tracing is always full) [default: full]\n"
    "  -q, --quiet              no progress line\n\n"
    "Render flags (see softao render --help) set the view and what every setting shares:\n"
    "--size, --eye/--target/--up/--camera/--fov/--near/--far, --radius, --angle-bias,\n"
    "--attenuation, --contrast, --ssao-bias, --unsharp-strength, --blur-radius,\n"
    "--blur-sharpness, --threads, --simd. The mode, its samples/directions/steps and --blur are\n"
    "what the sweep varies; image outputs are not written.\n";

struct SweepOptions {
  RenderOptions render;
  std::string out_dir;
  int repeat = kDefaultSweepRepeat;
  double max_seconds = kDefaultMaxSeconds;
  int reference_samples = kDefaultReferenceSamples;
  std::vector<std::string> modes = {"hbao", "ssao", "unsharp", "raytrace"};
  std::vector<AoResolution> resolutions = {AoResolution::kFull};
  bool quiet = false;
};

// One point of the sweep.
struct SweepSetting {
  AoMode mode = AoMode::kHbao;
  BlurMode blur = BlurMode::kNone;
  int directions = 8;
  int steps = 6;
  int samples = 16;
  AoResolution resolution = AoResolution::kFull;
  SweepRow row;  // mode, params, blur, resolution names
};

// ---- parsing -------------------------------------------------------------------------------

std::optional<std::string> parse_int(std::string_view flag, const std::string& text, int lo, int hi,
                                     int& out) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (...) {
    used = 0;
  }
  if (text.empty() || used != text.size() || value < lo || value > hi) {
    return std::string(flag) + ": '" + text + "' is not an integer in [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]";
  }
  out = static_cast<int>(value);
  return std::nullopt;
}

std::optional<std::string> parse_seconds(const std::string& text, double& out) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !(value > 0.0) || !std::isfinite(value)) {
    return "--max-seconds: '" + text + "' is not a positive number of seconds";
  }
  out = value;
  return std::nullopt;
}

std::optional<std::string> parse_modes(const std::string& text, std::vector<std::string>& out) {
  out.clear();
  std::stringstream list(text);
  std::string mode;
  while (std::getline(list, mode, ',')) {
    if (mode != "hbao" && mode != "ssao" && mode != "unsharp" && mode != "raytrace") {
      return "--modes: '" + mode + "' is not one of hbao, ssao, unsharp, raytrace";
    }
    if (std::find(out.begin(), out.end(), mode) == out.end()) out.push_back(mode);
  }
  if (out.empty()) return std::string("--modes: empty list");
  return std::nullopt;
}

std::optional<std::string> parse_resolutions(const std::string& text,
                                             std::vector<AoResolution>& out) {
  out.clear();
  std::stringstream list(text);
  std::string name;
  while (std::getline(list, name, ',')) {
    AoResolution resolution = AoResolution::kFull;
    if (auto error = parse_ao_resolution("--resolutions", name, resolution)) return error->message;
    if (std::find(out.begin(), out.end(), resolution) == out.end()) out.push_back(resolution);
  }
  if (out.empty()) return std::string("--resolutions: empty list");
  return std::nullopt;
}

// Flags the sweep sets itself, or outputs it does not write.
std::optional<std::string> reject_render_flag(std::string_view name) {
  if (name == "--ao-resolution") {
    return std::string("sweep: --ao-resolution is what the sweep varies with --resolutions");
  }
  if (name == "--ao" || name == "--samples" || name == "--blur" || name == "--directions" ||
      name == "--steps") {
    return "sweep: " + std::string(name) +
           " is what the sweep varies (use --modes, or --reference-samples for the reference)";
  }
  if (name == "-o" || name == "--out" || name == "--ao-out" || name == "--depth-out" ||
      name == "--normal-out" || name == "--stats-json") {
    return "sweep: " + std::string(name) + " is not written by sweep (it writes --out-dir DIR)";
  }
  return std::nullopt;
}

std::optional<std::string> parse(const Args& args, SweepOptions& options) {
  bool scene_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const FlagToken token = split_flag(arg);
    std::string value;
    if (token.name == "--help" || token.name == "-h") {
      options.render.help = true;
    } else if (token.name == "--quiet" || token.name == "-q") {
      options.quiet = true;
    } else if (token.name == "--out-dir") {
      if (auto e = take_flag_value(args, i, token, options.out_dir)) return e;
      if (options.out_dir.empty()) return std::string("--out-dir: empty folder name");
    } else if (token.name == "--repeat") {
      if (auto e = take_flag_value(args, i, token, value)) return e;
      if (auto e = parse_int("--repeat", value, 1, kMaxRepeat, options.repeat)) return e;
    } else if (token.name == "--max-seconds") {
      if (auto e = take_flag_value(args, i, token, value)) return e;
      if (auto e = parse_seconds(value, options.max_seconds)) return e;
    } else if (token.name == "--reference-samples") {
      if (auto e = take_flag_value(args, i, token, value)) return e;
      if (auto e = parse_int("--reference-samples", value, 1, 65536, options.reference_samples)) {
        return e;
      }
    } else if (token.name == "--modes") {
      if (auto e = take_flag_value(args, i, token, value)) return e;
      if (auto e = parse_modes(value, options.modes)) return e;
    } else if (token.name == "--resolutions") {
      if (auto e = take_flag_value(args, i, token, value)) return e;
      if (auto e = parse_resolutions(value, options.resolutions)) return e;
    } else if (arg.size() > 1 && arg[0] == '-') {
      if (auto e = reject_render_flag(token.name)) return e;
      std::optional<ParseError> error;
      std::size_t index = i;
      if (!consume_render_flag(args, index, options.render, error)) {
        return "sweep: unknown option '" + std::string(token.name) + "' (see softao sweep --help)";
      }
      if (error) return error->message;
      i = index - 1;  // the loop's ++i moves past what was consumed
    } else {
      if (scene_given) return "'" + arg + "': only one SCENE may be given";
      options.render.scene = arg;
      scene_given = true;
    }
  }
  if (options.render.help) return std::nullopt;
  if (!scene_given) return std::string("sweep: no SCENE given (see softao sweep --help)");
  if (options.out_dir.empty()) return std::string("sweep: --out-dir DIR is required");
  if (auto error = finish_render_options(options.render)) return error->message;
  return std::nullopt;
}

// ---- the settings ---------------------------------------------------------------------------

// Every mode's parameter grid x blur, and the screen-space modes x resolution.
std::vector<SweepSetting> make_settings(const std::vector<std::string>& modes,
                                        const std::vector<AoResolution>& resolutions) {
  const std::pair<BlurMode, const char*> blurs[] = {{BlurMode::kNone, "none"},
                                                    {BlurMode::kGaussian, "gaussian"},
                                                    {BlurMode::kBilateral, "bilateral"}};
  const std::vector<AoResolution> full_only = {AoResolution::kFull};
  std::vector<SweepSetting> out;
  auto add = [&](AoMode mode, const char* name, const std::string& params, auto&& configure) {
    for (AoResolution resolution : mode == AoMode::kRaytrace ? full_only : resolutions) {
      for (const auto& [blur, blur_name] : blurs) {
        SweepSetting setting;
        setting.mode = mode;
        setting.blur = blur;
        setting.resolution = resolution;
        configure(setting);
        setting.row.mode = name;
        setting.row.params = params;
        setting.row.blur = blur_name;
        setting.row.resolution = std::string(to_string(resolution));
        out.push_back(setting);
      }
    }
  };
  for (const std::string& mode : modes) {
    if (mode == "hbao") {
      const std::pair<int, int> grid[] = {{2, 2}, {4, 4}, {8, 6}, {8, 8}, {16, 8}, {16, 16}};
      for (const auto& entry : grid) {
        // Plain copies, not structured bindings: clang 14 (clang-tidy) cannot capture those.
        const int d = entry.first, s = entry.second;
        add(AoMode::kHbao, "hbao", std::to_string(d) + "x" + std::to_string(s),
            [d, s](SweepSetting& x) {
              x.directions = d;
              x.steps = s;
            });
      }
    } else if (mode == "ssao") {
      for (int k : {8, 16, 32, 64}) {
        add(AoMode::kSsao, "ssao", std::to_string(k), [k](SweepSetting& x) { x.samples = k; });
      }
    } else if (mode == "unsharp") {
      add(AoMode::kUnsharp, "unsharp", "-", [](SweepSetting&) {});
    } else if (mode == "raytrace") {
      for (int n : {1, 4, 16, 64}) {
        add(AoMode::kRaytrace, "raytrace", std::to_string(n) + "spp",
            [n](SweepSetting& x) { x.samples = n; });
      }
    }
  }
  return out;
}

FrameSettings apply(const FrameSettings& base, const SweepSetting& setting) {
  FrameSettings s = base;
  s.ao.mode = setting.mode;
  s.ao.hbao.directions = setting.directions;
  s.ao.hbao.steps = setting.steps;
  s.ao.ssao.samples = setting.samples;
  s.ao.raytrace_samples = setting.samples;
  s.blur.mode = setting.blur;
  s.ao.resolution = setting.resolution;
  s.outputs = FrameOutputs{};
  s.outputs.ao = true;
  return s;
}

// ---- progress ---------------------------------------------------------------------------------

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(::isatty(2) != 0) {}
  void show(const std::string& line) {
    if (!enabled_) return;
    if (tty_) {
      std::string padded = line;
      if (padded.size() < width_) padded.resize(width_, ' ');
      width_ = line.size();
      std::fprintf(stderr, "\r%s", padded.c_str());
      open_ = true;
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }
  void end_line() {
    if (open_) std::fprintf(stderr, "\n");
    open_ = false;
    width_ = 0;
  }

 private:
  bool enabled_;
  bool tty_;
  bool open_ = false;
  std::size_t width_ = 0;
};

double elapsed_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// ---- the reference ------------------------------------------------------------------------------

std::uint64_t fnv1a(const void* data, std::size_t size,
                    std::uint64_t hash = 0xCBF29CE484222325ull) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001B3ull;
  return hash;
}

std::string hex64(std::uint64_t value) {
  char buffer[20];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

// What the reference depends on: the scene (file contents, or the builtin name), the view, the
// size, the radius and the sample count.
Status reference_key(const SweepOptions& options, const LoadedScene& loaded,
                     const FrameSettings& settings, std::string& out) {
  std::string scene = loaded.label;
  if (loaded.label.rfind("builtin:", 0) != 0) {
    std::ifstream file(loaded.label, std::ios::binary);
    std::ostringstream bytes;
    bytes << file.rdbuf();
    if (!file && !file.eof()) return Status::error("'" + loaded.label + "': cannot read the scene");
    const std::string data = bytes.str();
    scene = std::filesystem::path(loaded.label).filename().string() + " fnv1a64 " +
            hex64(fnv1a(data.data(), data.size())) + " bytes " + std::to_string(data.size());
  }
  char radius[32];
  std::snprintf(radius, sizeof radius, "%.9g", static_cast<double>(settings.ao.radius));
  out = "softao sweep reference v1\nscene: " + scene + "\nsize: " + std::to_string(settings.width) +
        "x" + std::to_string(settings.height) + "\ncamera: " + settings.camera.to_flags() +
        "\nradius: " + radius + "\nsamples: " + std::to_string(options.reference_samples) + "\n";
  return {};
}

struct Reference {
  std::vector<float> ao;
  std::vector<float> depth;  // the mask: pixels with depth > 0 are compared
  bool cached = false;
  std::string path;
};

bool read_cached(const std::string& ao_path, const std::string& depth_path, int width, int height,
                 Reference& out) {
  std::error_code ignored;
  if (!std::filesystem::exists(ao_path, ignored) || !std::filesystem::exists(depth_path, ignored)) {
    return false;
  }
  int w = 0, h = 0, c = 0;
  if (!read_pfm(ao_path, out.ao, w, h, c) || w != width || h != height || c != 1) return false;
  if (!read_pfm(depth_path, out.depth, w, h, c) || w != width || h != height || c != 1) {
    return false;
  }
  return true;
}

Status make_reference(const SweepOptions& options, const LoadedScene& loaded,
                      const FrameSettings& base, Renderer& renderer, Progress& progress,
                      Reference& out) {
  std::string key;
  if (Status s = reference_key(options, loaded, base, key); !s) return s;
  const std::string stem = (std::filesystem::path(options.out_dir) /
                            ("reference-" + hex64(fnv1a(key.data(), key.size()))))
                               .string();
  const std::string ao_path = stem + ".pfm";
  const std::string depth_path = stem + "-depth.pfm";
  out.path = ao_path;
  if (read_cached(ao_path, depth_path, base.width, base.height, out)) {
    out.cached = true;
    return {};
  }
  progress.show("sweep: reference raytrace " + std::to_string(options.reference_samples) +
                " spp at " + std::to_string(base.width) + "x" + std::to_string(base.height) +
                " ...");
  FrameSettings settings = base;
  settings.ao.mode = AoMode::kRaytrace;
  settings.ao.raytrace_samples = options.reference_samples;
  settings.blur.mode = BlurMode::kNone;
  settings.outputs = FrameOutputs{};
  settings.outputs.ao = true;
  FrameResult result;
  FrameTimings timings;
  if (Status s = renderer.render(loaded.scene, settings, result, timings); !s) {
    return Status::error("reference: " + s.message());
  }
  out.ao = result.ao;
  out.depth.assign(result.gbuffer.depth.begin(), result.gbuffer.depth.end());
  if (Status s = write_pfm(ao_path, out.ao.data(), base.width, base.height, 1); !s) return s;
  if (Status s = write_pfm(depth_path, out.depth.data(), base.width, base.height, 1); !s) return s;
  return write_text_file(stem + ".txt", key);
}

// ---- one setting ----------------------------------------------------------------------------

Status render_timed(Renderer& renderer, const Scene& scene, const FrameSettings& settings,
                    FrameResult& result, FrameTimings& timings) {
  const auto start = std::chrono::steady_clock::now();
  Status status = renderer.render(scene, settings, result, timings);
  timings.frame_ms = std::max(timings.frame_ms, elapsed_ms(start));
  return status;
}

// A warm-up frame, then up to `repeat` timed frames; a setting slower than half the time limit
// counts its first frame as timed (a warm-up matters little there), and repeating stops once
// the timed frames add up to the limit.
Status run_setting(const SweepOptions& options, Renderer& renderer, const Scene& scene,
                   const FrameSettings& settings, const Reference& reference, SweepRow& row) {
  const double limit_ms = options.max_seconds * 1000.0;
  FrameResult result;
  std::vector<FrameTimings> frames;
  FrameTimings timings;
  if (Status s = render_timed(renderer, scene, settings, result, timings); !s) return s;
  if (timings.frame_ms > limit_ms / 2) frames.push_back(timings);
  double total_ms = frames.empty() ? 0.0 : timings.frame_ms;
  while (static_cast<int>(frames.size()) < options.repeat &&
         (frames.empty() || total_ms < limit_ms)) {
    if (Status s = render_timed(renderer, scene, settings, result, timings); !s) return s;
    frames.push_back(timings);
    total_ms += timings.frame_ms;
  }
  std::vector<double> ao, ao_pass, blur, frame;
  for (const FrameTimings& t : frames) {
    ao.push_back(t.ao_ms + t.blur_ms);
    ao_pass.push_back(t.ao_ms);
    blur.push_back(t.blur_ms);
    frame.push_back(t.frame_ms);
  }
  row.ao_ms = median(ao);
  row.ao_pass_ms = median(ao_pass);
  row.blur_ms = median(blur);
  row.frame_ms = median(frame);
  row.frames = static_cast<int>(frames.size());
  return compute_error_metrics(reference.ao, result.ao, settings.width, settings.height,
                               reference.depth, row.error);
}

// ---- report ----------------------------------------------------------------------------------

void print_summary(const std::vector<SweepRow>& rows) {
  std::vector<const SweepRow*> front;
  for (const SweepRow& row : rows) {
    if (row.pareto) front.push_back(&row);
  }
  std::sort(front.begin(), front.end(),
            [](const SweepRow* a, const SweepRow* b) { return a->ao_ms < b->ao_ms; });
  std::printf("Pareto front (AO + blur time, MAE):\n");
  for (const SweepRow* row : front) {
    std::printf("  %10.3f ms  MAE %.4f  SSIM %.3f  %s\n", row->ao_ms, row->error.mae,
                row->error.ssim, row->label().c_str());
  }
  for (double budget : kBudgetsMs) {
    const std::optional<std::size_t> best = best_within_budget(rows, budget);
    if (best) {
      const SweepRow& row = rows[*best];
      std::printf("best within %2.0f ms: %s (AO %.3f ms, MAE %.4f, RMSE %.4f, SSIM %.3f)\n", budget,
                  row.label().c_str(), row.ao_ms, row.error.mae, row.error.rmse, row.error.ssim);
    } else {
      std::printf("best within %2.0f ms: none (no setting is that fast here)\n", budget);
    }
  }
}

Status write_results(const SweepOptions& options, const std::vector<SweepRow>& rows,
                     const PlotText& text, std::vector<std::string>& written) {
  const std::filesystem::path dir(options.out_dir);
  const std::string csv = (dir / "sweep.csv").string();
  const std::string svg = (dir / "sweep.svg").string();
  const std::string png = (dir / "sweep.png").string();
  if (Status s = write_text_file(csv, sweep_csv(rows)); !s) return s;
  if (Status s = write_text_file(svg, sweep_svg(rows, text)); !s) return s;
  const std::vector<std::uint8_t> pixels = sweep_png_pixels(rows, text);
  if (Status s = write_png(png, pixels.data(), kPlotWidth, kPlotHeight, 3); !s) return s;
  written = {csv, svg, png};
  return {};
}

}  // namespace

int run_sweep(const Args& args) {
  SweepOptions options;
  if (auto error = parse(args, options)) return report_error(kExitUsage, *error);
  if (options.render.help) {
    std::cout << kSweepHelp;
    return kExitOk;
  }
  if (!raytrace_available()) {
    return report_error(kExitUsage,
                        "sweep needs the ray-traced reference, and this build has no Embree "
                        "(install libembree-dev and rebuild)");
  }
  std::error_code folder_error;
  std::filesystem::create_directories(options.out_dir, folder_error);
  if (folder_error || !std::filesystem::is_directory(options.out_dir, folder_error)) {
    return report_error(kExitUsage, "--out-dir: cannot create '" + options.out_dir + "'");
  }

  std::unique_ptr<Context> context;
  if (Status s = make_context(options.render, context); !s) {
    return report_error(kExitUsage, s.message());
  }
  LoadedScene loaded;
  if (Status s = load_scene(options.render.scene, loaded); !s) {
    return report_error(kExitUsage, s.message());
  }
  FrameSettings base;
  if (Status s = make_frame_settings(options.render, loaded, base); !s) {
    return report_error(kExitUsage, s.message());
  }

  Progress progress(!options.quiet);
  Renderer renderer(*context);
  std::unique_ptr<RayTracedAo> raytracer;
  if (Status s = make_raytracer(*context, raytracer); !s) {
    return report_error(kExitFailure, s.message());
  }
  progress.show("sweep: preparing the ray tracer (BVH) ...");
  if (Status s = raytracer->prepare(loaded.scene); !s) {
    return report_error(kExitFailure, s.message());
  }
  renderer.set_ray_traced_ao(raytracer.get());

  const auto reference_start = std::chrono::steady_clock::now();
  Reference reference;
  if (Status s = make_reference(options, loaded, base, renderer, progress, reference); !s) {
    progress.end_line();
    return report_error(kExitFailure, s.message());
  }
  const double reference_seconds = elapsed_ms(reference_start) / 1000.0;

  const std::vector<SweepSetting> settings = make_settings(options.modes, options.resolutions);
  std::vector<SweepRow> rows;
  for (std::size_t i = 0; i < settings.size(); ++i) {
    SweepRow row = settings[i].row;
    progress.show("sweep: " + std::to_string(i + 1) + "/" + std::to_string(settings.size()) + " " +
                  row.label());
    if (Status s =
            run_setting(options, renderer, loaded.scene, apply(base, settings[i]), reference, row);
        !s) {
      progress.end_line();
      return report_error(kExitFailure, row.label() + ": " + s.message());
    }
    rows.push_back(row);
  }
  progress.end_line();
  mark_pareto_front(rows);

  char subtitle[256];
  std::snprintf(
      subtitle, sizeof subtitle,
      "reference: raytrace %d spp, radius %.4g; %d threads, %s; median of up to %d frames",
      options.reference_samples, static_cast<double>(base.ao.radius), context->threads(),
      std::string(to_string(context->simd())).c_str(), options.repeat);
  const PlotText text{
      loaded.label + " " + std::to_string(base.width) + "x" + std::to_string(base.height),
      subtitle};
  std::vector<std::string> written;
  if (Status s = write_results(options, rows, text, written); !s) {
    return report_error(kExitFailure, s.message());
  }

  std::printf("sweep: %s, %zu settings; reference %s (%s, %.1f s)\n", text.title.c_str(),
              rows.size(), reference.path.c_str(), reference.cached ? "cached" : "rendered",
              reference_seconds);
  std::printf("wrote %s, %s, %s\n", written[0].c_str(), written[1].c_str(), written[2].c_str());
  print_summary(rows);
  return kExitOk;
}

}  // namespace softao::cli
