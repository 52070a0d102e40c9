// softao view — what the viewer shows and how keys change it, without SDL (tested on its own).
//
// The window layer turns SDL events into calls here; this file owns the key bindings, the
// setting steps (radius, directions, steps, samples), the displayed buffer and the
// `softao render` command line that reproduces the current view.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "softao/frame.hpp"
#include "softao/scene.hpp"

namespace softao::view {

enum class DisplayBuffer { kShaded, kAo, kDepth, kNormals };
std::string_view to_string(DisplayBuffer buffer);

enum class Action {
  kNone,
  kAoNone,
  kAoSsao,
  kAoHbao,
  kAoRaytrace,
  kAoUnsharp,
  kAoBaked,
  kCycleBlur,
  kRadiusDown,
  kRadiusUp,
  kDirectionsDown,
  kDirectionsUp,
  kStepsDown,
  kStepsUp,
  kSamplesDown,
  kSamplesUp,
  kBlurRadiusDown,
  kBlurRadiusUp,
  kCycleDisplay,
  kScreenshot,
  kPrintCamera,
  kToggleHelp,
  kToggleOverlay,
  kResetCamera,
  kQuit,
  kFlyForward,
  kFlyBack,
  kFlyLeft,
  kFlyRight,
  kFlyUp,
  kFlyDown,
};

// The binding of a key: `key` is the character the key types without modifiers (SDL keycodes
// of printable keys and Escape are exactly these), `ctrl` whether Control is held.
Action action_for_key(int key, bool ctrl);

// One line per binding, for the help overlay and docs/viewer.md.
std::vector<std::string> help_lines();

inline constexpr int kRaytracePreviewSamples = 4;  // rays per pixel when switched to by key
inline constexpr float kRadiusStep = 1.25f;        // [ and ] divide / multiply the radius

struct ViewState {
  FrameSettings settings;  // the frame as rendered (size = window size)
  Camera start_camera;     // R returns here
  DisplayBuffer display = DisplayBuffer::kShaded;
  bool show_help = false;
  bool show_overlay = true;
  bool raytrace_available = false;
  // Rays per pixel used when the user switches to raytrace by key (the start value when the
  // viewer was started with --ao raytrace, else kRaytracePreviewSamples).
  int raytrace_key_samples = kRaytracePreviewSamples;
  std::string message;  // the last notice for the overlay ("saved shot.png", ...)
};

// What an action changed.
enum class Change {
  kNothing,
  kOverlay,  // only the overlay: re-upload, no render
  kFrame,    // settings or camera: render again
};

// Applies a settings or display action (AO mode, blur, radius, directions, steps, samples,
// displayed buffer, help, overlay). Other actions return kNothing. A refused change (raytrace
// or baked without Embree) leaves the settings alone and sets state.message.
Change apply_setting_action(ViewState& state, Action action);

// The outputs the renderer must produce for the displayed buffer.
FrameOutputs outputs_for(DisplayBuffer buffer);

// `softao render SCENE --size WxH --eye ... --ao ... ...`: the flags that reproduce the
// current view and AO settings (what C prints).
std::string render_command_line(const ViewState& state, const std::string& scene);

// Quotes `word` for a POSIX shell when it holds anything but [A-Za-z0-9_./:,+=@%-].
std::string shell_quote(const std::string& word);

}  // namespace softao::view
