// softao — triangle setup, clipping and binning of one chunk of triangles.
#pragma once
#include <cstdint>
#include <vector>

#include "raster_internal.hpp"
#include "softao/scene.hpp"

namespace softao::raster {

// A drawn instance as the setup stage sees it.
struct InstanceRange {
  const Mesh* mesh = nullptr;
  std::size_t first_vertex = 0;    // into the frame's VertexBuffer
  std::size_t first_triangle = 0;  // in the frame's global triangle order
  std::uint32_t material = 0;
  bool cull_back = true;
  bool mirrored = false;  // negative determinant: winding flips
};

struct SetupFrame {
  const std::vector<InstanceRange>* instances = nullptr;
  const VertexBuffer* vertices = nullptr;
  ScreenMapping mapping;
  int width = 0, height = 0;
  int tiles_x = 0, tiles_y = 0;
  // Whether anything reads the pieces' face normals and materials this frame (a resolved
  // channel, or the visibility buffer kept for Rasterizer::resolve_reduced); false skips them.
  bool attributes = true;
};

// Sets up triangles [first, first + count) of the global order into `chunk` and bins them. One
// build per instruction set (setup_kernel.inl), reached through Kernels::setup_and_bin_chunk.
namespace scalar {
void setup_and_bin_chunk(const SetupFrame& frame, std::size_t first, std::size_t count,
                         Chunk& chunk);
}  // namespace scalar
namespace avx2 {
void setup_and_bin_chunk(const SetupFrame& frame, std::size_t first, std::size_t count,
                         Chunk& chunk);
}  // namespace avx2
namespace avx512 {
void setup_and_bin_chunk(const SetupFrame& frame, std::size_t first, std::size_t count,
                         Chunk& chunk);
}  // namespace avx512

}  // namespace softao::raster
