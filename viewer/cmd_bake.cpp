// softao bake SCENE --out baked.glb [--samples N] [--radius R] [--threads N]
//
// Bakes ray-traced per-vertex AO for every vertex of every instance and writes a GLB with one
// world-space mesh per instance (COLOR_0 = (ao, ao, ao, 1) and `_AO` = ao). `softao render
// baked.glb --ao baked` shows it.
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "options.hpp"
#include "render_setup.hpp"
#include "softao/gltf_writer.hpp"

#ifdef SOFTAO_HAVE_EMBREE
#include "softao/vertex_ao.hpp"
#endif

namespace softao::cli {
namespace {

constexpr int kDefaultBakeSamples = 256;

constexpr const char* kBakeHelp =
    "usage: softao bake SCENE --out baked.glb [--samples N] [--radius R] [--threads N]\n\n"
    "Ray-traces ambient occlusion at every vertex of every drawn instance (cosine-weighted\n"
    "hemisphere about the area-weighted vertex normal, occluders within R) and writes a .glb\n"
    "with one world-space mesh per instance, the AO as COLOR_0 (ao, ao, ao, 1) and as the\n"
    "attribute _AO. Show it with: softao render baked.glb --ao baked\n\n"
    "  -o, --out FILE   the .glb to write (required)\n"
    "  --samples N      rays per vertex, [1, 65536] [default: 256]\n"
    "  --radius R       AO radius in world units [default: 0.02 x bounds diagonal]\n"
    "  --threads N      compute threads, the calling thread included [default: hardware]\n"
    "  -q, --quiet      no progress line\n";

struct BakeOptions {
  RenderOptions render;  // scene, --radius, --threads, --simd
  std::string out;
  int samples = kDefaultBakeSamples;
  bool quiet = false;
};

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::optional<std::string> parse_samples(const std::string& text, int& out) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (...) {
    used = 0;
  }
  if (used != text.size() || text.empty() || value < 1 || value > 65536) {
    return "--samples: '" + text + "' is not an integer in [1, 65536]";
  }
  out = static_cast<int>(value);
  return std::nullopt;
}

std::optional<std::string> parse(const Args& args, BakeOptions& options) {
  bool scene_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const FlagToken token = split_flag(arg);
    if (token.name == "--help" || token.name == "-h") {
      options.render.help = true;
    } else if (token.name == "--quiet" || token.name == "-q") {
      options.quiet = true;
    } else if (token.name == "--out" || token.name == "-o") {
      if (auto error = take_flag_value(args, i, token, options.out)) return error;
    } else if (token.name == "--samples") {
      std::string value;
      if (auto error = take_flag_value(args, i, token, value)) return error;
      if (auto error = parse_samples(value, options.samples)) return error;
    } else if (token.name == "--radius" || token.name == "--threads" || token.name == "--simd") {
      std::optional<ParseError> error;
      consume_render_flag(args, i, options.render, error);
      if (error) return error->message;
      --i;  // consume_render_flag moved past the value already
    } else if (arg.size() > 1 && arg[0] == '-') {
      return "bake: unknown option '" + std::string(token.name) + "' (see softao bake --help)";
    } else {
      if (scene_given) return "'" + arg + "': only one SCENE may be given";
      options.render.scene = arg;
      scene_given = true;
    }
  }
  if (options.render.help) return std::nullopt;
  if (!scene_given) return std::string("bake: no SCENE given (see softao bake --help)");
  if (options.out.empty()) return std::string("bake: --out FILE.glb is required");
  if (!lower(options.out).ends_with(".glb")) {
    return "--out: '" + options.out + "' does not end in .glb";
  }
  const std::filesystem::path folder = std::filesystem::path(options.out).parent_path();
  std::error_code ignored;
  if (!folder.empty() && !std::filesystem::is_directory(folder, ignored)) {
    return "--out: folder '" + folder.string() + "' does not exist";
  }
  if (auto error = finish_render_options(options.render)) return error->message;
  return std::nullopt;
}

#ifdef SOFTAO_HAVE_EMBREE
// "bake: 41% (12288/30000 vertices)" on one line, redrawn on a terminal, at most ~10 per second.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), tty_(::isatty(2) != 0) {}
  void update(std::uint64_t done, std::uint64_t total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(tty_ ? 100 : 2000)) return;
    last_ = now;
    const double percent =
        total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
    std::fprintf(stderr, "%sbake: %3.0f%% (%llu/%llu vertices)%s", tty_ ? "\r" : "", percent,
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                 tty_ ? "" : "\n");
    printed_ = true;
  }
  void finish() {
    if (printed_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  bool tty_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point last_{};
};
#endif

}  // namespace

int run_bake(const Args& args) {
  BakeOptions options;
  if (auto error = parse(args, options)) return report_error(kExitUsage, *error);
  if (options.render.help) {
    std::cout << kBakeHelp;
    return kExitOk;
  }
#ifndef SOFTAO_HAVE_EMBREE
  return report_error(kExitUsage,
                      "bake needs Embree to ray-trace the AO; this build has none (install "
                      "libembree-dev and rebuild)");
#else
  std::unique_ptr<Context> context;
  if (Status s = make_context(options.render, context); !s) {
    return report_error(kExitUsage, s.message());
  }
  LoadedScene loaded;
  if (Status s = load_scene(options.render.scene, loaded); !s) {
    return report_error(kExitUsage, s.message());
  }
  BakeSettings settings;
  settings.radius = options.render.radius ? *options.render.radius : default_radius(loaded.bounds);
  settings.samples = options.samples;

  const auto start = std::chrono::steady_clock::now();
  ProgressLine progress(!options.quiet);
  Scene baked;
  BakeInfo info;
  const Status status = bake_vertex_ao(
      *context, loaded.scene, settings,
      [&](std::uint64_t done, std::uint64_t total) { progress.update(done, total); }, baked, &info);
  progress.finish();
  if (!status) return report_error(kExitFailure, status.message());
  if (Status s = write_glb(options.out, baked); !s) return report_error(kExitFailure, s.message());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: baked %zu instances, %llu vertices x %d rays (radius %g) in %.2f s -> %s\n",
              loaded.label.c_str(), baked.instances.size(),
              static_cast<unsigned long long>(info.vertices), settings.samples,
              static_cast<double>(settings.radius), seconds, options.out.c_str());
  return kExitOk;
#endif
}

}  // namespace softao::cli
