// softao view: the window-free parts (font, overlay, camera motion, key bindings, the printed
// `softao render` line), and the real viewer under Xvfb (tag [.xvfb]: hidden from a plain run,
// registered as ctest test_view_xvfb): its --frames --screenshot image must be byte-identical
// to `softao render -o` of the same flags.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "options.hpp"
#include "render_setup.hpp"
#include "test_util.hpp"
#include "view_camera.hpp"
#include "view_font.hpp"
#include "view_overlay.hpp"
#include "view_state.hpp"

namespace {

using namespace softao;
using namespace softao::view;
using softao::test::temp_path;

// --- font and overlay -----------------------------------------------------------------------

TEST_CASE("font: every printable glyph is drawn, distinct and within 5x7", "[view]") {
  std::set<Glyph> seen;
  for (int code = kFirstGlyph; code <= kLastGlyph; ++code) {
    const Glyph& glyph = glyph_for(static_cast<char>(code));
    int lit = 0;
    for (const std::uint8_t column : glyph) {
      CHECK((column & 0x80) == 0);  // row 7 is never used
      for (int row = 0; row < kGlyphHeight; ++row) lit += (column >> row) & 1;
    }
    INFO("character " << code << " '" << static_cast<char>(code) << "'");
    if (code == ' ') {
      CHECK(lit == 0);
    } else {
      CHECK(lit > 0);
      CHECK(seen.insert(glyph).second);  // no two characters look the same
    }
  }
  CHECK(&glyph_for('\n') == &glyph_for('?'));
}

TEST_CASE("overlay: text pixels follow the glyph bits, clipped to the image", "[view]") {
  RgbImage image;
  image.width = 40;
  image.height = 20;
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height * 3, 100);
  TextStyle style;
  style.backdrop = 0.5f;
  draw_text_block(image, 5, 5, {"A"}, style);
  const Glyph& a = glyph_for('A');
  for (int row = 0; row < kGlyphHeight; ++row) {
    for (int column = 0; column < kGlyphWidth; ++column) {
      const std::size_t at = (static_cast<std::size_t>(5 + row) * image.width + 5 + column) * 3;
      CHECK(image.pixels[at] == (glyph_pixel(a, column, row) ? 255 : 50));
    }
  }
  // Outside the backdrop box nothing changed.
  CHECK(image.pixels[0] == 100);
  CHECK(image.pixels[(static_cast<std::size_t>(19) * image.width + 39) * 3] == 100);

  SECTION("scaled text fills scale x scale squares") {
    RgbImage big = image;
    big.pixels.assign(big.pixels.size(), 0);
    style.scale = 2;
    draw_text_block(big, 4, 4, {"|"}, style);
    // '|' is column 2 lit in every row: pixels x 8..9, y 4..17.
    for (int y = 4; y < 4 + 14; ++y) {
      for (int x = 8; x < 10; ++x) {
        CHECK(big.pixels[(static_cast<std::size_t>(y) * big.width + x) * 3] == 255);
      }
    }
    CHECK(big.pixels[(static_cast<std::size_t>(4) * big.width + 7) * 3] == 0);
  }
  SECTION("text running off the edges is clipped without touching memory outside") {
    RgbImage small;
    small.width = 7;
    small.height = 5;
    small.pixels.assign(static_cast<std::size_t>(7 * 5 * 3), 10);
    draw_text_block(small, -3, 2, {"WWWWWWWW", "line two", "three"}, style);
    CHECK(small.pixels.size() == 7 * 5 * 3);
  }
}

TEST_CASE("overlay: block width and scale", "[view]") {
  CHECK(text_block_width({"ab", "abcd", ""}, 1) == 4 * text_cell_width(1));
  CHECK(text_cell_width(2) == 2 * text_cell_width(1));
  CHECK(overlay_scale(640) == 1);
  CHECK(overlay_scale(1920) == 2);
}

// --- camera motion --------------------------------------------------------------------------

Camera test_camera() {
  Camera camera;
  camera.eye = {3.0, 2.0, 5.0};
  camera.target = {0.5, 0.0, -1.0};
  camera.up = {0.0, 1.0, 0.0};
  camera.fov_y_deg = 50.0;
  return camera;
}

