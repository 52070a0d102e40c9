// softao — the G-buffer the rasterizer fills and the AO passes read.
//
// Rasterization writes only depth and a primitive id per pixel (a visibility buffer); the
// channels below are resolved from it afterwards, and only those requested. Layout: planar
// (structure of arrays), row-major, top row first, stride = width.
#pragma once
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include <glm/glm.hpp>

namespace softao {

inline constexpr std::uint16_t kNoMaterial = 0xFFFF;  // material id of background pixels

// Normal codes. The G-buffer keeps each pixel's unit normal in 4 bytes: its octahedral projection
// (Cigolle et al. 2014, "oct32"), u and v as signed 16-bit fixed point. Decoding takes a few
// operations, and the decoded normal is within 1e-4 rad of the exact one (6.4e-5 the worst of
// 200k random normals, tests/test_raster.cpp). Three float planes, 12 bytes a pixel, cost the
// resolve 0.7 ms more of streaming stores on sponza at 1080p (benchmarks/NOTES.md). Background
// pixels hold kNoNormal, which decodes to (0, 0, 0).
inline constexpr std::uint32_t kNoNormal = 0x80008000u;

// The code of unit normal n, exactly as the rasterizer stores it. A zero or non-finite n gives the
// code of (0, 0, 1); the result is never kNoNormal.
std::uint32_t encode_normal(const glm::vec3& n);

// The code of direction d, of any length, exactly as the rasterizer stores a face normal (d is the
// cross product of its edges in double, turned to face the camera): d / (|x| + |y| + |z|) rounded
// once to float, without normalising first. A zero or non-finite d gives the code of (0, 0, 1).
std::uint32_t encode_direction(const glm::dvec3& d);

// The unit normal of `code`, exactly as the AO and shading passes decode it; (0, 0, 0) for
// kNoNormal.
glm::vec3 decode_normal(std::uint32_t code);

// decode_normal of codes[0, count), written interleaved to xyz[0, 3 * count).
void decode_normals(const std::uint32_t* codes, std::size_t count, float* xyz);

// Allocator of the G-buffer planes: 64-byte (cache-line) aligned storage, so a row segment that
// starts on a multiple of 16 floats starts a cache line. The resolve writes normals with
// non-temporal stores, which cost least in whole lines; std::allocator gives only 16 bytes.
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  CacheLineAllocator() = default;
  template <class U>
  constexpr CacheLineAllocator(const CacheLineAllocator<U>& /*other*/) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, std::size_t /*n*/) noexcept { ::operator delete(p, kAlignment); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>& /*other*/) const noexcept {
    return true;
  }
};
// One plane of a G-buffer: a std::vector with cache-line aligned storage.
template <class T>
using Plane = std::vector<T, CacheLineAllocator<T>>;

// Which derived channels to resolve. Depth is always there.
struct GBufferChannels {
  bool normals = false;    // view-space face normals, turned to face the camera
  bool materials = false;  // material ids
  // Diagnostics: per pixel, how many triangles covered its centre before the depth test
  // (overdraw; the watertightness tests count exactly-once coverage with it). Runs a separate
  // kernel variant, so it costs nothing when off.
  bool fragments = false;
  // > 1: Rasterizer::render also fills its `reduced` G-buffer (see reduced_block_begin below),
  // with face normals when reduced_normals. In [1, 8].
  int reduced_factor = 1;
  bool reduced_normals = false;
  // Keep the frame's visibility buffer (per pixel 1/w and triangle id, 8 bytes) for
  // Rasterizer::resolve_reduced after render(). Off saves writing it (16 MB at 1080p).
  bool visibility = true;
  // The caller's next pass reads the depth plane at random (full-resolution screen-space AO
  // does). On CPUs where keeping it in cache for that pass was measured to pay (Intel's), the
  // resolve then writes depth with ordinary stores. Otherwise depth, like the normals, is
  // streamed past the cache, without reading each line for ownership first.
  bool depth_read_next = false;
};

struct GBuffer {
  int width = 0;
  int height = 0;
  // Positive linear view depth (distance along -Z); 0 for background pixels.
  Plane<float> depth;
  // View-space unit face normal as a normal code (see kNoNormal above); kNoNormal for background.
  // Empty unless resolved.
  Plane<std::uint32_t> normal;
  // Material index per pixel, kNoMaterial for background. Empty unless resolved.
  Plane<std::uint16_t> material;
  // Fragments per pixel (saturating at 65535). Empty unless requested.
  Plane<std::uint16_t> fragments;

  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * height; }
  bool has_normals() const { return normal.size() == pixel_count() && pixel_count() > 0; }
};

// Projection constants the AO passes need to reconstruct view-space positions:
// a pixel centre (px, py) at linear depth z sits at
//   x = ((px) * 2/W - 1) * tan_half_fov_x * z,  y = (1 - (py) * 2/H) * tan_half_fov_y * z,  -z.
struct Projection {
  int width = 0;
  int height = 0;
  float tan_half_fov_x = 1.0f;
  float tan_half_fov_y = 1.0f;
  float znear = 0.1f;
  float zfar = 100.0f;
};

// Reduced G-buffers (half- and quarter-resolution passes). Geometry of the reduction by a factor
// f: the reduced image is ceil(W/f) x ceil(H/f) and covers exactly the full image's frustum, so
// reduced pixel X spans the full-resolution interval [X*W/w, (X+1)*W/w) in continuous pixel
// coordinates (y likewise). When f divides W that is the block [f*X, f*X + f); otherwise the
// blocks are a little narrower than f (never empty, at most f pixels) and still tile the image.
// A reduced G-buffer keeps one representative pixel per block: the nearest foreground one
// (smallest depth; ties go to the first in scan order), so a thin occluder anywhere in the block
// survives and depth and normal always come from the same real pixel; background only when the
// whole block is background.

// ceil(extent / factor), at least 1 for a non-empty extent; 0 for a bad argument.
int reduced_extent(int extent, int factor);

// First full-resolution column (or row) whose pixel centre lies in reduced pixel `index`:
// the block of `index` is [reduced_block_begin(index), reduced_block_begin(index + 1)).
int reduced_block_begin(int index, int full_extent, int reduced_extent);

// The block begins of every reduced column (or row): begins[i] = reduced_block_begin(i, ...) for
// i in [0, reduced_extent]. Returns true when they are aligned (begins[i] == factor * i, i.e.
// the factor divides the full extent).
bool reduced_block_table(int full_extent, int reduced_extent, int factor, std::vector<int>& begins);

// Sizes `g` to width × height: depth, and the planes `channels` asks for (the others are
// emptied). Buffers keep their storage from frame to frame.
void resize_gbuffer(int width, int height, const GBufferChannels& channels, GBuffer& g);

// Sizes `reduced` for the reduction of a width × height image by `factor`: depth, and the normal
// plane when `with_normals` (cleared otherwise); no materials or fragments.
void resize_reduced_gbuffer(int width, int height, int factor, bool with_normals, GBuffer& reduced);

}  // namespace softao
