// libFuzzer target: glTF / GLB loading from memory (softao::load_gltf_from_memory).
//
// The input is the whole file; the loader tells GLB from JSON by the magic, as it does for
// embedders. No scene folder is given, so every external URI is refused and the fuzzer never
// reads a file. A successful load must give a scene that validates; a refusal is one line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "softao/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  softao::Scene scene;
  const softao::Status status =
      softao::load_gltf_from_memory(data, size, std::string(), /*binary=*/false, scene);
  if (status.ok()) {
    if (!scene.validate().ok()) std::abort();
    (void)scene.world_bounds();
  } else if (status.message().empty() || status.message().find('\n') != std::string::npos) {
    std::abort();
  }
  return 0;
}