void check_close(const glm::dvec3& a, const glm::dvec3& b, double tolerance = 1e-9) {
  INFO("(" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", " << b.y << ", " << b.z
           << ")");
  CHECK(glm::length(a - b) <= tolerance);
}

TEST_CASE("camera: orbit turns the eye around the target at a fixed distance", "[view]") {
  Camera camera = test_camera();
  const double distance = target_distance(camera);
  const glm::dvec3 target = camera.target;

  orbit(camera, 0.7, 0.2);
  CHECK(target_distance(camera) == Approx(distance));
  check_close(camera.target, target, 0.0);
  CHECK(camera.validate().ok());

  SECTION("yaw by a full turn returns to the start") {
    Camera round = test_camera();
    orbit(round, 2.0 * std::numbers::pi, 0.0);
    check_close(round.eye, test_camera().eye, 1e-9);
  }
  SECTION("yaw keeps the height above the target; positive yaw moves the eye to the right") {
    Camera turned = test_camera();
    const CameraBasis before = camera_basis(turned);
    orbit(turned, 0.1, 0.0);
    CHECK(turned.eye.y == Approx(test_camera().eye.y));
    CHECK(glm::dot(turned.eye - test_camera().eye, before.right) > 0.0);
  }
  SECTION("positive pitch raises the eye") {
    Camera raised = test_camera();
    orbit(raised, 0.0, 0.3);
    CHECK(raised.eye.y > test_camera().eye.y);
  }
  SECTION("pitch stops short of the poles, so the view never degenerates") {
    Camera top = test_camera();
    orbit(top, 0.0, 10.0);
    CHECK(top.validate().ok());
    const double polar =
        std::acos(glm::dot(glm::normalize(top.eye - top.target), glm::dvec3(0, 1, 0)));
    CHECK(polar == Approx(kMinPoleAngle).margin(1e-9));
    Camera bottom = test_camera();
    orbit(bottom, 0.0, -10.0);
    CHECK(bottom.validate().ok());
    CHECK(bottom.eye.y < bottom.target.y);
  }
}

TEST_CASE("camera: pan moves eye and target together, one pixel per pixel at target depth",
          "[view]") {
  Camera camera = test_camera();
  const int height = 200;
  const CameraBasis before = camera_basis(camera);
  pan(camera, 10.0, -4.0, height);
  check_close(camera.eye - test_camera().eye, camera.target - test_camera().target);
  check_close(camera_basis(camera).forward, before.forward);
  // The old target, seen from the moved camera, sits 10 px right and 4 px up of the centre.
  const double units_per_pixel = 2.0 * target_distance(camera) *
                                 std::tan(camera.fov_y_deg * std::numbers::pi / 360.0) / height;
  const glm::dvec3 old_target = test_camera().target - camera.target;
  CHECK(glm::dot(old_target, before.right) / units_per_pixel == Approx(10.0));
  CHECK(glm::dot(old_target, before.up) / units_per_pixel == Approx(4.0));
}

TEST_CASE("camera: dolly scales the distance with a floor; fly translates", "[view]") {
  Camera camera = test_camera();
  const double distance = target_distance(camera);
  dolly(camera, 0.5, 0.0);
  CHECK(target_distance(camera) == Approx(0.5 * distance));
  check_close(camera_basis(camera).forward, camera_basis(test_camera()).forward);
  dolly(camera, 1e-9, 0.25);
  CHECK(target_distance(camera) == Approx(0.25));

  Camera flying = test_camera();
  const CameraBasis basis = camera_basis(flying);
  fly(flying, 2.0, -1.0, 0.5);
  const glm::dvec3 expected = basis.forward * 2.0 - basis.right * 1.0 + glm::dvec3(0, 0.5, 0);
  check_close(flying.eye - test_camera().eye, expected);
  check_close(flying.target - test_camera().target, expected);
}

