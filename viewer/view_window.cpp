// softao view — SDL2 window, renderer, streaming texture and event translation.
#include "view_window.hpp"

#define SDL_MAIN_HANDLED  // softao has its own main(); SDL must not rename it
#include <SDL.h>

namespace softao::view {

struct Window::Handles {
  SDL_Window* window = nullptr;
  SDL_Renderer* renderer = nullptr;
  SDL_Texture* texture = nullptr;
  int texture_width = 0;
  int texture_height = 0;
  bool video_initialised = false;

  ~Handles() {
    if (texture != nullptr) SDL_DestroyTexture(texture);
    if (renderer != nullptr) SDL_DestroyRenderer(renderer);
    if (window != nullptr) SDL_DestroyWindow(window);
    if (video_initialised) SDL_QuitSubSystem(SDL_INIT_VIDEO);
  }
};

namespace {

Status sdl_failure(const std::string& step) {
  std::string reason = SDL_GetError();
  if (reason.empty()) reason = "unknown SDL error";
  return Status::error("view: cannot open a window: " + step + ": " + reason +
                       " (is a display available? DISPLAY or WAYLAND_DISPLAY; try xvfb-run)");
}

// Keypad and arrow keys reach the same bindings as their main-keyboard twins.
int normalise_key(SDL_Keycode key) {
  switch (key) {
    case SDLK_KP_PLUS:
      return '=';
    case SDLK_KP_MINUS:
      return '-';
    case SDLK_KP_0:
      return '0';
    case SDLK_KP_1:
      return '1';
    case SDLK_KP_2:
      return '2';
    case SDLK_KP_3:
      return '3';
    case SDLK_KP_4:
      return '4';
    case SDLK_KP_5:
      return '5';
    case SDLK_KP_9:
      return '9';
    case SDLK_UP:
      return 'w';
    case SDLK_DOWN:
      return 's';
    case SDLK_LEFT:
      return 'a';
    case SDLK_RIGHT:
      return 'd';
    case SDLK_PAGEUP:
      return 'e';
    case SDLK_PAGEDOWN:
      return 'q';
    default:
      return key >= 0 && key < 128 ? static_cast<int>(key) : 0;
  }
}

}  // namespace

Status Window::open(const std::string& title, int width, int height, std::unique_ptr<Window>& out) {
  std::unique_ptr<Window> window(new Window());
  window->sdl_ = std::make_unique<Handles>();
  Handles& sdl = *window->sdl_;
  SDL_SetMainReady();
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0) return sdl_failure("SDL_Init");
  sdl.video_initialised = true;
  sdl.window = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED,
                                width, height, SDL_WINDOW_RESIZABLE);
  if (sdl.window == nullptr) return sdl_failure("SDL_CreateWindow");
  sdl.renderer = SDL_CreateRenderer(sdl.window, -1, 0);
  // No GPU driver (a plain X server such as Xvfb): SDL's software renderer always works.
  if (sdl.renderer == nullptr) {
    sdl.renderer = SDL_CreateRenderer(sdl.window, -1, SDL_RENDERER_SOFTWARE);
  }
  if (sdl.renderer == nullptr) return sdl_failure("SDL_CreateRenderer");
  out = std::move(window);
  return {};
}

Window::~Window() = default;

void Window::translate(const void* raw, std::vector<InputEvent>& out) {
  const SDL_Event& event = *static_cast<const SDL_Event*>(raw);
  InputEvent input;
  switch (event.type) {
    case SDL_QUIT:
      input.type = InputEvent::Type::kQuit;
      break;
    case SDL_KEYDOWN: {
      input.type = InputEvent::Type::kKey;
      input.key = normalise_key(event.key.keysym.sym);
      input.ctrl = (event.key.keysym.mod & KMOD_CTRL) != 0;
      input.shift = (event.key.keysym.mod & KMOD_SHIFT) != 0;
      if (input.key == 0) return;
      break;
    }
    case SDL_MOUSEMOTION: {
      const Uint32 buttons = event.motion.state;
      if ((buttons & (SDL_BUTTON_LMASK | SDL_BUTTON_RMASK | SDL_BUTTON_MMASK)) == 0) return;
      const bool shift = (SDL_GetModState() & KMOD_SHIFT) != 0;
      input.type = InputEvent::Type::kDrag;
      input.dx = event.motion.xrel;
      input.dy = event.motion.yrel;
      input.pan = (buttons & (SDL_BUTTON_RMASK | SDL_BUTTON_MMASK)) != 0 || shift;
      break;
    }
    case SDL_MOUSEWHEEL: {
      input.type = InputEvent::Type::kWheel;
      const double notches = static_cast<double>(event.wheel.preciseY);
      input.wheel = event.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -notches : notches;
      if (input.wheel == 0.0) return;
      break;
    }
    case SDL_WINDOWEVENT:
      if (event.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) {
        input.type = InputEvent::Type::kResize;
        drawable_size(input.width, input.height);
      } else if (event.window.event == SDL_WINDOWEVENT_EXPOSED) {
        input.type = InputEvent::Type::kExposed;
      } else {
        return;
      }
      break;
    default:
      return;
  }
  out.push_back(input);
}

void Window::wait_events(std::vector<InputEvent>& out) {
  SDL_Event event;
  if (SDL_WaitEvent(&event) == 0) return;
  translate(&event, out);
  poll_events(out);
}

void Window::poll_events(std::vector<InputEvent>& out) {
  SDL_Event event;
  while (SDL_PollEvent(&event) != 0) translate(&event, out);
}

Status Window::present(const RgbImage& image) {
  Handles& sdl = *sdl_;
  if (image.width <= 0 || image.height <= 0) return {};
  if (sdl.texture == nullptr || sdl.texture_width != image.width ||
      sdl.texture_height != image.height) {
    if (sdl.texture != nullptr) SDL_DestroyTexture(sdl.texture);
    sdl.texture = SDL_CreateTexture(sdl.renderer, SDL_PIXELFORMAT_RGB24,
                                    SDL_TEXTUREACCESS_STREAMING, image.width, image.height);
    if (sdl.texture == nullptr) {
      return Status::error(std::string("view: SDL_CreateTexture: ") + SDL_GetError());
    }
    sdl.texture_width = image.width;
    sdl.texture_height = image.height;
  }
  if (SDL_UpdateTexture(sdl.texture, nullptr, image.pixels.data(), 3 * image.width) != 0) {
    return Status::error(std::string("view: SDL_UpdateTexture: ") + SDL_GetError());
  }
  SDL_RenderClear(sdl.renderer);
  if (SDL_RenderCopy(sdl.renderer, sdl.texture, nullptr, nullptr) != 0) {
    return Status::error(std::string("view: SDL_RenderCopy: ") + SDL_GetError());
  }
  SDL_RenderPresent(sdl.renderer);
  return {};
}

void Window::drawable_size(int& width, int& height) const {
  if (SDL_GetRendererOutputSize(sdl_->renderer, &width, &height) != 0) {
    SDL_GetWindowSize(sdl_->window, &width, &height);
  }
}

void Window::set_title(const std::string& title) {
  SDL_SetWindowTitle(sdl_->window, title.c_str());
}

}  // namespace softao::view
