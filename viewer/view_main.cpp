// softao view [SCENE] [render flags] [--frames N] [--screenshot FILE] — the renderer live in an
// SDL2 window. The render flags are the start state; keys and the mouse change it from there.
// Idle while nothing changes: the loop blocks in SDL_WaitEvent and renders only after input.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "raytrace_hook.hpp"
#include "render_setup.hpp"
#include "softao/image.hpp"
#include "view_camera.hpp"
#include "view_overlay.hpp"
#include "view_state.hpp"
#include "view_window.hpp"

namespace softao::cli {
namespace {

using view::Action;
using view::Change;
using view::DisplayBuffer;
using view::InputEvent;
using view::RgbImage;

constexpr int kMaxFrames = 1000000;
constexpr double kOrbitRadiansPerPixel = 0.008;
constexpr double kZoomPerNotch = 0.85;       // distance factor per wheel notch towards the scene
constexpr double kFlyStepOfDiagonal = 0.02;  // one fly key press, as a share of the scene size
constexpr double kFlyShiftFactor = 5.0;

struct ViewOptions {
  RenderOptions render;
  std::optional<int> frames;  // headless: render this many frames, then exit
  std::string screenshot;     // the last frame is saved here on exit
  std::string keys;           // headless: one simulated key press before each frame (tests)
};

void print_view_help() {
  std::cout
      << "usage: softao view [SCENE] [render flags] [--frames N] [--screenshot FILE]\n\n"
         "Opens a window and renders SCENE live with the `softao render` pipeline. Every\n"
         "render flag sets the start state (--size is the initial window size).\n\n"
         "view options:\n"
         "  --frames N                render N frames (processing events), then exit\n"
         "  --screenshot FILE         save the last frame (.ppm or .png, no overlay) on exit\n"
         "  --keys KEYS               with --frames: press KEYS[i] before frame i (testing)\n\n"
         "controls:\n";
  for (const std::string& line : view::help_lines()) std::cout << "  " << line << "\n";
  std::cout << "\nrender flags:\n"
            << render_flags_help()
            << "\n-o, --ao-out, --depth-out, --normal-out and --stats-json are for `softao render`;"
               " view saves with --screenshot or P.\n"
               "exit status: 0 success, 2 bad usage or input, 1 no display or internal failure.\n";
}

std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

bool is_png(const std::string& path) {
  return lower_extension(path) == ".png";
}

std::optional<ParseError> check_screenshot(const std::string& path) {
  const std::string extension = lower_extension(path);
  if (extension != ".ppm" && extension != ".png") {
    return ParseError{"--screenshot: '" + path + "' does not end in .ppm or .png"};
  }
  std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) folder = ".";
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    return ParseError{"--screenshot: '" + path + "' cannot be written: folder '" + folder.string() +
                      "' does not exist"};
  }
  return std::nullopt;
}

// The render output flags have no meaning in an interactive session.
std::optional<ParseError> refuse_render_outputs(const RenderOptions& options) {
  const std::pair<const char*, const std::string*> outputs[] = {
      {"-o", &options.out},
      {"--ao-out", &options.ao_out},
      {"--depth-out", &options.depth_out},
      {"--normal-out", &options.normal_out},
      {"--stats-json", &options.stats_json}};
  for (const auto& [flag, path] : outputs) {
    if (!path->empty()) {
      return ParseError{std::string(flag) + ": '" + *path +
                        "' is a `softao render` output; view saves with --screenshot FILE"};
    }
  }
  return std::nullopt;
}

std::optional<ParseError> parse_view_value(const Args& args, std::size_t& index, ViewOptions& out) {
  const FlagToken token = split_flag(args[index]);
  std::string value;
  if (token.value) {
    value = std::string(*token.value);
    index += 1;
  } else if (index + 1 < args.size()) {
    value = args[index + 1];
    index += 2;
  } else {
    index += 1;
    return ParseError{std::string(token.name) + ": missing value " +
                      (token.name == "--frames" ? "N"
                       : token.name == "--keys" ? "KEYS"
                                                : "FILE")};
  }
  if (token.name == "--keys") {
    out.keys = value;
    return std::nullopt;
  }
  if (token.name == "--screenshot") {
    if (value.empty()) return ParseError{"--screenshot: '' is not a file name"};
    out.screenshot = value;
    return std::nullopt;
  }
  char* end = nullptr;
  const long frames = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || frames < 1 || frames > kMaxFrames) {
    return ParseError{"--frames: '" + value + "' is not an integer in [1, " +
                      std::to_string(kMaxFrames) + "]"};
  }
  out.frames = static_cast<int>(frames);
  return std::nullopt;
}

