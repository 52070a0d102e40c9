// softao view — key bindings, setting steps and the reproducing command line.
#include "view_state.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include "options.hpp"

namespace softao::view {
namespace {

constexpr int kMinDirections = 1, kMaxDirections = 64;
constexpr int kMinSteps = 1, kMaxSteps = 64;
constexpr int kMaxSsaoSamples = 256;
constexpr int kMaxRaySamples = 4096;
constexpr int kMaxBlurRadius = 64;

struct Binding {
  int key;
  bool ctrl;
  Action action;
  const char* keys;  // as shown in the help
  const char* help;
};

// Q and E fly down and up (the usual fly-camera pair), so quitting is Esc or Ctrl+Q: a stray
// Q must not close the window and lose the view.
constexpr std::array kBindings = {
    Binding{'1', false, Action::kAoNone, "1-5", "AO none/ssao/hbao/raytrace/unsharp"},
    Binding{'2', false, Action::kAoSsao, nullptr, nullptr},
    Binding{'3', false, Action::kAoHbao, nullptr, nullptr},
    Binding{'4', false, Action::kAoRaytrace, nullptr, nullptr},
    Binding{'5', false, Action::kAoUnsharp, nullptr, nullptr},
    Binding{'6', false, Action::kAoBaked, "6", "AO baked (per-vertex, from softao bake)"},
    Binding{'b', false, Action::kCycleBlur, "B", "blur none/gaussian/bilateral"},
    Binding{'[', false, Action::kRadiusDown, "[ ]", "AO radius down/up"},
    Binding{']', false, Action::kRadiusUp, nullptr, nullptr},
    Binding{',', false, Action::kDirectionsDown, ", .", "HBAO directions down/up"},
    Binding{'.', false, Action::kDirectionsUp, nullptr, nullptr},
    Binding{'-', false, Action::kStepsDown, "- =", "HBAO steps down/up"},
    Binding{'=', false, Action::kStepsUp, nullptr, nullptr},
    Binding{'9', false, Action::kSamplesDown, "9 0", "samples (ssao / rays) halve/double"},
    Binding{'0', false, Action::kSamplesUp, nullptr, nullptr},
    Binding{';', false, Action::kBlurRadiusDown, "; '", "blur radius down/up"},
    Binding{'\'', false, Action::kBlurRadiusUp, nullptr, nullptr},
    Binding{'v', false, Action::kCycleDisplay, "V", "show shaded/AO/depth/normals"},
    Binding{'p', false, Action::kScreenshot, "P", "save screenshot (PNG)"},
    Binding{'c', false, Action::kPrintCamera, "C", "print view as softao render flags"},
    Binding{'h', false, Action::kToggleHelp, "H", "toggle this help"},
    Binding{'o', false, Action::kToggleOverlay, "O", "toggle the overlay"},
    Binding{'r', false, Action::kResetCamera, "R", "reset the camera"},
    Binding{'w', false, Action::kFlyForward, "WASD", "fly (Shift: faster)"},
    Binding{'s', false, Action::kFlyBack, nullptr, nullptr},
    Binding{'a', false, Action::kFlyLeft, nullptr, nullptr},
    Binding{'d', false, Action::kFlyRight, nullptr, nullptr},
    Binding{'e', false, Action::kFlyUp, "E Q", "fly up/down"},
    Binding{'q', false, Action::kFlyDown, nullptr, nullptr},
    Binding{'\x1b', false, Action::kQuit, "Esc", "quit (also Ctrl+Q)"},
    Binding{'q', true, Action::kQuit, nullptr, nullptr},
};

template <typename T>
std::string shortest(T value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

int step_int(int value, int delta, int low, int high) {
  return std::clamp(value + delta, low, high);
}

int scale_samples(int value, bool up, int high) {
  return std::clamp(up ? value * 2 : value / 2, 1, high);
}

BlurMode next_blur(BlurMode mode) {
  switch (mode) {
    case BlurMode::kNone:
      return BlurMode::kGaussian;
    case BlurMode::kGaussian:
      return BlurMode::kBilateral;
    case BlurMode::kBilateral:
      return BlurMode::kNone;
  }
  return BlurMode::kNone;
}

DisplayBuffer next_display(DisplayBuffer buffer) {
  switch (buffer) {
    case DisplayBuffer::kShaded:
      return DisplayBuffer::kAo;
    case DisplayBuffer::kAo:
      return DisplayBuffer::kDepth;
    case DisplayBuffer::kDepth:
      return DisplayBuffer::kNormals;
    case DisplayBuffer::kNormals:
      return DisplayBuffer::kShaded;
  }
  return DisplayBuffer::kShaded;
}

Change set_ao_mode(ViewState& state, AoMode mode) {
  AoSettings& ao = state.settings.ao;
  if ((mode == AoMode::kRaytrace || mode == AoMode::kBaked) && !state.raytrace_available) {
    state.message = std::string(cli::to_string(mode)) + ": this build has no Embree";
    return Change::kOverlay;
  }
  if (ao.mode == mode) return Change::kNothing;
  if (mode == AoMode::kRaytrace) ao.raytrace_samples = state.raytrace_key_samples;
  ao.mode = mode;
  return Change::kFrame;
}

Change change_samples(ViewState& state, bool up) {
  AoSettings& ao = state.settings.ao;
  if (ao.mode == AoMode::kSsao) {
    ao.ssao.samples = scale_samples(ao.ssao.samples, up, kMaxSsaoSamples);
  } else if (ao.mode == AoMode::kRaytrace) {
    ao.raytrace_samples = scale_samples(ao.raytrace_samples, up, kMaxRaySamples);
    state.raytrace_key_samples = ao.raytrace_samples;
  } else {
    return Change::kNothing;  // only ssao and raytrace take samples
  }
  return Change::kFrame;
}

Change change_radius(ViewState& state, bool up) {
  float& radius = state.settings.ao.radius;
  const float next = up ? radius * kRadiusStep : radius / kRadiusStep;
  if (!(next > 0.0f) || !std::isfinite(next)) return Change::kNothing;
  radius = next;
  state.settings.ao.hbao.radius = next;
  state.settings.ao.ssao.radius = next;
  state.settings.ao.unsharp.radius = next;
  return Change::kFrame;
}

// Frame if `value` changed, else nothing (at a limit).
Change frame_if_changed(int before, int after) {
  return before == after ? Change::kNothing : Change::kFrame;
}

}  // namespace

std::string_view to_string(DisplayBuffer buffer) {
  switch (buffer) {
    case DisplayBuffer::kShaded:
      return "shaded";
    case DisplayBuffer::kAo:
      return "ao";
    case DisplayBuffer::kDepth:
      return "depth";
    case DisplayBuffer::kNormals:
      return "normals";
  }
  return "?";
}

Action action_for_key(int key, bool ctrl) {
  if (key >= 'A' && key <= 'Z') key = key - 'A' + 'a';
  for (const Binding& binding : kBindings) {
    if (binding.key == key && binding.ctrl == ctrl) return binding.action;
  }
  return Action::kNone;
}

std::vector<std::string> help_lines() {
  std::vector<std::string> lines = {
      "left drag    orbit around the target",
      "right drag   pan (or Shift + left drag)",
      "wheel        zoom",
  };
  for (const Binding& binding : kBindings) {
    if (binding.keys == nullptr) continue;
    std::string keys = binding.keys;
    keys.resize(13, ' ');
    lines.push_back(keys + binding.help);
  }
  return lines;
}

Change apply_setting_action(ViewState& state, Action action) {
  FrameSettings& s = state.settings;
  switch (action) {
    case Action::kAoNone:
      return set_ao_mode(state, AoMode::kNone);
    case Action::kAoSsao:
      return set_ao_mode(state, AoMode::kSsao);
    case Action::kAoHbao:
      return set_ao_mode(state, AoMode::kHbao);
    case Action::kAoRaytrace:
      return set_ao_mode(state, AoMode::kRaytrace);
    case Action::kAoUnsharp:
      return set_ao_mode(state, AoMode::kUnsharp);
    case Action::kAoBaked:
      return set_ao_mode(state, AoMode::kBaked);
    case Action::kCycleBlur:
      s.blur.mode = next_blur(s.blur.mode);
      return Change::kFrame;
    case Action::kRadiusDown:
      return change_radius(state, false);
    case Action::kRadiusUp:
      return change_radius(state, true);
    case Action::kDirectionsDown:
    case Action::kDirectionsUp: {
      const int before = s.ao.hbao.directions;
      s.ao.hbao.directions = step_int(before, action == Action::kDirectionsUp ? 1 : -1,
                                      kMinDirections, kMaxDirections);
      return frame_if_changed(before, s.ao.hbao.directions);
    }
    case Action::kStepsDown:
    case Action::kStepsUp: {
      const int before = s.ao.hbao.steps;
      s.ao.hbao.steps = step_int(before, action == Action::kStepsUp ? 1 : -1, kMinSteps, kMaxSteps);
      return frame_if_changed(before, s.ao.hbao.steps);
    }
    case Action::kSamplesDown:
      return change_samples(state, false);
    case Action::kSamplesUp:
      return change_samples(state, true);
    case Action::kBlurRadiusDown:
    case Action::kBlurRadiusUp: {
      const int before = s.blur.radius;
      s.blur.radius = step_int(before, action == Action::kBlurRadiusUp ? 1 : -1, 0, kMaxBlurRadius);
      return frame_if_changed(before, s.blur.radius);
    }
    case Action::kCycleDisplay:
      state.display = next_display(state.display);
      return Change::kFrame;  // the new buffer may need outputs the last frame skipped
    case Action::kToggleHelp:
      state.show_help = !state.show_help;
      return Change::kOverlay;
    case Action::kToggleOverlay:
      state.show_overlay = !state.show_overlay;
      return Change::kOverlay;
    default:
      return Change::kNothing;
  }
}

FrameOutputs outputs_for(DisplayBuffer buffer) {
  FrameOutputs outputs;
  outputs.shaded = buffer == DisplayBuffer::kShaded;
  outputs.ao = buffer == DisplayBuffer::kAo;
  outputs.normals = buffer == DisplayBuffer::kNormals;
  return outputs;
}

std::string shell_quote(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("_./:,+=@%-").find(c) != std::string_view::npos;
  });
  if (plain) return word;
  std::string quoted = "'";
  for (char c : word) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::string render_command_line(const ViewState& state, const std::string& scene) {
  const FrameSettings& s = state.settings;
  const AoSettings& ao = s.ao;
  // Built by appending: GCC 12 gives a false -Wrestrict for "literal" + std::string&&.
  std::string line = "softao render ";
  line += shell_quote(scene);
  const auto flag = [&line](std::string_view name, const std::string& value) {
    line += ' ';
    line += name;
    line += ' ';
    line += value;
  };
  flag("--size", std::to_string(s.width) + "x" + std::to_string(s.height));
  line += ' ';
  line += s.camera.to_flags();
  flag("--ao", std::string(cli::to_string(ao.mode)));
  flag("--radius", shortest(ao.radius));
  // Only the flags of the mode in use (if-chains: AoMode grows as modes are added).
  if (ao.mode == AoMode::kHbao) {
    flag("--directions", std::to_string(ao.hbao.directions));
    flag("--steps", std::to_string(ao.hbao.steps));
    flag("--angle-bias", shortest(ao.hbao.angle_bias));
    flag("--attenuation", shortest(ao.hbao.attenuation));
    flag("--contrast", shortest(ao.hbao.contrast));
  } else if (ao.mode == AoMode::kSsao) {
    flag("--samples", std::to_string(ao.ssao.samples));
    flag("--ssao-bias", shortest(ao.ssao.bias));
    flag("--contrast", shortest(ao.ssao.contrast));
  } else if (ao.mode == AoMode::kUnsharp) {
    flag("--unsharp-strength", shortest(ao.unsharp.strength));
  } else if (ao.mode == AoMode::kRaytrace) {
    flag("--samples", std::to_string(ao.raytrace_samples));
  }
  const bool screen_space =
      ao.mode == AoMode::kHbao || ao.mode == AoMode::kSsao || ao.mode == AoMode::kUnsharp;
  if (screen_space && ao.resolution != AoResolution::kFull) {
    flag("--ao-resolution", std::string(cli::to_string(ao.resolution)));
  }
  flag("--blur", std::string(cli::to_string(s.blur.mode)));
  flag("--blur-radius", std::to_string(s.blur.radius));
  if (s.blur.mode == BlurMode::kBilateral) flag("--blur-sharpness", shortest(s.blur.sharpness));
  return line;
}

}  // namespace softao::view