TEST_CASE("camera: clip planes refit by the framing rule, explicit planes kept", "[view]") {
  cli::LoadedScene loaded;
  REQUIRE(cli::load_scene("builtin:cornell", loaded).ok());
  Camera framed;
  REQUIRE(resolve_camera(loaded.scene, loaded.bounds, {}, 160, 120, framed).ok());

  // Refitting the start view changes nothing: same planes as `softao render` chose.
  Camera same = framed;
  REQUIRE(refit_clip_planes(loaded.scene, loaded.bounds, {}, 160, 120, same).ok());
  CHECK(same.znear == framed.znear);
  CHECK(same.zfar == framed.zfar);

  Camera closer = framed;
  dolly(closer, 0.5, 0.0);
  REQUIRE(refit_clip_planes(loaded.scene, loaded.bounds, {}, 160, 120, closer).ok());
  CHECK(closer.zfar < framed.zfar);

  CameraRequest fixed;
  fixed.znear = 0.125;
  fixed.zfar = 999.0;
  REQUIRE(refit_clip_planes(loaded.scene, loaded.bounds, fixed, 160, 120, closer).ok());
  CHECK(closer.znear == 0.125);
  CHECK(closer.zfar == 999.0);
}

// --- keys and settings ----------------------------------------------------------------------

TEST_CASE("keys: bindings are case-free; Q flies, Esc and Ctrl+Q quit", "[view]") {
  CHECK(action_for_key('1', false) == Action::kAoNone);
  CHECK(action_for_key('2', false) == Action::kAoSsao);
  CHECK(action_for_key('3', false) == Action::kAoHbao);
  CHECK(action_for_key('4', false) == Action::kAoRaytrace);
  CHECK(action_for_key('5', false) == Action::kAoUnsharp);
  CHECK(action_for_key('b', false) == Action::kCycleBlur);
  CHECK(action_for_key('B', false) == Action::kCycleBlur);
  CHECK(action_for_key('[', false) == Action::kRadiusDown);
  CHECK(action_for_key(']', false) == Action::kRadiusUp);
  CHECK(action_for_key(',', false) == Action::kDirectionsDown);
  CHECK(action_for_key('.', false) == Action::kDirectionsUp);
  CHECK(action_for_key('-', false) == Action::kStepsDown);
  CHECK(action_for_key('=', false) == Action::kStepsUp);
  CHECK(action_for_key('v', false) == Action::kCycleDisplay);
  CHECK(action_for_key('p', false) == Action::kScreenshot);
  CHECK(action_for_key('c', false) == Action::kPrintCamera);
  CHECK(action_for_key('h', false) == Action::kToggleHelp);
  CHECK(action_for_key('w', false) == Action::kFlyForward);
  CHECK(action_for_key('q', false) == Action::kFlyDown);
  CHECK(action_for_key('e', false) == Action::kFlyUp);
  CHECK(action_for_key('\x1b', false) == Action::kQuit);
  CHECK(action_for_key('q', true) == Action::kQuit);
  CHECK(action_for_key('z', false) == Action::kNone);
  CHECK(help_lines().size() >= 15);
}

ViewState start_state() {
  ViewState state;
  state.settings.width = 160;
  state.settings.height = 120;
  state.settings.ao.radius = 0.5f;
  return state;
}

