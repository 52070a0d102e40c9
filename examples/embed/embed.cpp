// Embedding softao: render a built-in scene into a caller-owned RGB buffer through the public API.
#include <cstdio>
#include <memory>
#include <vector>

#include "softao/frame.hpp"

int main(int argc, char** argv) {
  const char* out_path = argc > 1 ? argv[1] : "embed.ppm";
  softao::Scene scene;
  if (softao::Status s = softao::make_builtin_scene("spheres", scene); !s) {
    std::fprintf(stderr, "embed: %s\n", s.message().c_str());
    return 1;
  }
  std::unique_ptr<softao::Context> context;
  if (softao::Status s = softao::Context::create({}, context); !s) {
    std::fprintf(stderr, "embed: %s\n", s.message().c_str());
    return 1;
  }
  softao::FrameSettings settings;
  settings.width = 320;
  settings.height = 240;
  if (softao::Status s = softao::resolve_camera(scene, scene.world_bounds(), {}, settings.width,
                                                settings.height, settings.camera);
      !s) {
    std::fprintf(stderr, "embed: %s\n", s.message().c_str());
    return 1;
  }
  settings.ao.radius = static_cast<float>(0.04 * scene.world_bounds().half_diagonal());
  settings.outputs.shaded = true;

  // The caller owns the pixels; softao writes straight into them.
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(settings.width) * settings.height * 3);
  softao::ImageView<std::uint8_t> target{pixels.data(), settings.width, settings.height,
                                         static_cast<std::size_t>(settings.width) * 3};
  softao::Renderer renderer(*context);
  softao::FrameResult result;
  softao::FrameTimings timings;
  if (softao::Status s = renderer.render(scene, settings, result, timings, target); !s) {
    std::fprintf(stderr, "embed: %s\n", s.message().c_str());
    return 1;
  }
  if (softao::Status s =
          softao::write_ppm(out_path, pixels.data(), settings.width, settings.height);
      !s) {
    std::fprintf(stderr, "embed: %s\n", s.message().c_str());
    return 1;
  }
  std::printf("embed: %dx%d in %.2f ms (%s) -> %s\n", settings.width, settings.height,
              timings.frame_ms, std::string(softao::to_string(context->simd())).c_str(), out_path);
  return 0;
}