std::optional<ParseError> parse_view_options(const Args& args, ViewOptions& out) {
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
      const std::string_view name = split_flag(arg).name;
      if (name == "--frames" || name == "--screenshot" || name == "--keys") {
        if (auto error = parse_view_value(args, index, out)) return error;
        continue;
      }
      std::optional<ParseError> error;
      if (!consume_render_flag(args, index, out.render, error)) {
        return ParseError{"unknown option '" + std::string(name) + "' (see softao view --help)"};
      }
      if (error) return error;
      continue;
    }
    if (scene_given) {
      return ParseError{"'" + arg + "': only one SCENE may be given (the first was '" +
                        out.render.scene + "')"};
    }
    out.render.scene = arg;
    scene_given = true;
    ++index;
  }
  if (out.render.help || out.render.list_builtins) return std::nullopt;
  if (auto error = finish_render_options(out.render)) return error;
  if (auto error = refuse_render_outputs(out.render)) return error;
  if (!out.keys.empty() && !out.frames) return ParseError{"--keys: needs --frames N"};
  if (!out.screenshot.empty()) return check_screenshot(out.screenshot);
  return std::nullopt;
}

double elapsed_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

void gray_to_rgb(const std::vector<std::uint8_t>& gray, RgbImage& image) {
  image.pixels.resize(gray.size() * 3);
  for (std::size_t i = 0; i < gray.size(); ++i) {
    image.pixels[3 * i + 0] = image.pixels[3 * i + 1] = image.pixels[3 * i + 2] = gray[i];
  }
}

// A name in the current folder that does not exist yet: softao-YYYYMMDD-HHMMSS[-N].png
std::string timestamped_screenshot_name() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  std::string name = std::string("softao-") + stamp + ".png";
  std::error_code error;
  for (int n = 2; std::filesystem::exists(name, error); ++n) {
    name = std::string("softao-") + stamp + "-" + std::to_string(n) + ".png";
  }
  return name;
}

class Viewer {
 public:
  Viewer(const ViewOptions& options, LoadedScene& loaded, Context& context,
         const FrameSettings& settings)
      : options_(options), loaded_(loaded), context_(context), renderer_(context) {
    state_.settings = settings;
    state_.start_camera = settings.camera;
    state_.raytrace_available = raytrace_available();
    if (options.render.ao == AoMode::kRaytrace) {
      state_.raytrace_key_samples = settings.ao.raytrace_samples;
    }
    const Bounds& bounds = loaded.bounds;
    scene_size_ = bounds.empty ? 2.0 * std::sqrt(3.0) : 2.0 * bounds.half_diagonal();
    if (!(scene_size_ > 0.0)) scene_size_ = 1.0;
  }

  // Opens the window and runs until quit (or the --frames count). Returns the exit status.
  int run() {
    const FrameSettings& s = state_.settings;
    if (Status st = view::Window::open(title(), s.width, s.height, window_); !st) {
      return report_error(kExitFailure, st.message());
    }
    const int status = options_.frames ? run_frames(*options_.frames) : run_interactive();
    if (status != kExitOk) return status;
    if (!options_.screenshot.empty()) {
      if (Status st = save_image(options_.screenshot); !st) {
        return report_error(kExitFailure, "--screenshot: " + st.message());
      }
    }
    return kExitOk;
  }

 private:
  std::string title() const { return "softao view - " + loaded_.label; }

  // Headless use: every frame is rendered at --size, whatever the window became.
  int run_frames(int frames) {
    std::vector<InputEvent> events;
    for (int frame = 0; frame < frames; ++frame) {
      events.clear();
      window_->poll_events(events);
      if (static_cast<std::size_t>(frame) < options_.keys.size()) {
        InputEvent key;
        key.type = InputEvent::Type::kKey;
        key.key = static_cast<unsigned char>(options_.keys[static_cast<std::size_t>(frame)]);
        events.push_back(key);
      }
      if (!handle_events(events, /*follow_resize=*/false)) break;
      if (Status st = render_and_present(); !st) return report_error(kExitFailure, st.message());
    }
    return kExitOk;
  }