TEST_CASE("keys: settings step within their ranges", "[view]") {
  ViewState state = start_state();
  FrameSettings& s = state.settings;

  CHECK(apply_setting_action(state, Action::kRadiusUp) == Change::kFrame);
  CHECK(s.ao.radius == Approx(0.5f * kRadiusStep));
  CHECK(s.ao.hbao.radius == s.ao.radius);
  CHECK(apply_setting_action(state, Action::kRadiusDown) == Change::kFrame);
  CHECK(s.ao.radius == Approx(0.5f));

  s.ao.hbao.directions = 63;
  CHECK(apply_setting_action(state, Action::kDirectionsUp) == Change::kFrame);
  CHECK(apply_setting_action(state, Action::kDirectionsUp) == Change::kNothing);
  CHECK(s.ao.hbao.directions == 64);
  s.ao.hbao.steps = 2;
  CHECK(apply_setting_action(state, Action::kStepsDown) == Change::kFrame);
  CHECK(apply_setting_action(state, Action::kStepsDown) == Change::kNothing);
  CHECK(s.ao.hbao.steps == 1);

  s.blur.mode = BlurMode::kNone;
  apply_setting_action(state, Action::kCycleBlur);
  CHECK(s.blur.mode == BlurMode::kGaussian);
  apply_setting_action(state, Action::kCycleBlur);
  CHECK(s.blur.mode == BlurMode::kBilateral);
  apply_setting_action(state, Action::kCycleBlur);
  CHECK(s.blur.mode == BlurMode::kNone);

  const std::vector<DisplayBuffer> order = {DisplayBuffer::kAo, DisplayBuffer::kDepth,
                                            DisplayBuffer::kNormals, DisplayBuffer::kShaded};
  for (const DisplayBuffer expected : order) {
    CHECK(apply_setting_action(state, Action::kCycleDisplay) == Change::kFrame);
    CHECK(state.display == expected);
  }
  CHECK(outputs_for(DisplayBuffer::kShaded).shaded);
  CHECK(outputs_for(DisplayBuffer::kAo).ao);
  CHECK(outputs_for(DisplayBuffer::kNormals).normals);

  CHECK(apply_setting_action(state, Action::kToggleHelp) == Change::kOverlay);
  CHECK(state.show_help);

  // Samples only mean something for ssao and raytrace.
  s.ao.mode = AoMode::kHbao;
  CHECK(apply_setting_action(state, Action::kSamplesUp) == Change::kNothing);
  CHECK(apply_setting_action(state, Action::kAoSsao) == Change::kFrame);
  s.ao.ssao.samples = 128;
  apply_setting_action(state, Action::kSamplesUp);
  apply_setting_action(state, Action::kSamplesUp);
  CHECK(s.ao.ssao.samples == 256);
}

TEST_CASE("keys: raytrace preview needs Embree and starts at low samples", "[view]") {
  ViewState state = start_state();
  state.settings.ao.mode = AoMode::kHbao;
  state.raytrace_available = false;
  CHECK(apply_setting_action(state, Action::kAoRaytrace) == Change::kOverlay);
  CHECK(state.settings.ao.mode == AoMode::kHbao);
  CHECK(state.message.find("Embree") != std::string::npos);

  state.raytrace_available = true;
  CHECK(apply_setting_action(state, Action::kAoRaytrace) == Change::kFrame);
  CHECK(state.settings.ao.mode == AoMode::kRaytrace);
  CHECK(state.settings.ao.raytrace_samples == kRaytracePreviewSamples);
  CHECK(apply_setting_action(state, Action::kAoRaytrace) == Change::kNothing);
}

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream stream(line);
  std::vector<std::string> words;
  for (std::string word; stream >> word;) words.push_back(word);
  return words;
}

TEST_CASE("C: the printed command line reproduces the view exactly", "[view]") {
  cli::RenderOptions start;
  start.scene = "builtin:cornell";
  start.width = 160;
  start.height = 120;
  cli::LoadedScene loaded;
  REQUIRE(cli::load_scene(start.scene, loaded).ok());
  ViewState state;
  REQUIRE(cli::make_frame_settings(start, loaded, state.settings).ok());

  SECTION("after orbiting, zooming and changing the AO settings") {
    orbit(state.settings.camera, 0.4, -0.2);
    dolly(state.settings.camera, 0.8, 0.0);
    REQUIRE(
        refit_clip_planes(loaded.scene, loaded.bounds, {}, 160, 120, state.settings.camera).ok());
    apply_setting_action(state, Action::kRadiusUp);
    apply_setting_action(state, Action::kDirectionsDown);
    apply_setting_action(state, Action::kStepsUp);
    apply_setting_action(state, Action::kCycleBlur);  // bilateral -> none
  }
  SECTION("in ssao mode") {
    apply_setting_action(state, Action::kAoSsao);
    apply_setting_action(state, Action::kSamplesDown);
  }
  SECTION("at half AO resolution") {
    state.settings.ao.resolution = AoResolution::kHalf;
  }

  const std::string line = render_command_line(state, loaded.label);
  INFO(line);
  std::vector<std::string> words = split_words(line);
  REQUIRE(words.size() > 3);
  CHECK(words[0] == "softao");
  CHECK(words[1] == "render");
  words.erase(words.begin(), words.begin() + 2);
  cli::RenderOptions parsed;
  REQUIRE_FALSE(cli::parse_render_options(words, parsed).has_value());
  FrameSettings again;
  REQUIRE(cli::make_frame_settings(parsed, loaded, again).ok());

  const FrameSettings& s = state.settings;
  CHECK(again.width == s.width);
  CHECK(again.height == s.height);
  CHECK(again.camera.eye == s.camera.eye);
  CHECK(again.camera.target == s.camera.target);
  CHECK(again.camera.up == s.camera.up);
  CHECK(again.camera.fov_y_deg == s.camera.fov_y_deg);
  CHECK(again.camera.znear == s.camera.znear);
  CHECK(again.camera.zfar == s.camera.zfar);
  CHECK(again.ao.mode == s.ao.mode);
  CHECK(again.ao.radius == s.ao.radius);
  CHECK(again.ao.hbao.directions == s.ao.hbao.directions);
  CHECK(again.ao.hbao.steps == s.ao.hbao.steps);
  if (s.ao.mode == AoMode::kSsao) CHECK(again.ao.ssao.samples == s.ao.ssao.samples);
  CHECK(again.ao.resolution == s.ao.resolution);
  CHECK(again.blur.mode == s.blur.mode);
  CHECK(again.blur.radius == s.blur.radius);
}

