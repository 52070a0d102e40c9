// softao view — the SDL2 window: an SDL_Window, an SDL_Renderer and a streaming RGB24 texture
// the frame is uploaded to, plus SDL events translated into the viewer's own input events.
// The only file that includes SDL.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "softao/status.hpp"
#include "view_overlay.hpp"

namespace softao::view {

struct InputEvent {
  enum class Type { kKey, kDrag, kWheel, kResize, kExposed, kQuit };
  Type type = Type::kQuit;
  int key = 0;  // kKey: the unmodified character (see action_for_key); arrows as WASD
  bool ctrl = false;
  bool shift = false;
  double dx = 0.0;  // kDrag: motion in pixels (x right, y down)
  double dy = 0.0;
  bool pan = false;    // kDrag: right/middle button or Shift + left; else orbit
  double wheel = 0.0;  // kWheel: notches, positive away from the user (zoom in)
  int width = 0;       // kResize: the new drawable size in pixels
  int height = 0;
};

class Window {
 public:
  // Opens a resizable window of width × height pixels. Fails with one line naming SDL's
  // reason (for example, no display) and leaves nothing open.
  static Status open(const std::string& title, int width, int height, std::unique_ptr<Window>& out);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  // Blocks in SDL_WaitEvent until something happens, then drains the queue (appends to out).
  void wait_events(std::vector<InputEvent>& out);
  // Drains whatever is queued without blocking.
  void poll_events(std::vector<InputEvent>& out);

  // Uploads the image into the streaming texture (recreated when the size changes) and
  // presents it stretched over the window.
  Status present(const RgbImage& image);

  // The renderer's output size in pixels.
  void drawable_size(int& width, int& height) const;
  void set_title(const std::string& title);

 private:
  Window() = default;
  void translate(const void* sdl_event, std::vector<InputEvent>& out);

  struct Handles;
  std::unique_ptr<Handles> sdl_;
};

}  // namespace softao::view