  int run_interactive() {
    // A window manager may not grant the asked size; render what is on screen.
    int width = 0;
    int height = 0;
    window_->drawable_size(width, height);
    if (width > 0 && height > 0) resize(width, height);
    if (Status st = render_and_present(); !st) return report_error(kExitFailure, st.message());
    std::vector<InputEvent> events;
    while (true) {
      events.clear();
      window_->wait_events(events);  // blocks: no busy loop while nothing changes
      if (!handle_events(events, /*follow_resize=*/true)) break;
      Status st;
      if (needs_render_) {
        st = render_and_present();
      } else if (needs_present_) {
        st = present();
      }
      if (!st) return report_error(kExitFailure, st.message());
    }
    return kExitOk;
  }

  // Applies a batch of events; false when the viewer should quit.
  bool handle_events(const std::vector<InputEvent>& events, bool follow_resize) {
    for (const InputEvent& event : events) {
      switch (event.type) {
        case InputEvent::Type::kQuit:
          return false;
        case InputEvent::Type::kKey:
          if (!handle_key(event)) return false;
          break;
        case InputEvent::Type::kDrag:
          if (event.pan) {
            move_camera(
                [&](Camera& c) { view::pan(c, event.dx, event.dy, state_.settings.height); });
          } else {
            move_camera([&](Camera& c) {
              view::orbit(c, -event.dx * kOrbitRadiansPerPixel, event.dy * kOrbitRadiansPerPixel);
            });
          }
          break;
        case InputEvent::Type::kWheel:
          move_camera([&](Camera& c) {
            view::dolly(c, std::pow(kZoomPerNotch, event.wheel), scene_size_ * 1e-4);
          });
          break;
        case InputEvent::Type::kResize:
          if (follow_resize) resize(event.width, event.height);
          break;
        case InputEvent::Type::kExposed:
          needs_present_ = true;
          break;
      }
    }
    return true;
  }

  bool handle_key(const InputEvent& event) {
    const Action action = view::action_for_key(event.key, event.ctrl);
    const double step = scene_size_ * kFlyStepOfDiagonal * (event.shift ? kFlyShiftFactor : 1.0);
    switch (action) {
      case Action::kQuit:
        return false;
      case Action::kScreenshot:
        screenshot_key();
        return true;
      case Action::kPrintCamera:
        std::cout << view::render_command_line(state_, loaded_.label) << std::endl;
        return true;
      case Action::kResetCamera:
        move_camera([&](Camera& c) { c = state_.start_camera; }, /*refit=*/false);
        return true;
      case Action::kFlyForward:
        move_camera([&](Camera& c) { view::fly(c, step, 0, 0); });
        return true;
      case Action::kFlyBack:
        move_camera([&](Camera& c) { view::fly(c, -step, 0, 0); });
        return true;
      case Action::kFlyLeft:
        move_camera([&](Camera& c) { view::fly(c, 0, -step, 0); });
        return true;
      case Action::kFlyRight:
        move_camera([&](Camera& c) { view::fly(c, 0, step, 0); });
        return true;
      case Action::kFlyUp:
        move_camera([&](Camera& c) { view::fly(c, 0, 0, step); });
        return true;
      case Action::kFlyDown:
        move_camera([&](Camera& c) { view::fly(c, 0, 0, -step); });
        return true;
      default:
        break;
    }
    const AoMode before = state_.settings.ao.mode;
    const Change change = view::apply_setting_action(state_, action);
    const AoMode after = state_.settings.ao.mode;
    if (change == Change::kFrame && after != before && needs_hook(after)) {
      if (Status st = ensure_hook(after); !st) {
        state_.settings.ao.mode = before;
        state_.message = st.message();
        std::cerr << "softao: " << st.message() << "\n";
        needs_present_ = true;
        return true;
      }
    }
    if (change == Change::kFrame) needs_render_ = true;
    if (change == Change::kOverlay) needs_present_ = true;
    return true;
  }

