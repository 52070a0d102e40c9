// libFuzzer target: the PFM reader (softao::read_pfm_from_memory).
// A successful read must return exactly width × height × channels floats.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "softao/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<float> pixels;
  int width = 0;
  int height = 0;
  int channels = 0;
  const softao::Status status =
      softao::read_pfm_from_memory(data, size, "fuzz.pfm", pixels, width, height, channels);
  if (status.ok()) {
    const bool shape_ok = width > 0 && height > 0 && (channels == 1 || channels == 3) &&
                          pixels.size() == static_cast<std::size_t>(width) *
                                               static_cast<std::size_t>(height) *
                                               static_cast<std::size_t>(channels);
    if (!shape_ok) std::abort();
  } else if (status.message().empty() || status.message().find('\n') != std::string::npos) {
    std::abort();
  }
  return 0;
}