TEST_CASE("shell_quote leaves plain words alone and quotes the rest", "[view]") {
  CHECK(shell_quote("builtin:city:4") == "builtin:city:4");
  CHECK(shell_quote("my scene.glb") == "'my scene.glb'");
  CHECK(shell_quote("it's.glb") == "'it'\\''s.glb'");
}

// --- the real window ------------------------------------------------------------------------

#ifdef SOFTAO_CLI_PATH
struct Run {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string quote(const std::string& text) {
  return shell_quote(text);
}

std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

// Runs `prefix softao args`, capturing standard error.
Run run_cli(const std::string& prefix, const std::string& args) {
  static int counter = 0;
  const std::string base = temp_path("view_run_" + std::to_string(counter++));
  const std::string command = prefix + " " + quote(SOFTAO_CLI_PATH) + " " + args + " >" +
                              quote(base + ".out") + " 2>" + quote(base + ".err");
  const int status = std::system(command.c_str());
  Run run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_file(base + ".out");
  run.err = read_file(base + ".err");
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return run;
}

bool is_one_error_line(const std::string& err) {
  return err.rfind("softao: ", 0) == 0 && err.find('\n') == err.size() - 1;
}

// Only the SDL2 cases use it; builds without SDL2 (the sanitizer ones) compile it unused.
[[maybe_unused]] std::string fresh(const std::string& name) {
  const std::string path = temp_path(name);
  std::filesystem::remove(path);
  return path;
}

TEST_CASE("view: bad flags are one-line usage errors, before any window", "[view]") {
  // Without SDL2 every `view` call is the one-line "no SDL2 in this build" error instead, so
  // only the flag names are checked when the viewer is built.
#ifdef SOFTAO_VIEW_HAVE_SDL2
  const bool names_flag = true;
#else
  const bool names_flag = false;
#endif
  Run run = run_cli("", "view --frames 0");
  CHECK(run.exit_code == 2);
  CHECK(is_one_error_line(run.err));
  run = run_cli("", "view builtin:cornell --screenshot shot.jpg");
  CHECK(run.exit_code == 2);
  CHECK(is_one_error_line(run.err));
  if (names_flag) CHECK(run.err.find("--screenshot") != std::string::npos);
  run = run_cli("", "view builtin:cornell -o out.ppm");
  CHECK(run.exit_code == 2);
  CHECK(is_one_error_line(run.err));
  run = run_cli("", "view builtin:cornell --keys wasd");  // --keys needs --frames
  CHECK(run.exit_code == 2);
  CHECK(is_one_error_line(run.err));
  if (names_flag) CHECK(run.err.find("--keys") != std::string::npos);
  run = run_cli("", "view builtin:cornell --fov 200");
  CHECK(run.exit_code == 2);
  CHECK(is_one_error_line(run.err));
  if (names_flag) CHECK(run.err.find("--fov") != std::string::npos);
}

#ifdef SOFTAO_VIEW_HAVE_SDL2
TEST_CASE("view: no display is a one-line error, exit 1", "[view]") {
  const std::string shot = fresh("view_nodisplay.ppm");
  const Run run =
      run_cli("env -u DISPLAY -u WAYLAND_DISPLAY SDL_VIDEODRIVER=x11",
              "view builtin:cornell --size 32x24 --frames 1 --screenshot " + quote(shot));
  CHECK(run.exit_code == 1);
  CHECK(is_one_error_line(run.err));
  CHECK(run.err.find("window") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(shot));
}
#else
TEST_CASE("view: a build without SDL2 says so in one line", "[view]") {
  const Run run = run_cli("", "view builtin:cornell");
  CHECK(run.exit_code == 2);
  CHECK(is_one_error_line(run.err));
  CHECK(run.err.find("SDL2") != std::string::npos);
}
#endif

#ifdef SOFTAO_XVFB_RUN
std::string xvfb_prefix() {
  return quote(SOFTAO_XVFB_RUN) + " -a -s '-screen 0 800x600x24' env SDL_VIDEODRIVER=x11";
}

// The viewer's last frame equals `softao render` of the same flags, byte for byte.
void check_same_as_render(const std::string& flags, const std::string& extension, int frames) {
  static int counter = 0;
  const std::string id = std::to_string(counter++);
  const std::string shot = fresh("view_shot_" + id + extension);
  const std::string reference = fresh("view_render_" + id + extension);
  const Run view = run_cli(xvfb_prefix(), "view " + flags + " --frames " + std::to_string(frames) +
                                              " --screenshot " + quote(shot));
  INFO("view " << flags << ": " << view.err);
  REQUIRE(view.exit_code == 0);
  const Run render = run_cli("", "render " + flags + " -o " + quote(reference));
  REQUIRE(render.exit_code == 0);
  const std::string a = read_file(shot);
  const std::string b = read_file(reference);
  REQUIRE(a.size() > 100);
  CHECK(a.size() == b.size());
  CHECK((a == b));
}

TEST_CASE("view under Xvfb: the screenshot is byte-identical to softao render", "[.xvfb]") {
  SECTION("hbao, ppm") {
    check_same_as_render("builtin:cornell --size 160x120 --threads 2", ".ppm", 3);
  }
  SECTION("ssao gaussian, png") {
    check_same_as_render("builtin:spheres --size 160x120 --ao ssao --blur gaussian --threads 2",
                         ".png", 2);
  }
  SECTION("no AO, an odd size and an explicit camera") {
    check_same_as_render("--size 97x61 --ao none --eye 3,2,4 --target 0,0.2,0 --fov 45 --threads 1",
                         ".ppm", 1);
  }
}

TEST_CASE("view under Xvfb: keys move the view and C prints flags that reproduce it", "[.xvfb]") {
  const std::string shot = fresh("view_keys.ppm");
  const std::string reference = fresh("view_keys_render.ppm");
  const std::string start = fresh("view_keys_start.ppm");
  // Fly right and up, orbit-free; radius up, SSAO, blur to none; then print the view.
  const Run view = run_cli(xvfb_prefix(),
                           "view builtin:cornell --size 160x120 --threads 2 "
                           "--frames 7 --keys 'de]2b.c' --screenshot " +
                               quote(shot));
  INFO(view.err);
  REQUIRE(view.exit_code == 0);
  INFO("printed: " << view.out);
  REQUIRE(view.out.rfind("softao render builtin:cornell ", 0) == 0);
  CHECK(view.out.find("--ao ssao") != std::string::npos);
  CHECK(view.out.find("--blur none") != std::string::npos);
  std::string flags = view.out.substr(std::string("softao render ").size());
  while (!flags.empty() && flags.back() == '\n') flags.pop_back();
  REQUIRE(run_cli("", "render " + flags + " --threads 2 -o " + quote(reference)).exit_code == 0);
  CHECK((read_file(shot) == read_file(reference)));
  // And the keys did change the picture.
  REQUIRE(run_cli("", "render builtin:cornell --size 160x120 -o " + quote(start)).exit_code == 0);
  CHECK_FALSE((read_file(shot) == read_file(start)));
}
#endif
#endif

}  // namespace