  // Changes the camera, refits the clip planes as `softao render` would for the new eye
  // (keeping an explicit --near / --far), and undoes a move that left no valid view.
  template <typename Move>
  void move_camera(Move move, bool refit = true) {
    const Camera before = state_.settings.camera;
    Camera& camera = state_.settings.camera;
    move(camera);
    Status st = camera.validate();
    if (st && refit) {
      st = view::refit_clip_planes(loaded_.scene, loaded_.bounds, options_.render.camera,
                                   state_.settings.width, state_.settings.height, camera);
    }
    if (!st) {
      camera = before;
      return;
    }
    needs_render_ = true;
  }

  void resize(int width, int height) {
    FrameSettings& s = state_.settings;
    if (width <= 0 || height <= 0 || (width == s.width && height == s.height)) return;
    s.width = width;
    s.height = height;
    needs_render_ = true;
  }

  static bool needs_hook(AoMode mode) {
    return mode == AoMode::kRaytrace || mode == AoMode::kBaked;
  }

  // The RayTracedAo behind `mode` (Embree rays or the baked per-vertex AO), created and
  // prepared on first use and handed to the renderer.
  Status ensure_hook(AoMode mode) {
    const bool baked = mode == AoMode::kBaked;
    std::unique_ptr<RayTracedAo>& hook = baked ? baked_ : raytracer_;
    if (!hook) {
      std::unique_ptr<RayTracedAo> created;
      if (Status st = baked ? make_baked_ao(context_, created) : make_raytracer(context_, created);
          !st) {
        return st;
      }
      if (Status st = created->prepare(loaded_.scene); !st) {
        return baked ? st : Status::error("--ao raytrace: " + st.message());
      }
      hook = std::move(created);
    }
    renderer_.set_ray_traced_ao(hook.get());
    return {};
  }

  Status render_and_present() {
    if (Status st = render(); !st) return st;
    return present();
  }

  // One library frame into the displayed buffer; frame_ms is the wall time of the call, as
  // in `softao render`.
  Status render() {
    needs_render_ = false;
    FrameSettings& s = state_.settings;
    if (needs_hook(s.ao.mode)) {
      if (Status st = ensure_hook(s.ao.mode); !st) return st;
    }
    s.outputs = view::outputs_for(state_.display);
    display_.width = s.width;
    display_.height = s.height;
    display_.pixels.resize(static_cast<std::size_t>(s.width) * s.height * 3);
    ImageView<std::uint8_t> target;
    if (state_.display == DisplayBuffer::kShaded) {
      target = {display_.pixels.data(), s.width, s.height, static_cast<std::size_t>(3 * s.width)};
    }
    const auto start = std::chrono::steady_clock::now();
    if (Status st = renderer_.render(loaded_.scene, s, result_, timings_, target); !st) return st;
    timings_.frame_ms = std::max(timings_.frame_ms, elapsed_ms(start));
    ++frames_rendered_;
    switch (state_.display) {
      case DisplayBuffer::kShaded:
        break;
      case DisplayBuffer::kAo:
        gray_to_rgb(ao_to_gray8(result_.ao), display_);
        break;
      case DisplayBuffer::kDepth:
        gray_to_rgb(depth_to_gray8(result_.gbuffer.depth), display_);
        break;
      case DisplayBuffer::kNormals:
        display_.pixels = normals_to_rgb8(result_.gbuffer);
        break;
    }
    return {};
  }

  // The displayed buffer plus the overlay, uploaded; the clean buffer is kept for screenshots.
  Status present() {
    needs_present_ = false;
    const auto start = std::chrono::steady_clock::now();
    upload_ = display_;
    if (state_.show_overlay) draw_overlay(upload_);
    Status st = window_->present(upload_);
    present_ms_ = elapsed_ms(start);
    return st;
  }

