// softao — rasterizer internals shared by the orchestration (rasterizer.cpp), triangle setup and
// binning (setup_kernel.inl) and the per-ISA kernels (tile_kernel_*.cpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "softao/gbuffer.hpp"

namespace softao {
struct Mesh;
}

namespace softao::raster {

// Fixed point: 8 sub-pixel bits. Pixel (x, y) samples at ((x << 8) + 128, (y << 8) + 128).
inline constexpr int kSubpixelBits = 8;
inline constexpr int kSubpixel = 1 << kSubpixelBits;
// Guard band: vertices may lie this many pixels outside the image before a triangle is clipped at
// the sides. With images up to 16384 pixels every snapped coordinate stays below 2^15 pixels =
// 2^23 sub-pixel units, so edge deltas fit 25 bits, per-pixel edge values inside an 8×8 block
// fit int32 with room to spare, and edge functions at any pixel fit int64.
inline constexpr float kGuardBandPixels = 16000.0f;

// The CPU's vendor is Intel (context.cpp): picks the depth plane's stores (ResolveOutputs).
bool cpu_is_intel();

inline constexpr int kTileSize = 64;   // pixels; a tile is one parallel raster task
inline constexpr int kBlockSize = 8;   // pixels; the unit of trivial accept/reject
inline constexpr int kSpanPixels = 8;  // pixels per span (a row of a narrow piece)
// Pieces whose snapped x extent is under kMaxSpans spans are drawn as spans, not 8×8 blocks. Two:
// on sponza 1080p the 11.5k drawn pieces 9–16 pixels wide then skip the blocks' per-block set-up
// (tile stage −2.2% instructions, AVX2, callgrind); three or four spans saved less (−2.0%, −1.4%).
inline constexpr int kMaxSpans = 2;
// Triangles per setup/binning chunk. Fixed, so the work split (and the order of triangles within
// every tile) never depends on the thread count.
inline constexpr std::size_t kChunkTriangles = 4096;
// A triangle clipped by the near plane and 4 guard-band planes has at most 8 vertices, 6 pieces.
inline constexpr std::size_t kMaxPiecesPerTriangle = 6;
static_assert(kChunkTriangles * kMaxPiecesPerTriangle < 65536, "local ids are 16-bit");

inline constexpr std::uint32_t kBackgroundId = 0xFFFFFFFFu;

// The hierarchical Z's conservative depth bounds (the tile kernel's per-block DepthBound and
// setup's per-piece depth_bound) add kDepthBoundSlack of the magnitudes involved, 16 times the
// worst rounding of the float per-lane evaluation (a few operations at 2^-24 each), and
// kDepthBoundFloor, an absolute term for flush-to-zero.
inline constexpr double kDepthBoundSlack = 0x1p-20;
inline constexpr double kDepthBoundFloor = 0x1p-100;

// Vertex outcodes, computed per vertex by the transform kernel.
enum Outcode : std::int32_t {
  kBehindNear = 1,     // w < near
  kBeyondFar = 2,      // w > far
  kLeft = 4,           // x < -w
  kRight = 8,          // x > w
  kBelow = 16,         // y < -w
  kAbove = 32,         // y > w
  kOutsideGuard = 64,  // projected outside the guard band (only meaningful with w >= near)
  kNonFinite = 128,
};

// Per-frame constants of the projection to fixed-point screen space.
struct ScreenMapping {
  float p00 = 1.0f, p11 = 1.0f;  // x_clip = p00 * x_view, y_clip = p11 * y_view, w = -z_view
  float half_width = 0.5f, half_height = 0.5f;
  float znear = 0.1f, zfar = 100.0f;
  float guard_min_x = 0, guard_max_x = 0, guard_min_y = 0, guard_max_y = 0;  // pixels
};

// One transformed vertex in 32 bytes: first what setup reads of every vertex (the snapped screen
// position, 1/w and the outcode), then the view-space position, which only the attribute kernel
// and clipping read. One record rather than seven planes: setup touches one line per vertex, not
// four, and the attribute kernel finds the records setup has just brought into cache. sx and sy
// are valid when the outcode has neither kBehindNear nor kOutsideGuard; inv_w = 1/w is what the
// depth buffer stores.
struct alignas(32) VertexRecord {
  std::int32_t sx, sy;  // sub-pixel units
  float inv_w;
  std::int32_t outcode;
  float x, y, z;  // view space
  float unused;
};
// Sizes and offsets in floats, for the kernels' whole-record loads and stores: eight fields, one
// 8×8 transpose per 8 vertices (store_records8), and x, y, z contiguous for load_records4.
inline constexpr int kRecordFloats = static_cast<int>(sizeof(VertexRecord) / sizeof(float));
inline constexpr int kRecordViewX = static_cast<int>(offsetof(VertexRecord, x) / sizeof(float));
static_assert(kRecordFloats == 8 && offsetof(VertexRecord, z) == offsetof(VertexRecord, x) + 8);

struct VertexBuffer {
  std::vector<VertexRecord> records;
  void resize(std::size_t n) { records.resize(n); }
};

// Everything the tile kernel needs of one (piece of a) triangle, in one cache line: 64-aligned
// for setup_kernel.inl's streaming stores. The edge functions are not stored but derived from
// the snapped vertices where a piece is drawn (piece_edges.inl): ~65 more instructions per drawn
// piece-tile pair, against a second line per piece that setup streamed and every tile fetched
// (96-byte setups before: sponza's bin stage -0.3 to -0.6 ms, benchmarks/NOTES.md, ninth session).
struct alignas(64) TriangleSetup {
  // Snapped vertices in sub-pixel units, ordered so the inside is on the positive side of each
  // edge (edge e runs from vertex e to vertex e + 1).
  std::int32_t x[3], y[3];
  double depth_origin;        // 1/w at pixel (0, 0)'s centre (plane equation, extrapolated)
  double depth_dx, depth_dy;  // 1/w change per pixel
  // Pixel bounding box, clamped to the image (sides up to kMaxImageSide = 2^14 pixels).
  std::int16_t min_x, min_y, max_x, max_y;
  // Upper bound of every 1/w the kernels compute for the piece (setup_kernel.inl's depth_bound):
  // the hierarchical-Z test of a whole piece needs no plane evaluation.
  float depth_bound;
  // The tile kernel draws the piece as this many 8-pixel spans side by side per row (its snapped
  // x extent is under 8 · spans pixels), or in 8×8 blocks when 0 (kMaxSpans).
  std::uint8_t spans;
};
static_assert(sizeof(TriangleSetup) == 64, "one cache line; a new field would add a second");

// What a binned piece's attributes (FlatAttributes) are computed from (Kernels::face_attributes):
// its triangle's vertices in the frame's VertexBuffer (fewer than 2^31 of them) and its material.
struct FaceSource {
  std::uint32_t vertex[3];
  std::uint32_t material;
};

// One chunk's setups and its bins: entries [bin_start[t], bin_start[t + 1]) of bin_items are the
// pieces binned to tile t, in submission order, as order key << 16 | chunk-local id (the tile
// then sorts them nearest first).
// Cache-line aligned: neighbouring chunks are set up by different threads at once, and every
// push_back writes the vector headers and counters held here (false sharing made binning on two
// threads no faster than on one for scenes of many small instances).
struct alignas(64) Chunk {
  std::vector<TriangleSetup> setups;  // [0, setup_count) are this frame's; never shrunk
  // Per setup, its raster-order key (nearest_first_key of its depth_bound); sized like setups.
  std::vector<std::uint16_t> order_keys;
  // Per setup, its FaceSource (written only in frames whose SetupFrame::attributes is set).
  std::vector<FaceSource> faces;
  // Per setup, its attributes, computed right after the chunk's setup while its vertices are in
  // cache. Frames that keep piece ids copy them into FlatAttributes at the chunk's first_id;
  // frames whose tiles store normal codes read `normals` directly.
  std::vector<std::uint32_t> normals, materials;
  std::vector<std::uint32_t> bin_start;
  std::vector<std::uint32_t> bin_items;
  // Per tile, the summed pixel area of its pieces' boxes within the tile: the tile's overdraw
  // estimate, which decides whether it draws nearest first (raster_tile).
  std::vector<std::uint32_t> bin_area;
  std::vector<std::uint32_t> scratch_pairs;  // (tile << 16 | local) before the counting sort
  std::vector<std::uint32_t> scratch_cursor;
  std::size_t setup_count = 0;
  // The tiles its pieces are binned to lie in [tile_x0, tile_x1] × [tile_y0, tile_y1] (empty when
  // x0 > x1), so a tile skips the chunks that cannot hold any of its pieces.
  int tile_x0 = 0, tile_x1 = -1, tile_y0 = 0, tile_y1 = -1;
  bool misses_tile(int tx, int ty) const {
    return tx < tile_x0 || tx > tile_x1 || ty < tile_y0 || ty > tile_y1;
  }
  std::uint64_t rasterized = 0, dropped = 0, culled = 0;
  std::uint32_t first_id = 0;  // global id of setups[0]: ids are dense over the frame
  // The first mesh whose triangles in this chunk name a vertex it does not have, and the largest
  // such index (Rasterizer::render then fails, naming it); null when none.
  const Mesh* bad_mesh = nullptr;
  std::uint32_t bad_index = 0;
};

// Every binned piece's attributes, indexed by global id: its face normal's code (softao/
// gbuffer.hpp) and its material id. Two planes, so a resolve that needs one gathers only it.
struct FlatAttributes {
  std::vector<std::uint32_t> normals;
  std::vector<std::uint32_t> materials;
  // The tile kernels store each pixel's normal code in the tile's id plane instead of its piece
  // id (frames whose only attribute is the normal, with no visibility buffer kept): the resolve
  // then copies codes rather than gathering them by id (normals[] stays empty), and the plane's
  // background value is kNoNormal rather than kBackgroundId.
  bool payload_is_normal = false;
};

// The raster targets: padded to whole tiles so kernels never bounds-check rows.
struct RasterTargets {
  int width = 0, height = 0;
  int tiles_x = 0, tiles_y = 0;
  std::size_t stride = 0;  // tiles_x * kTileSize
  std::vector<float> inv_w;
  std::vector<std::uint32_t> ids;        // chunk.first_id + local, kBackgroundId for none
  std::vector<std::uint16_t> fragments;  // only while GBufferChannels::fragments
  std::vector<std::uint8_t> tile_written;
  float clear_inv_w = 0.0f;  // 1/far: the strict depth test then rejects everything beyond far
};

// The reduced resolve's destination (Rasterizer::resolve_reduced): per reduced pixel the
// nearest foreground pixel of its block. Rows are tight (stride = width).
struct ReducedOutputs {
  int factor = 1;
  int width = 0;                 // reduced
  int height = 0;                // reduced
  const int* columns = nullptr;  // width + 1 block begins (reduced_block_begin)
  bool aligned_columns = false;  // columns[x] == factor * x for every x
  float* depth = nullptr;
  std::uint32_t* normal = nullptr;  // null: depth only
};

// The resolve's destination rows (stride = width); null channels are not resolved.
struct ResolveOutputs {
  float* depth = nullptr;
  std::uint32_t* normal = nullptr;
  std::uint16_t* material = nullptr;
  // Non-null: the tile stage also fills this reduced G-buffer (factor 2 or 4 dividing both
  // image sides, so every block lies inside one tile).
  const ReducedOutputs* reduced = nullptr;
  // Copy each tile to the targets' visibility buffer (GBufferChannels::visibility).
  bool keep_visibility = true;
  // Write full-resolution depth with streaming stores (see Rasterizer::render).
  bool stream_depth = false;
};

// A chunk's bin for one tile: entries [begin, end) of its bin_items.
struct TileBin {
  std::uint32_t chunk, begin, end;
};

// One worker's tile-sized raster scratch (see raster_tile).
struct alignas(64) TileScratch {
  float inv_w[kTileSize * kTileSize];
  std::uint32_t ids[kTileSize * kTileSize];
  // The tile's pieces in raster order (order_tile_pieces): key << 48 | chunk << 16 | local.
  std::vector<std::uint64_t> order, order_swap;  // sized for the largest tile so far
  // The tile's non-empty chunk bins (tile_load): [0, bin_count) of bins.
  std::vector<TileBin> bins;
  std::size_t bin_count = 0;
  // Piece–tile pairs this worker drew or skipped, and those the hierarchical Z hid whole.
  std::uint64_t pieces = 0, pieces_hidden = 0;
  std::uint64_t tiles_nearest_first = 0;  // tiles this worker sorted (order_tile_pieces)
};

// Raster order within a tile: nearest first, so the hierarchical Z hides what lies behind. The
// key is the top 16 bits of a piece's depth_bound (its largest 1/w, > 0), complemented: 8
// exponent and 7 mantissa bits, steps of under 1% in depth (an 8-bit key of whole octaves hid
// 15% fewer pairs on sponza). A fixed function of the piece, so two pieces keep one relative
// order in every tile they share.
inline std::uint16_t nearest_first_key(std::uint32_t depth_bound_bits) {
  return static_cast<std::uint16_t>(~(depth_bound_bits >> 16));
}

// Kernel entry points, one set per instruction set (tile_kernel_scalar.cpp, _avx2.cpp and
// _avx512.cpp, the last with two pixel rows per 16-lane vector).
struct SetupFrame;  // setup.hpp

struct Kernels {
  // Sets up triangles [first, first + count) of the frame's global order into `chunk` and bins
  // them (setup.hpp).
  void (*setup_and_bin_chunk)(const SetupFrame& frame, std::size_t first, std::size_t count,
                              Chunk& chunk);
  // Transforms positions [begin, end) (AoS float3, mesh space) by the 3×4 row-major view×world
  // matrix and writes vertices [out_begin, out_begin + count) of `out`.
  void (*transform)(const float* positions, std::size_t count, const float* matrix,
                    const ScreenMapping& mapping, VertexBuffer& out, std::size_t out_begin);
  // The attributes of `count` binned pieces from their sources (the FlatAttributes planes),
  // written to normals[0, count) and materials[0, count).
  void (*face_attributes)(const VertexBuffer& vertices, const FaceSource* faces, std::size_t count,
                          std::uint32_t* normals, std::uint32_t* materials);
  // Rasterizes every chunk's bin of tile (tx, ty), in chunk order, in the worker's scratch, then
  // resolves the tile into linear depth and, where the pointers are non-null, normals and
  // material ids, and copies it to the targets' visibility buffer.
  void (*raster_tile)(const std::vector<Chunk>& chunks, int tx, int ty, RasterTargets& targets,
                      TileScratch& scratch, const FlatAttributes& attributes,
                      const ResolveOutputs& out);
  // The same in the targets themselves, also counting covered pixel centres into
  // targets.fragments (diagnostics).
  void (*raster_tile_counting)(const std::vector<Chunk>& chunks, int tx, int ty,
                               RasterTargets& targets, TileScratch& scratch,
                               const FlatAttributes& attributes, const ResolveOutputs& out);
  // Resolves reduced row y, whose blocks span full rows [y_begin, y_end).
  void (*resolve_reduced_row)(const RasterTargets& targets, const FlatAttributes& attributes,
                              const ReducedOutputs& out, int y, int y_begin, int y_end);
};

const Kernels& scalar_kernels();
const Kernels& avx2_kernels();
const Kernels& avx512_kernels();

}  // namespace softao::raster