  std::vector<std::string> stats_lines() const {
    const FrameSettings& s = state_.settings;
    const FrameTimings& t = timings_;
    const double total_ms = t.frame_ms + present_ms_;
    std::vector<std::string> lines = {
        loaded_.label + "  " + std::to_string(s.width) + "x" + std::to_string(s.height) + "  [" +
            std::string(view::to_string(state_.display)) + "]",
        "raster " + fixed(t.raster_ms, 2) + "  ao " + fixed(t.ao_ms, 2) + "  blur " +
            fixed(t.blur_ms, 2) + "  shade " + fixed(t.shade_ms, 2) + " ms",
        "frame " + fixed(t.frame_ms, 2) + " ms  present " + fixed(present_ms_, 2) + " ms  " +
            fixed(total_ms > 0.0 ? 1000.0 / total_ms : 0.0, 1) + " fps",
        "ao " + std::string(to_string(s.ao.mode)) + "  r " +
            fixed(static_cast<double>(s.ao.radius), 4) + "  dirs " +
            std::to_string(s.ao.hbao.directions) + "  steps " + std::to_string(s.ao.hbao.steps) +
            "  samples " +
            std::to_string(s.ao.mode == AoMode::kRaytrace ? s.ao.raytrace_samples
                                                          : s.ao.ssao.samples),
        "blur " + std::string(to_string(s.blur.mode)) + " " + std::to_string(s.blur.radius) + "  " +
            std::to_string(context_.threads()) + " threads " +
            std::string(to_string(context_.simd())) + "  H help",
    };
    if (!state_.message.empty()) lines.push_back(state_.message);
    return lines;
  }

  void draw_overlay(RgbImage& image) const {
    view::TextStyle style;
    style.scale = view::overlay_scale(image.width);
    const int margin = 4 * style.scale;
    const std::vector<std::string> stats = stats_lines();
    view::draw_text_block(image, margin, margin, stats, style);
    if (state_.show_help) {
      const int y =
          margin + static_cast<int>(stats.size() + 1) * view::text_cell_height(style.scale);
      view::draw_text_block(image, margin, y, view::help_lines(), style);
    }
  }

  Status save_image(const std::string& path) const {
    if (frames_rendered_ == 0) return Status::error("no frame was rendered");
    return is_png(path)
               ? write_png(path, display_.pixels.data(), display_.width, display_.height, 3)
               : write_ppm(path, display_.pixels.data(), display_.width, display_.height);
  }

  void screenshot_key() {
    const std::string name = timestamped_screenshot_name();
    if (Status st = save_image(name); !st) {
      state_.message = "screenshot failed: " + st.message();
      std::cerr << "softao: " << state_.message << "\n";
    } else {
      state_.message = "saved " + name;
      std::cout << state_.message << std::endl;
    }
    needs_present_ = true;
  }

  const ViewOptions& options_;
  LoadedScene& loaded_;
  Context& context_;
  Renderer renderer_;
  std::unique_ptr<RayTracedAo> raytracer_;  // --ao raytrace
  std::unique_ptr<RayTracedAo> baked_;      // --ao baked
  std::unique_ptr<view::Window> window_;
  view::ViewState state_;
  double scene_size_ = 1.0;

  FrameResult result_;
  FrameTimings timings_;
  RgbImage display_;  // the clean displayed buffer (what screenshots save)
  RgbImage upload_;   // display_ plus the overlay
  double present_ms_ = 0.0;
  long frames_rendered_ = 0;
  bool needs_render_ = false;
  bool needs_present_ = false;
};

}  // namespace

int run_view(const Args& args) {
  ViewOptions options;
  if (auto error = parse_view_options(args, options)) {
    return report_error(kExitUsage, error->message);
  }
  if (options.render.help) {
    print_view_help();
    return kExitOk;
  }
  if (options.render.list_builtins) {
    for (const auto& [name, description] : builtin_scene_list()) {
      std::string label = "builtin:" + name;
      if (label.size() < 20) label.resize(20, ' ');
      std::cout << label << " " << description << "\n";
    }
    return kExitOk;
  }
  if (options.render.ao == AoMode::kRaytrace && !raytrace_available()) {
    return report_error(kExitUsage, raytrace_unavailable_reason());
  }
  if (options.render.ao == AoMode::kBaked && !raytrace_available()) {
    return report_error(kExitUsage, baked_unavailable_reason());
  }
  std::unique_ptr<Context> context;
  if (Status s = make_context(options.render, context); !s) {
    return report_error(kExitUsage, s.message());
  }
  LoadedScene loaded;
  if (Status s = load_scene(options.render.scene, loaded); !s) {
    return report_error(kExitUsage, s.message());
  }
  FrameSettings settings;
  if (Status s = make_frame_settings(options.render, loaded, settings); !s) {
    return report_error(kExitUsage, s.message());
  }
  Viewer viewer(options, loaded, *context, settings);
  return viewer.run();
}

}  // namespace softao::cli
