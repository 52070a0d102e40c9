// softao — rasterizer kernels, written once against the SIMD interface (simd_scalar, simd_avx2
// or simd_avx512, brought in by the including translation unit). Every build runs the same
// per-pixel operations in the same order, so all produce bit-identical buffers. A vector covers
// kRowsPerVector rows of 8 pixels: one row with 8 lanes, two with AVX-512's 16.
//
// Included inside namespace softao::raster::<isa> after `using namespace softao::simd_<isa>`.

#include "normal_code.inl"
#include "piece_edges.inl"

// ---- vertex transform -----------------------------------------------------------------------

// 8 vertices at a time: view = M·p, then clip-space outcodes, 1/w and snapped screen position,
// stored as whole VertexRecords (an 8×8 transpose per 8 vertices).
inline void transform_vertices(const float* positions, std::size_t count, const float* m,
                               const ScreenMapping& map, VertexBuffer& out, std::size_t out_begin) {
  for (std::size_t i = 0; i < count; i += kLanes) {
    const int n =
        static_cast<int>(count - i < static_cast<std::size_t>(kLanes) ? count - i : kLanes);
    const float* base = positions + 3 * i;
    vfloat px, py, pz;
    load_xyz(base, n, px, py, pz);  // a tail reads no position past the last
    const vfloat vx = splat(m[0]) * px + splat(m[1]) * py + splat(m[2]) * pz + splat(m[3]);
    const vfloat vy = splat(m[4]) * px + splat(m[5]) * py + splat(m[6]) * pz + splat(m[7]);
    const vfloat vz = splat(m[8]) * px + splat(m[9]) * py + splat(m[10]) * pz + splat(m[11]);

    const vfloat w = splat(0.0f) - vz;
    const vfloat xc = splat(map.p00) * vx;
    const vfloat yc = splat(map.p11) * vy;
    const vmask finite = is_finite(vx) & is_finite(vy) & is_finite(vz);
    const vmask behind = w < splat(map.znear);
    const vfloat inv_w = splat(1.0f) / select(behind, splat(1.0f), w);
    // Screen position in pixels, y down; clamped so the conversion below never overflows.
    const vfloat sx_px = (xc * inv_w) * splat(map.half_width) + splat(map.half_width);
    const vfloat sy_px = splat(map.half_height) - (yc * inv_w) * splat(map.half_height);
    const vmask outside_guard =
        !((sx_px >= splat(map.guard_min_x)) & (sx_px <= splat(map.guard_max_x)) &
          (sy_px >= splat(map.guard_min_y)) & (sy_px <= splat(map.guard_max_y)));
    const vfloat limit = splat(32000.0f * kSubpixel);
    const vfloat sx_sub =
        min(max(round(sx_px * splat(float(kSubpixel))), splat(0.0f) - limit), limit);
    const vfloat sy_sub =
        min(max(round(sy_px * splat(float(kSubpixel))), splat(0.0f) - limit), limit);

    vint code = splat_i(0);
    code = code | select(behind, splat_i(kBehindNear), splat_i(0));
    code = code | select(w > splat(map.zfar), splat_i(kBeyondFar), splat_i(0));
    code = code | select(xc < splat(0.0f) - w, splat_i(kLeft), splat_i(0));
    code = code | select(xc > w, splat_i(kRight), splat_i(0));
    code = code | select(yc < splat(0.0f) - w, splat_i(kBelow), splat_i(0));
    code = code | select(yc > w, splat_i(kAbove), splat_i(0));
    code = code | select(outside_guard, splat_i(kOutsideGuard), splat_i(0));
    code = code | select(!finite, splat_i(kNonFinite), splat_i(0));

    // In VertexRecord's field order.
    const vfloat fields[kRecordFloats] = {
        bitcast_f(to_int_trunc(select(finite, sx_sub, splat(0.0f)))),
        bitcast_f(to_int_trunc(select(finite, sy_sub, splat(0.0f)))),
        inv_w,
        bitcast_f(code),
        vx,
        vy,
        vz,
        splat(0.0f)};
    // A tail's stores stop at n: the next instance's vertices may be another task's.
    store_records8(reinterpret_cast<float*>(out.records.data() + out_begin + i), fields, n);
  }
}

// Face attributes of `count` pieces: per piece the code of its triangle's view-space face normal,
// turned to face the eye (the origin), and (materials non-null) its material id. In double from
// the float view-space vertices, in glm's operation order for cross and dot (as the tests'
// reference computes it), encoded without normalising (encode_directions), with only lane-exact
// operations, so all paths write the same bits. A degenerate cross product gives (0, 0, 1).
inline void face_attributes(const VertexBuffer& vertices, const FaceSource* faces,
                            std::size_t count, std::uint32_t* normals, std::uint32_t* materials) {
  static_assert(sizeof(FaceSource) == 4 * sizeof(std::int32_t));
  const vint lane4 = iota_i() * splat_i(4);
  // The view-space x, y, z (and the unused float) of record idx start at view + 8 · idx.
  const float* const view = reinterpret_cast<const float*>(vertices.records.data()) + kRecordViewX;
  const vdouble zero = splat_d(0.0);
  for (std::size_t i = 0; i < count; i += kLanes) {
    const int n =
        static_cast<int>(count - i < static_cast<std::size_t>(kLanes) ? count - i : kLanes);
    const vmask active = mask_first(n);
    const auto* face = reinterpret_cast<const std::int32_t*>(faces + i);
    const vint v0 = gather_i(face, lane4, active), v1 = gather_i(face + 1, lane4, active);
    const vint v2 = gather_i(face + 2, lane4, active);
    // Inactive lanes hold index 0 (the gathers' fill), a record that exists.
    vfloat x0, y0, z0, x1, y1, z1, x2, y2, z2, unused;
    load_records4(view, kRecordFloats, v0, x0, y0, z0, unused);
    load_records4(view, kRecordFloats, v1, x1, y1, z1, unused);
    load_records4(view, kRecordFloats, v2, x2, y2, z2, unused);
    const vdouble p0x = to_double(x0), p0y = to_double(y0), p0z = to_double(z0);
    const vdouble ax = to_double(x1) - p0x, ay = to_double(y1) - p0y, az = to_double(z1) - p0z;
    const vdouble bx = to_double(x2) - p0x, by = to_double(y2) - p0y, bz = to_double(z2) - p0z;
    vdouble nx = ay * bz - by * az, ny = az * bx - bz * ax, nz = ax * by - bx * ay;
    // Facing away: dot(n, -p0) < 0, i.e. dot(n, p0) > 0 (negating every product negates the sum).
    const vdmask away = (nx * p0x + ny * p0y + nz * p0z) > zero;
    nx = select(away, -nx, nx);
    ny = select(away, -ny, ny);
    nz = select(away, -nz, nz);
    // Not normalised: the octahedral code divides by the L1 norm itself (encode_directions).
    const vint code = encode_directions(nx, ny, nz);
    store_masked_i(reinterpret_cast<std::int32_t*>(normals + i), active, code);
    if (materials != nullptr) {
      store_masked_i(reinterpret_cast<std::int32_t*>(materials + i), active,
                     gather_i(face + 3, lane4, active));
    }
  }
}

inline std::int64_t floor_div_subpixel(std::int64_t value) {
  return value >> kSubpixelBits;
}

// ---- the tile being rasterized --------------------------------------------------------------

// Where one tile's 1/w and ids are rasterized: a per-worker tile-sized scratch that stays in
// cache (copied to the frame's visibility buffer when the tile is done), or, while counting
// fragments, the frame's buffers themselves. Pixel (x, y) of the image is at at(x, y).
struct TileView {
  float* inv_w = nullptr;
  std::uint32_t* ids = nullptr;
  std::uint16_t* fragments = nullptr;  // counting kernel only
  std::size_t stride = 0;
  int x0 = 0, y0 = 0;  // the tile's first pixel
  std::size_t at(int x, int y) const {
    return static_cast<std::size_t>(y - y0) * stride + static_cast<std::size_t>(x - x0);
  }
};

// ---- hierarchical Z -------------------------------------------------------------------------

inline constexpr int kBlocksPerSide = kTileSize / kBlockSize;

// Pixel rows per vector: lanes [8r, 8r + 8) hold row r of the vector's rows.
inline constexpr int kRowsPerVector = kLanes / kBlockSize;
static_assert(kRowsPerVector * kBlockSize == kLanes && kBlockSize % kRowsPerVector == 0);

// Each lane's column within its 8-pixel row, and its row within the vector.
inline vint lane_column() {
  if constexpr (kRowsPerVector == 1) return iota_i();
  return iota_i() & splat_i(kBlockSize - 1);
}
inline vint lane_row() {
  return shr_logical(iota_i(), 3);
}

// Depth of the lanes of a vector whose first row lies `row` rows below a span's or block's
// start: base + step_y · (row + lane row) + lane offset, each lane rounding like the one-row
// evaluation `(base + step_y · row) + lane offset`.
inline vfloat rows_depth(float base, float step_y, int row, vfloat lane_offset) {
  if constexpr (kRowsPerVector == 1) {
    return splat(base + step_y * static_cast<float>(row)) + lane_offset;
  } else {
    return (splat(base) + splat(step_y) * to_float(splat_i(row) + lane_row())) + lane_offset;
  }
}

// Counts the covered pixels of a vector whose first pixel is at `offset`.
inline void count_fragments(const TileView& view, std::size_t offset, vmask covered) {
  for (int mask = bits(covered); mask != 0; mask &= mask - 1) {
    const unsigned l = static_cast<unsigned>(__builtin_ctz(static_cast<unsigned>(mask)));
    std::uint16_t& count =
        view.fragments[offset + (l % kBlockSize) + (l / kBlockSize) * view.stride];
    if (count != 0xFFFF) ++count;
  }
}

// Block index along one axis of a tile-local pixel coordinate. Those are never negative, so an
// unsigned division (a shift) gives the same result as the signed one without its fix-up.
inline int block_of(int tile_local) {
  return static_cast<int>(static_cast<unsigned>(tile_local) / kBlockSize);
}

// Per 8×8 block of the tile being rasterized, a lower bound of its stored 1/w (its farthest
// depth). Where every depth a triangle computes over a block is at most that bound, the strict
// `>` test fails on every pixel, so the block is skipped: the buffers stay bit-identical. A block
// written since its bound was taken is marked dirty and re-read before its next use.
struct TileHiZ {
  float farthest[kBlocksPerSide * kBlocksPerSide];
  std::uint64_t dirty = 0;
  int tile_x0 = 0, tile_y0 = 0;
};

inline void hiz_clear(TileHiZ& hiz, int tile_x0, int tile_y0, float clear_depth) {
  for (float& f : hiz.farthest) f = clear_depth;
  hiz.dirty = 0;
  hiz.tile_x0 = tile_x0;
  hiz.tile_y0 = tile_y0;
}

inline float hiz_block(TileHiZ& hiz, const TileView& view, int block) {
  const std::uint64_t bit = std::uint64_t{1} << block;
  if ((hiz.dirty & bit) != 0) {
    const std::size_t stride = view.stride;
    const unsigned index = static_cast<unsigned>(block);  // 0..63: unsigned / and % are shifts
    const float* p = view.inv_w +
                     static_cast<std::size_t>((index / kBlocksPerSide) * kBlockSize) * stride +
                     static_cast<std::size_t>((index % kBlocksPerSide) * kBlockSize);
    vfloat m = load_rows8(p, stride);
    for (int r = kRowsPerVector; r < kBlockSize; r += kRowsPerVector) {
      m = min(m, load_rows8(p + r * stride, stride));
    }
    hiz.farthest[block] = reduce_min(m);
    hiz.dirty &= ~bit;
  }
  return hiz.farthest[block];
}

// The bits (one per block, row-major, kBlocksPerSide = 8 per row) of blocks [bx0, bx1] ×
// [by0, by1], without loops: two loops of 1–2 iterations each mispredicted their exits.
inline std::uint64_t block_box_bits(int bx0, int bx1, int by0, int by1) {
  static_assert(kBlocksPerSide == 8, "one byte per block row");
  const std::uint64_t columns = (std::uint64_t{2} << bx1) - (std::uint64_t{1} << bx0);
  // Bytes by0..by1: all bits below byte by1 + 1, minus those below byte by0 (shifts stay < 64).
  const std::uint64_t below_last = ~std::uint64_t{0} >> (8 * (kBlocksPerSide - 1 - by1));
  const std::uint64_t below_first = (std::uint64_t{1} << (8 * by0)) - 1;
  return columns * 0x0101010101010101ull & (below_last & ~below_first);
}

// Index of the block holding tile-local pixel (x, y).
inline int hiz_index(int x, int y) {
  return block_of(y) * kBlocksPerSide + block_of(x);
}

inline double magnitude(double v) {
  return v < 0.0 ? -v : v;  // NaN stays NaN, and a NaN bound never skips anything
}

// Upper bound of every depth the kernels compute for pixels [0, cols] × [0, rows] from a block
// whose double plane value at pixel (0, 0) is `start`: the exact maximum plus kDepthBoundSlack
// of the magnitudes involved, with room for the kernel starting up to 16 pixels away from where
// `start` was taken (its double rounding is below 2^-33 of those magnitudes), plus
// kDepthBoundFloor. Its terms that do not depend on `start` are summed once per piece, so a block
// adds only its own magnitude's share to its start: two dependent operations where the walk
// waits on the answer, not five. (Whole pieces use setup's depth_bound, from their vertices.)
struct DepthBound {
  // The plane's largest rise over the region, plus the slack on the slopes' magnitudes over it
  // and the floor.
  double rest = 0.0;
  DepthBound() = default;
  DepthBound(double dx, double dy, int cols, int rows)
      // Selecting the operand, not the product, compiles to maxsd rather than a branch.
      : rest((dx > 0.0 ? dx : 0.0) * cols + (dy > 0.0 ? dy : 0.0) * rows +
             (magnitude(dx) * (cols + 16) + magnitude(dy) * (rows + 16)) * kDepthBoundSlack +
             kDepthBoundFloor) {}
  double at(double start) const { return start + magnitude(start) * kDepthBoundSlack + rest; }
};

// The largest depth_bound a piece with order key `key` (nearest_first_key) can have: its bits
// with the 16 the key drops all set. -1 (no bound) for keys of negative, infinite or NaN bounds.
inline float key_bound(std::uint16_t key) {
  const std::uint32_t high = static_cast<std::uint16_t>(~key);
  if (high >= 0x7F80u) return -1.0f;
  return std::bit_cast<float>((high << 16) | 0xFFFFu);
}

// True when every block in `blocks` (a bit per block) provably stores depths of at least
// `bound`. Stored 1/w only grows, so once true it stays true for the rest of the tile.
inline bool hiz_covers(TileHiZ& hiz, const TileView& view, std::uint64_t blocks, float bound) {
  if (!(bound >= 0.0f)) return false;
  for (; blocks != 0; blocks &= blocks - 1) {
    if (!(bound <= hiz_block(hiz, view, __builtin_ctzll(blocks)))) return false;
  }
  return true;
}

// True when the triangle's pixels [x0, x1] × [y0, y1] (tile-clamped) all lie in blocks whose
// stored depth is provably at least every depth it computes (its setup's depth_bound).
inline bool hiz_occluded(TileHiZ& hiz, const TileView& view, const TriangleSetup& t, int x0, int y0,
                         int x1, int y1) {
  // The blocks in row-major order, as nested loops would visit them, in one loop over bits.
  return hiz_covers(hiz, view,
                    block_box_bits(block_of(x0 - hiz.tile_x0), block_of(x1 - hiz.tile_x0),
                                   block_of(y0 - hiz.tile_y0), block_of(y1 - hiz.tile_y0)),
                    t.depth_bound);
}

// The blocks of tile (tile_x0, tile_y0) that hold image pixels: every piece's clamped box lies
// in them.
inline std::uint64_t image_blocks(int tile_x0, int tile_y0, int width, int height) {
  const int cols = (width - tile_x0 + kBlockSize - 1) / kBlockSize;
  const int rows = (height - tile_y0 + kBlockSize - 1) / kBlockSize;
  const int bx = cols < kBlocksPerSide ? cols : kBlocksPerSide;
  const int by = rows < kBlocksPerSide ? rows : kBlocksPerSide;
  const std::uint64_t row = bx == kBlocksPerSide ? 0xFFu : (std::uint64_t{1} << bx) - 1;
  std::uint64_t mask = 0;
  for (int y = 0; y < by; ++y) mask |= row << (y * kBlocksPerSide);
  return mask;
}

// ---- tile rasterization ---------------------------------------------------------------------

// The three edges' int64 values at the walked block's origin, stepped by additions from block to
// block (exact, like recomputing them), plus the per-block offsets to each edge's most-inside and
// most-outside pixel centre. With q = floor(E / 256) and an integer offset P, q + P < 0 <=>
// E + 256·P < 0, so the tests below match the per-row int32 values bit for bit.
struct BlockEdges {
  std::int64_t at[3];
  std::int64_t block_dx[3], block_dy[3];  // change per 8-pixel step in x, in y
  std::int64_t inside_max[3];             // 256 · max over the block's pixels of i·Δx + j·Δy
  std::int64_t inside_min[3];             // 256 · min over them
};

inline BlockEdges block_edges_at(const TriangleSetup& t, int bx, int by) {
  BlockEdges b;
  for (int e = 0; e < 3; ++e) {
    const PieceEdge edge = piece_edge(t, e);
    const std::int64_t sx = edge.step_x, sy = edge.step_y;
    b.at[e] = edge.at(bx, by);
    b.block_dx[e] = sx * kBlockSize * kSubpixel;
    b.block_dy[e] = sy * kBlockSize * kSubpixel;
    const std::int64_t sx7 = sx * (kBlockSize - 1) * kSubpixel;
    const std::int64_t sy7 = sy * (kBlockSize - 1) * kSubpixel;
    b.inside_max[e] = (sx7 > 0 ? sx7 : 0) + (sy7 > 0 ? sy7 : 0);
    b.inside_min[e] = (sx7 < 0 ? sx7 : 0) + (sy7 < 0 ? sy7 : 0);
  }
  return b;
}

// True when some edge is negative even at the block's most-inside pixel centre.
inline bool block_rejected(const std::int64_t* at, const BlockEdges& b) {
  return ((at[0] + b.inside_max[0]) | (at[1] + b.inside_max[1]) | (at[2] + b.inside_max[2])) < 0;
}

// A triangle's per-lane constants for its blocks, built once per triangle and tile.
struct BlockLanes {
  vint edge_offset[3];  // per lane: column · step_x + row · step_y, on top of the block's q
  vint edge_dy[3];      // per vector of rows
  vfloat depth_lanes;   // per lane: column · depth_dx
  vfloat id_lanes;
  float depth_step_y = 0.0f;
  DepthBound bound;  // over one block
};

inline BlockLanes block_lanes(const TriangleSetup& t, std::uint32_t id) {
  BlockLanes l;
  const vint column = lane_column();
  for (int e = 0; e < 3; ++e) {
    const PieceEdge edge = piece_edge(t, e);
    l.edge_offset[e] = column * splat_i(edge.step_x);
    if constexpr (kRowsPerVector > 1) {
      l.edge_offset[e] = l.edge_offset[e] + lane_row() * splat_i(edge.step_y);
    }
    l.edge_dy[e] = splat_i(edge.step_y * kRowsPerVector);
  }
  l.depth_lanes = to_float(column) * splat(static_cast<float>(t.depth_dx));
  l.id_lanes = bitcast_f(splat_i(static_cast<std::int32_t>(id)));
  l.depth_step_y = static_cast<float>(t.depth_dy);
  l.bound = DepthBound(t.depth_dx, t.depth_dy, kBlockSize - 1, kBlockSize - 1);
  return l;
}

// Edge value that stands for an edge covering the whole block: positive after any 7 row steps
// (|step_y| < 2^25) and far from overflow.
inline constexpr std::int32_t kInsideEdge = 1 << 30;

// One 8×8 block of one triangle, whose edge values at the block origin are `at` and which no edge
// rejects. Edges that cover the whole block take kInsideEdge; the others are evaluated exactly in
// int32 (see ScreenMapping's guard band for the bounds). Without fragment counting, blocks
// hidden behind the hierarchical Z are skipped.
template <bool kCountFragments>
inline void raster_block(const TriangleSetup& t, const BlockLanes& lanes, const std::int64_t* at,
                         const BlockEdges& edges, int bx, int by, int x0, int x1,
                         const TileView& view, TileHiZ& hiz) {
  const double depth_block = t.depth_origin + t.depth_dx * bx + t.depth_dy * by;
  const int block = hiz_index(bx - hiz.tile_x0, by - hiz.tile_y0);
  // The hierarchical Z first: a hidden block then costs no int32 edge set-up.
  if constexpr (!kCountFragments) {
    if (lanes.bound.at(depth_block) <= static_cast<double>(hiz_block(hiz, view, block))) return;
  }
  vint edge_row[3];
  bool whole = true;  // every edge covers the whole block
  for (int e = 0; e < 3; ++e) {
    // inside <=> edge + bias >= 0 <=> floor((edge + bias) / 256) + i*step_x + j*step_y >= 0,
    // exactly, because the remainder lies in [0, 256).
    // An inside edge takes kInsideEdge and no lane offsets, selected without a branch (as a
    // branch, cachegrind simulated 123k mispredictions on a sponza frame's 506k edges).
    const bool inside = at[e] + edges.inside_min[e] >= 0;
    whole &= inside;
    const std::int32_t keep = static_cast<std::int32_t>(inside) - 1;  // inside: 0, else -1
    const std::int32_t q =
        (static_cast<std::int32_t>(floor_div_subpixel(at[e])) & keep) | (kInsideEdge & ~keep);
    edge_row[e] = splat_i(q) + (lanes.edge_offset[e] & splat_i(keep));
  }
  const float depth_base = static_cast<float>(depth_block);
  const vint lane_x = lane_column() + splat_i(bx);
  const vmask in_x = (lane_x > splat_i(x0 - 1)) & (lane_x < splat_i(x1 + 1));

  // All eight rows, a fixed trip count: rows outside the piece's box hold no pixel centre it
  // covers (its box is that of its vertices), except below the image's last row, in the tile's
  // padding, which no output reads. No branch on coverage per row either: most rows of a block
  // that no edge rejects are covered, and merging an empty mask changes nothing. The row
  // pointers are locals: the vector stores may alias anything, so fields read through `view`
  // would be reloaded every row. A block inside all three edges (29% of those walked on sponza)
  // takes a loop without edge arithmetic: its coverage is `in_x` on every row.
  vfloat farthest = splat(__builtin_inff());
  const auto walk_rows = [&](auto whole_block) {
    const std::size_t stride = view.stride, row_step = stride * kRowsPerVector;
    std::size_t offset = view.at(bx, by);
    float* depth_ptr = view.inv_w + offset;
    float* id_ptr = reinterpret_cast<float*>(view.ids) + offset;
    for (int j = 0; j < kBlockSize; j += kRowsPerVector) {
      vmask covered = in_x;
      if constexpr (!decltype(whole_block)::value) {  // inside every edge <=> their OR is >= 0
        covered = covered & ge_zero(edge_row[0] | edge_row[1] | edge_row[2]);
      }
      if constexpr (kCountFragments) count_fragments(view, offset, covered);
      const vfloat depth = rows_depth(depth_base, lanes.depth_step_y, j, lanes.depth_lanes);
      const vfloat stored = load_rows8(depth_ptr, stride);
      const vmask pass = covered & (depth > stored);
      merge_rows8(depth_ptr, stride, pass, depth);
      store_rows8(id_ptr, stride, pass, lanes.id_lanes);
      // The block's rows as they now are: every one of its 64 pixels passes through here.
      farthest = min(farthest, select(pass, depth, stored));
      if constexpr (!decltype(whole_block)::value) {
        for (int e = 0; e < 3; ++e) edge_row[e] = edge_row[e] + lanes.edge_dy[e];
      }
      offset += row_step;
      depth_ptr += row_step;
      id_ptr += row_step;
    }
  };
  if (whole) {
    walk_rows(std::true_type{});
  } else {
    walk_rows(std::false_type{});
  }
  // The walk has read and merged the whole block, so its bound is known exactly, here: no dirty
  // mark and no re-read of 64 depths by the next piece (the dirty test was the tile stage's most
  // mispredicted branch). The same value the re-read would compute, since min is exact. Taken
  // whether or not a pixel passed: a branch on that (a late result, after every row's compare)
  // held 23% of the block walk's samples (benchmarks/NOTES.md, ninth session).
  hiz.farthest[block] = reduce_min(farthest);
  hiz.dirty &= ~(std::uint64_t{1} << block);
}

// Rows y0..y1 of a narrow triangle, columns x0..x1 of one 8-pixel span per row starting at
// span_x (from the vector holding row y0). Narrow triangles have x deltas under 16 pixels
// (kMaxSpans) and the span starts inside their box, which bounds every edge value in the span
// below 2^30: int32.
template <bool kCountFragments>
inline void raster_span_rows(const TriangleSetup& t, int span_x, int x0, int x1, int y0, int y1,
                             std::uint32_t id, const TileView& view, TileHiZ& hiz) {
  // Rows are walked in vectors from an aligned row, so a vector's rows share a block row. A row
  // of the first or last vector outside [y0, y1] covers nothing, as in raster_block.
  const int y_first = y0 - (y0 - hiz.tile_y0) % kRowsPerVector;
  const vint column = lane_column();
  vint edge[3];
  vint edge_dy[3];  // per vector of rows
  for (int e = 0; e < 3; ++e) {
    const PieceEdge g = piece_edge(t, e);
    edge[e] = splat_i(static_cast<std::int32_t>(floor_div_subpixel(g.at(span_x, y_first)))) +
              column * splat_i(g.step_x);
    if constexpr (kRowsPerVector > 1) edge[e] = edge[e] + lane_row() * splat_i(g.step_y);
    edge_dy[e] = splat_i(g.step_y * kRowsPerVector);
  }
  // Depth is evaluated from row y0, as with one row per vector, for bit-identical results.
  const double depth_start = t.depth_origin + t.depth_dx * span_x + t.depth_dy * y0;
  const vfloat depth_lanes = to_float(column) * splat(static_cast<float>(t.depth_dx));
  const float depth_step_y = static_cast<float>(t.depth_dy);
  const float depth_base = static_cast<float>(depth_start);
  const vint lane_x = column + splat_i(span_x);
  const vmask in_x = (lane_x > splat_i(x0 - 1)) & (lane_x < splat_i(x1 + 1));
  const vfloat id_lanes = bitcast_f(splat_i(static_cast<std::int32_t>(id)));
  int written = 0;
  // No branch on coverage, and row pointers and the tile origin in locals, as in raster_block.
  const int tile_y0 = hiz.tile_y0;
  const std::size_t stride = view.stride, row_step = stride * kRowsPerVector;
  std::size_t offset = view.at(span_x, y_first);
  float* depth_ptr = view.inv_w + offset;
  float* id_ptr = reinterpret_cast<float*>(view.ids) + offset;
  for (int y = y_first; y <= y1; y += kRowsPerVector) {
    vmask covered = in_x & ge_zero(edge[0] | edge[1] | edge[2]);
    if constexpr (kCountFragments) count_fragments(view, offset, covered);
    const vfloat depth = rows_depth(depth_base, depth_step_y, y - y0, depth_lanes);
    const vmask pass = covered & (depth > load_rows8(depth_ptr, stride));
    merge_rows8(depth_ptr, stride, pass, depth);
    store_rows8(id_ptr, stride, pass, id_lanes);
    written |= bits(pass);
    offset += row_step;
    depth_ptr += row_step;
    id_ptr += row_step;
    edge[0] = edge[0] + edge_dy[0];
    edge[1] = edge[1] + edge_dy[1];
    edge[2] = edge[2] + edge_dy[2];
  }
  // The written pixels lie in [x0, x1] × [y0, y1]: at most two blocks per block row, and
  // usually one or two block rows. Marking all of them when any pixel passed costs one bound
  // re-read where a block row got none; tracking rows cost ~4 instructions on every row.
  // No branch on `written`, a late result (after every row's compare): a mask instead.
  const std::uint64_t any_written = std::uint64_t{0} - static_cast<std::uint64_t>(written != 0);
  hiz.dirty |= any_written & block_box_bits(block_of(x0 - hiz.tile_x0), block_of(x1 - hiz.tile_x0),
                                            block_of(y0 - tile_y0), block_of(y1 - tile_y0));
}

// The 8×8 blocks of a triangle's tile-clamped box [x0, x1] × [y0, y1]. The edge values step by
// additions from block to block, and blocks outside an edge are dropped before any int32 or
// depth set-up. Inlined by force: past GCC's size limit, the call and the spills around it cost
// more than the whole-block loop saved (callgrind: +2.1M instructions per sponza frame).
template <bool kCountFragments>
[[gnu::always_inline]] inline void raster_blocks(const TriangleSetup& t, int x0, int x1, int y0,
                                                 int y1, std::uint32_t id, const TileView& view,
                                                 TileHiZ& hiz) {
  const int bx0 = x0 & ~(kBlockSize - 1), by0 = y0 & ~(kBlockSize - 1);
  BlockEdges edges = block_edges_at(t, bx0, by0);
  const BlockLanes lanes = block_lanes(t, id);
  for (int by = by0; by <= y1; by += kBlockSize) {
    std::int64_t at[3] = {edges.at[0], edges.at[1], edges.at[2]};
    bool in_run = false;
    for (int bx = bx0; bx <= x1; bx += kBlockSize) {
      if (!block_rejected(at, edges)) {
        in_run = true;
        raster_block<kCountFragments>(t, lanes, at, edges, bx, by, x0, x1, view, hiz);
      } else if (in_run) {
        // Each edge rejects a prefix or a suffix of the row's blocks (its value changes by the
        // same step from block to block), so the blocks none rejects are contiguous: past them
        // the row has nothing left.
        break;
      }
      for (int e = 0; e < 3; ++e) at[e] += edges.block_dx[e];
    }
    for (int e = 0; e < 3; ++e) edges.at[e] += edges.block_dy[e];
  }
}

// ---- resolve ------------------------------------------------------------------------------

// One attribute plane's values for 8 pixels by id (`fill` where not drawn). Neighbouring pixels
// mostly show the same triangle, so when all 8 ids agree one value is read and broadcast.
inline vint fetch_attribute(const std::uint32_t* plane, vint id, vmask drawn, std::uint32_t fill) {
  const auto* values = reinterpret_cast<const std::int32_t*>(plane);
  const std::int32_t first = first_lane(id);
  if (all(drawn & (id == splat_i(first)))) {
    return splat_i(values[static_cast<std::uint32_t>(first)]);
  }
  const vint background = splat_i(static_cast<std::int32_t>(fill));
  if (!any(drawn)) return background;
  return select(drawn, gather_i(values, id, drawn), background);
}

// What the tile's id plane holds where nothing was drawn (FlatAttributes::payload_is_normal).
inline std::uint32_t background_payload(const FlatAttributes& attributes) {
  return attributes.payload_is_normal ? kNoNormal : kBackgroundId;
}

// The normal codes of pixels whose id-plane values are `payload` (kNoNormal where not drawn):
// the values themselves when the plane holds codes, else looked up by piece id.
inline vint normals_of(const FlatAttributes& attributes, vint payload, vmask drawn) {
  if (attributes.payload_is_normal) {
    return select(drawn, payload, splat_i(static_cast<std::int32_t>(kNoNormal)));
  }
  return fetch_attribute(attributes.normals.data(), payload, drawn, kNoNormal);
}
inline std::uint32_t normal_of(const FlatAttributes& attributes, std::uint32_t payload) {
  return attributes.payload_is_normal ? payload : attributes.normals[payload];
}

// The full-resolution planes of one row of a tile being resolved (null: not resolved).
struct ResolveRow {
  float* depth;
  std::uint32_t* normal;
  std::uint16_t* material;
  // Normal codes, which the next reader takes once, in order (the AO pass, at the centre pixel),
  // go out with non-temporal stores where the row's groups start 16-byte aligned, which skips the
  // read-for-ownership (-30% raster time on sponza at 1080p when they were 24 MB of floats; plain
  // stores of the 8 MB of codes still cost 1.6-2.9 ms of raster, NOTES).
  // Depth too, unless ResolveOutputs::stream_depth is off (its next reader gathers it, on a CPU
  // where that was measured faster from cache). The reduced planes never are (their tile rows are
  // two lines; streaming them measured slower). Rows aligned to a whole vector (any width that is a
  // multiple of 16, since the planes start on a cache line) take one store per vector.
  enum class Stream { kNo, k16, kVector };
  Stream stream_depth, stream_normals;
};

// How a row of `plane` can be streamed: x0 is a multiple of kLanes, so every group of the row
// shares its first one's alignment.
inline ResolveRow::Stream row_stream(const void* first_group) {
  const auto bits = reinterpret_cast<std::uintptr_t>(first_group);
  return (bits & (sizeof(vfloat) - 1)) == 0 ? ResolveRow::Stream::kVector
         : (bits & 15) == 0                 ? ResolveRow::Stream::k16
                                            : ResolveRow::Stream::kNo;
}

// One full group into a plane row, streamed as `how` allows.
inline void store_group(float* p, vfloat v, ResolveRow::Stream how) {
  if (how == ResolveRow::Stream::kVector) {
    stream_aligned(p, v);
  } else if (how == ResolveRow::Stream::k16) {
    stream(p, v);
  } else {
    store(p, v);
  }
}

// Resolves the kLanes pixels from column x of a row (the first `count` of them when kFull is
// false: the image's last group in a row, stored masked, since the next row's pixels may belong
// to another thread's tile).
template <bool kFull>
inline void resolve_group(const TileView* view, const FlatAttributes& attributes,
                          const ResolveRow& row, int x, int y, int count) {
  const vint background = splat_i(static_cast<std::int32_t>(background_payload(attributes)));
  const std::size_t src = view != nullptr ? view->at(x, y) : 0;
  const vint id =
      view != nullptr ? load_i(reinterpret_cast<const std::int32_t*>(view->ids + src)) : background;
  const vmask drawn = !(id == background);
  const vfloat inv_w = view != nullptr ? load(view->inv_w + src) : splat(1.0f);
  const vfloat linear = select(drawn, splat(1.0f) / inv_w, splat(0.0f));
  const vmask lanes = kFull ? vmask{} : mask_first(count);
  if constexpr (kFull) {
    store_group(row.depth + x, linear, row.stream_depth);
  } else {
    store_masked(row.depth + x, lanes, linear);
  }
  if (row.normal != nullptr) {
    const vfloat code = bitcast_f(normals_of(attributes, id, drawn));
    auto* const plane = reinterpret_cast<float*>(row.normal + x);
    if constexpr (kFull) {
      store_group(plane, code, row.stream_normals);
    } else {
      store_masked(plane, lanes, code);
    }
  }
  if (row.material != nullptr) {
    store_u16_first(row.material + x,
                    fetch_attribute(attributes.materials.data(), id, drawn, kNoMaterial),
                    kFull ? kLanes : count);
  }
}

// The full groups [x, x_end) of row y of a drawn tile whose planes are all streamed a whole
// vector at a time and that resolves no materials: the common row (every width that is a multiple
// of 16), without resolve_group's per-group choices. kNormals: normals are resolved; kCodes:
// the id plane holds their codes (FlatAttributes::payload_is_normal). Same values and stores as
// resolve_group.
template <bool kNormals, bool kCodes>
inline void resolve_streamed_row(const TileView& view, const FlatAttributes& attributes,
                                 const ResolveRow& row, int x, int x_end, int y) {
  const vint background = splat_i(static_cast<std::int32_t>(background_payload(attributes)));
  const auto* ids = reinterpret_cast<const std::int32_t*>(view.ids + view.at(x, y));
  const float* inv_w = view.inv_w + view.at(x, y);
  float* depth = row.depth + x;
  auto* normal = reinterpret_cast<float*>(row.normal + x);
  for (int n = (x_end - x) / kLanes; n > 0; --n) {
    const vint id = load_i(ids);
    const vmask drawn = !(id == background);
    stream_aligned(depth, select(drawn, splat(1.0f) / load(inv_w), splat(0.0f)));
    if constexpr (kNormals) {
      // Codes: background lanes already hold kNoNormal.
      stream_aligned(normal, bitcast_f(kCodes ? id : normals_of(attributes, id, drawn)));
      normal += kLanes;
    }
    ids += kLanes;
    inv_w += kLanes;
    depth += kLanes;
  }
}

// Linear depth = 1 / (1/w), face normals and material ids for one tile, read from `view` (null:
// nothing was drawn into the tile); background gets 0 (and kNoMaterial). Output rows are tight
// (stride = width). Ends with a store fence: other threads read the normals next.
inline void resolve_tile(const TileView* view, const RasterTargets& targets,
                         const FlatAttributes& attributes, int tx, int ty,
                         const ResolveOutputs& out) {
  const int width = targets.width;
  const int x0 = tx * kTileSize, y0 = ty * kTileSize;
  const int x1 = x0 + kTileSize < width ? x0 + kTileSize : width;
  const int y1 = y0 + kTileSize < targets.height ? y0 + kTileSize : targets.height;
  for (int y = y0; y < y1; ++y) {
    // Row pointers in a local: the stores may alias `out`'s fields, which GCC would reload.
    const std::size_t dst = static_cast<std::size_t>(y) * width;
    const auto plane = [dst](auto* p) { return p != nullptr ? p + dst : nullptr; };
    ResolveRow row{plane(out.depth), plane(out.normal), plane(out.material),
                   ResolveRow::Stream::kNo, ResolveRow::Stream::kNo};
    if (out.stream_depth) row.stream_depth = row_stream(row.depth + x0);
    if (row.normal != nullptr) row.stream_normals = row_stream(row.normal + x0);
    int x = x0;
    const int x_full = x0 + (x1 - x0) / kLanes * kLanes;
    const bool streamed =
        view != nullptr && row.material == nullptr &&
        row.stream_depth == ResolveRow::Stream::kVector &&
        (row.normal == nullptr || row.stream_normals == ResolveRow::Stream::kVector);
    if (streamed && row.normal == nullptr) {
      resolve_streamed_row<false, false>(*view, attributes, row, x, x_full, y);
      x = x_full;
    } else if (streamed && attributes.payload_is_normal) {
      resolve_streamed_row<true, true>(*view, attributes, row, x, x_full, y);
      x = x_full;
    } else if (streamed) {
      resolve_streamed_row<true, false>(*view, attributes, row, x, x_full, y);
      x = x_full;
    }
    for (; x + kLanes <= x1; x += kLanes) resolve_group<true>(view, attributes, row, x, y, kLanes);
    if (x < x1) resolve_group<false>(view, attributes, row, x, y, x1 - x);
  }
  stream_fence();
}

// ---- reduced resolve ----------------------------------------------------------------------

// Where the reduced resolve reads full row fy from column fx on, as `depth` (the first pixel's
// 1/w) and `ids` (whose value `background` marks an undrawn pixel): the frame's visibility buffer
// after the tile stage (background where a tile was never drawn into) ...
struct VisibilityRows {
  const RasterTargets& targets;
  std::uint32_t background = kBackgroundId;
  // False when the row segment lies in an untouched tile (all background).
  bool operator()(int fx, int fy, const float*& depth, const std::uint32_t*& ids) const {
    const std::size_t tile = static_cast<std::size_t>(fy / kTileSize) * targets.tiles_x +
                             static_cast<std::size_t>(fx / kTileSize);
    if (targets.tile_written[tile] == 0) return false;
    const std::size_t at =
        static_cast<std::size_t>(fy) * targets.stride + static_cast<std::size_t>(fx);
    depth = targets.inv_w.data() + at;
    ids = targets.ids.data() + at;
    return true;
  }
};

// ... or, inside the tile task, the tile just rasterized, from its scratch (in L1/L2). Its linear
// depth is computed again, by the same division as resolve_tile's: reading back what the resolve
// stored would fetch it from memory, since the full depth plane is streamed past the cache.
struct TileRows {
  const TileView& view;
  std::uint32_t background;  // background_payload
  bool operator()(int fx, int fy, const float*& depth, const std::uint32_t*& ids) const {
    depth = view.inv_w + view.at(fx, fy);
    ids = view.ids + view.at(fx, fy);
    return true;
  }
};

// One reduced pixel, any block shape: the first nearest foreground pixel in scan order, with
// linear depth computed exactly as resolve_tile does.
template <class Rows>
inline void reduced_pixel(const Rows& rows, const FlatAttributes& attributes,
                          const ReducedOutputs& out, int x, int y_begin, int y_end, std::size_t o) {
  float nearest = __builtin_inff();
  std::uint32_t chosen = kBackgroundId;
  const int fx_begin = out.columns[x], fx_end = out.columns[x + 1];
  for (int fy = y_begin; fy < y_end; ++fy) {
    // Pixel by pixel: after the tiles, an unaligned block may straddle a tile border.
    for (int fx = fx_begin; fx < fx_end; ++fx) {
      const float* depth = nullptr;
      const std::uint32_t* ids = nullptr;
      if (!rows(fx, fy, depth, ids)) continue;
      const std::uint32_t id = *ids;
      const float z = id == rows.background ? 0.0f : 1.0f / *depth;
      if (z > 0.0f && z < nearest) {
        nearest = z;
        chosen = id;
      }
    }
  }
  const bool found = nearest < __builtin_inff();
  out.depth[o] = found ? nearest : 0.0f;
  if (out.normal != nullptr) out.normal[o] = found ? normal_of(attributes, chosen) : kNoNormal;
}

// kLanes reduced pixels from x0 of an aligned row. kFactor · kLanes divides the tile size, so
// the group's pixels of one full row lie in one tile.
template <int kFactor, class Rows>
inline void reduced_group(const Rows& rows, const FlatAttributes& attributes,
                          const ReducedOutputs& out, int x0, int y_begin, int y_end,
                          std::size_t o) {
  static_assert(kFactor == 2 || kFactor == 4);
  static_assert(kTileSize % (kFactor * kLanes) == 0);
  const int fx0 = kFactor * x0;
  const vfloat infinity = splat(__builtin_inff()), zero = splat(0.0f), one = splat(1.0f);
  const vint background = splat_i(static_cast<std::int32_t>(rows.background));
  vfloat nearest = infinity;
  vint chosen = background;
  for (int fy = y_begin; fy < y_end; ++fy) {
    const float* row_depth = nullptr;
    const std::uint32_t* row_ids = nullptr;
    if (!rows(fx0, fy, row_depth, row_ids)) continue;  // all background: nothing to take
    vfloat depth[kFactor], id[kFactor];  // in memory order, then by position in the block
    for (int v = 0; v < kFactor; ++v) {
      const std::size_t at = static_cast<std::size_t>(v) * kLanes;
      const vint ids = load_i(reinterpret_cast<const std::int32_t*>(row_ids + at));
      depth[v] = select(!(ids == background), one / load(row_depth + at), zero);
      id[v] = bitcast_f(ids);
    }
    vfloat pixel[kFactor], pixel_id[kFactor];  // [k]: the block's k-th pixel in this row
    if constexpr (kFactor == 2) {
      deinterleave(depth[0], depth[1], pixel[0], pixel[1]);
      deinterleave(id[0], id[1], pixel_id[0], pixel_id[1]);
    } else {
      vfloat e0, o0, e1, o1;
      deinterleave(depth[0], depth[1], e0, o0);
      deinterleave(depth[2], depth[3], e1, o1);
      deinterleave(e0, e1, pixel[0], pixel[2]);
      deinterleave(o0, o1, pixel[1], pixel[3]);
      deinterleave(id[0], id[1], e0, o0);
      deinterleave(id[2], id[3], e1, o1);
      deinterleave(e0, e1, pixel_id[0], pixel_id[2]);
      deinterleave(o0, o1, pixel_id[1], pixel_id[3]);
    }
    for (int k = 0; k < kFactor; ++k) {
      const vmask take = (pixel[k] > zero) & (pixel[k] < nearest);
      nearest = select(take, pixel[k], nearest);
      chosen = select(take, bitcast_i(pixel_id[k]), chosen);
    }
  }
  const vmask found = nearest < infinity;
  store(out.depth + o, select(found, nearest, zero));
  if (out.normal != nullptr) {
    store_i(reinterpret_cast<std::int32_t*>(out.normal + o), normals_of(attributes, chosen, found));
  }
}

// Reduced pixels [x_begin, x_end) of reduced row y, whose blocks span full rows
// [y_begin, y_end): whole groups where the columns are aligned, then pixel by pixel.
template <class Rows>
inline void reduced_span(const Rows& rows, const FlatAttributes& attributes,
                         const ReducedOutputs& out, int y, int x_begin, int x_end, int y_begin,
                         int y_end) {
  const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width);
  int x = x_begin;
  if (out.aligned_columns && out.factor == 2) {
    for (; x + kLanes <= x_end; x += kLanes) {
      reduced_group<2>(rows, attributes, out, x, y_begin, y_end, row + x);
    }
  } else if (out.aligned_columns && out.factor == 4) {
    for (; x + kLanes <= x_end; x += kLanes) {
      reduced_group<4>(rows, attributes, out, x, y_begin, y_end, row + x);
    }
  }
  for (; x < x_end; ++x) {
    reduced_pixel(rows, attributes, out, x, y_begin, y_end, row + static_cast<std::size_t>(x));
  }
}

inline void resolve_reduced_row(const RasterTargets& targets, const FlatAttributes& attributes,
                                const ReducedOutputs& out, int y, int y_begin, int y_end) {
  reduced_span(VisibilityRows{targets}, attributes, out, y, 0, out.width, y_begin, y_end);
}

// The reduced pixels of tile (tx, ty) when the reduction is fused into the tile task: the
// factor divides the tile and both image sides, so every block lies inside one tile. `view` is
// null for a tile nothing was drawn into.
inline void reduce_tile(const TileView* view, const FlatAttributes& attributes,
                        const ReducedOutputs& out, int tx, int ty) {
  const int f = out.factor, per_tile = kTileSize / f;
  const int x_begin = tx * per_tile, y_begin = ty * per_tile;
  const int x_end = x_begin + per_tile < out.width ? x_begin + per_tile : out.width;
  const int y_end = y_begin + per_tile < out.height ? y_begin + per_tile : out.height;
  for (int y = y_begin; y < y_end; ++y) {
    if (view == nullptr) {
      const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width);
      for (int x = x_begin; x < x_end; ++x) {
        out.depth[row + x] = 0.0f;
        if (out.normal != nullptr) out.normal[row + x] = kNoNormal;
      }
      continue;
    }
    reduced_span(TileRows{*view, background_payload(attributes)}, attributes, out, y, x_begin,
                 x_end, f * y, f * y + f);
  }
}

// ---- tile stage ---------------------------------------------------------------------------

// The cache lines a tile's resolve and reduction will store to with ordinary stores, fetched
// for writing a few at a time while the tile's pieces are drawn, so that each line's
// read-for-ownership overlaps the drawing instead of stalling the stores. Only when the tile
// also fills a reduced G-buffer (the reduced planes, and full-resolution depth where it is not
// streamed): sponza 1080p, tiles −5 to −8% at half and quarter resolution when depth was never
// streamed; at full resolution, with only depth to fetch, it measured 4% slower on the Xeon and
// slower than streaming depth on the Zen 5 (benchmarks/NOTES.md).
class OutputPrefetch {
 public:
  // `stride` and `row_values` count 4-byte values (floats or normal codes).
  void add(const void* first_row, std::size_t stride, int rows, int row_values) {
    if (regions_ == kMaxRegions || rows <= 0 || row_values <= 0) return;
    Region& r = region_[regions_++];
    const auto begin = reinterpret_cast<std::uintptr_t>(first_row);
    const auto end = begin + static_cast<std::uintptr_t>(row_values) * 4;
    // The row's first line: stepped back from the pointer itself, not made from an integer.
    r.first = static_cast<const char*>(first_row) - (begin & std::uintptr_t{63});
    r.lines =
        static_cast<int>(((end + 63) & ~std::uintptr_t{63}) - (begin & ~std::uintptr_t{63})) / 64;
    r.stride = stride * 4;
    r.rows = rows;
  }
  // Fetches the next `count` lines.
  void step(int count) {
    for (; count > 0 && region_index_ < regions_; --count) {
      const Region& r = region_[region_index_];
      __builtin_prefetch(
          r.first + static_cast<std::size_t>(row_) * r.stride + std::size_t{64} * line_, 1);
      if (++line_ == r.lines) {
        line_ = 0;
        if (++row_ == r.rows) {
          row_ = 0;
          ++region_index_;
        }
      }
    }
  }

 private:
  struct Region {
    const char* first = nullptr;
    std::size_t stride = 0;  // bytes
    int rows = 0, lines = 0;
  };
  static constexpr int kMaxRegions = 3;  // depth, reduced depth and normals
  Region region_[kMaxRegions];
  int regions_ = 0, region_index_ = 0, row_ = 0, line_ = 0;
};

inline OutputPrefetch output_prefetch(const RasterTargets& targets, const ResolveOutputs& out,
                                      int tx, int ty) {
  OutputPrefetch p;
  if (out.reduced == nullptr) return p;
  const int width = targets.width;
  const int x0 = tx * kTileSize, y0 = ty * kTileSize;
  const int cols = (x0 + kTileSize < width ? x0 + kTileSize : width) - x0;
  const int rows = (y0 + kTileSize < targets.height ? y0 + kTileSize : targets.height) - y0;
  if (!out.stream_depth) {  // streamed lines need no fetch
    p.add(out.depth + static_cast<std::size_t>(y0) * width + x0, static_cast<std::size_t>(width),
          rows, cols);
  }
  const ReducedOutputs& r = *out.reduced;
  const int f = r.factor, per_tile = kTileSize / f;
  const int rx = tx * per_tile, ry = ty * per_tile;
  const int rcols = (rx + per_tile < r.width ? rx + per_tile : r.width) - rx;
  const int rrows = (ry + per_tile < r.height ? ry + per_tile : r.height) - ry;
  const std::size_t at = static_cast<std::size_t>(ry) * r.width + rx;
  p.add(r.depth + at, static_cast<std::size_t>(r.width), rrows, rcols);
  if (r.normal != nullptr) p.add(r.normal + at, static_cast<std::size_t>(r.width), rrows, rcols);
  return p;
}

inline constexpr std::size_t kPrefetchAhead = 4;  // pieces; 2.3% off the tile stage
// Nearest first, the setups are fetched in no address order, so further ahead.
inline constexpr std::size_t kSortedPrefetchAhead = 16;
inline constexpr int kOutputLinesPerPiece = 4;  // see OutputPrefetch; 2 and 8 no better

// Drawing nearest first pays where pieces overlap: up to this summed box area (pixels, the
// boxes clipped to the tile) a tile keeps submission order, walking its bins directly without
// gathering or sorting them. Twice the tile: sponza at 1080p (about 7 samples per pixel) sorts
// 481 of its 510 tiles; builtin:city:408 seen from above (3.6% of pairs hidden even when
// sorted) sorts 64 and keeps 99.6% of what sorting every tile hid.
inline constexpr std::uint64_t kNearestFirstArea = std::uint64_t{2} * kTileSize * kTileSize;
// ... and tiles of tiny pieces keep it too (mean box area under this, pixels): hiding one saves
// little, while sorting costs the same per piece and fetches the setups out of address order.
inline constexpr std::uint64_t kNearestFirstMeanArea = 16;

// How many pieces tile `tile` holds over all chunks, and their summed box area. The chunks whose
// bin for the tile is not empty go to scratch.bins, and the first line of each bin is fetched
// while the rest are looked up: order_tile_pieces reads them next, one short run per chunk, in
// no order a hardware prefetcher follows.
struct TileLoad {
  std::size_t pieces = 0;
  std::uint64_t area = 0;
};
inline TileLoad tile_load(const std::vector<Chunk>& chunks, int tx, int ty, int tile,
                          TileScratch& scratch) {
  TileLoad load;
  if (scratch.bins.size() < chunks.size()) scratch.bins.resize(chunks.size());
  TileBin* bins = scratch.bins.data();
  std::size_t count = 0;
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    const Chunk& chunk = chunks[c];
    // A chunk's triangles are neighbours in submission order, mostly near each other on screen:
    // its tile box skips it without touching its per-tile arrays (scattered over 2 KB each).
    if (chunk.misses_tile(tx, ty)) continue;
    const std::uint32_t begin = chunk.bin_start[tile], end = chunk.bin_start[tile + 1];
    if (begin == end) continue;
    __builtin_prefetch(chunk.bin_items.data() + begin);
    bins[count++] = {static_cast<std::uint32_t>(c), begin, end};
    load.pieces += end - begin;
    load.area += chunk.bin_area[tile];
  }
  scratch.bin_count = count;
  return load;
}

// The tile's `count` pieces from its bins (tile_load) into scratch.order, each as key << 48 |
// chunk << 16 | local, in submission order or, with `nearest_first`, sorted by their order keys
// (nearest_first_key, carried in the bin items) with ties in submission order. Visibility does
// not depend on the order (the strict `>` keeps the largest 1/w), except which of two pieces
// wins an exact tie, and the order is a function of the tile's pieces alone, so it is the same
// for any thread count.
// The sort is a stable counting sort on the key's offset from the tile's smallest key: one pass
// when the tile's keys span at most kOnePassKeys values (sponza 1080p: 462 of its 481 sorted
// tiles), two 8-bit passes otherwise. Both give the order a full 16-bit radix sort gives. One
// pass instead of two, and no histogram increments in the gather loop: sponza's gather and sort
// went from 7.3M to 5.1M instructions a frame and from 22k to 9k mispredicted branches (AVX2,
// callgrind).
inline constexpr std::uint32_t kOnePassKeys = 1024;

inline void order_tile_pieces(const std::vector<Chunk>& chunks, std::size_t count,
                              bool nearest_first, TileScratch& scratch) {
  // Grown, never shrunk: resize zero-fills whatever it adds, which every larger tile paid again.
  if (scratch.order.size() < count) {
    scratch.order.resize(count);
    scratch.order_swap.resize(count);
  }
  std::uint64_t* in = scratch.order.data();
  std::uint32_t low_key = 0xFFFFu, high_key = 0;
  std::size_t n = 0;
  for (std::size_t b = 0; b < scratch.bin_count; ++b) {
    const TileBin bin = scratch.bins[b];
    const std::uint32_t* items = chunks[bin.chunk].bin_items.data();
    const std::uint64_t chunk_bits = std::uint64_t{bin.chunk} << 16;
    for (std::uint32_t k = bin.begin; k < bin.end; ++k) {
      const std::uint32_t item = items[k];  // key << 16 | local
      const std::uint32_t key = item >> 16;
      low_key = key < low_key ? key : low_key;
      high_key = key > high_key ? key : high_key;
      in[n++] = (std::uint64_t{key} << 48) | chunk_bits | (item & 0xFFFF);
    }
  }
  if (!nearest_first) return;
  std::uint64_t* out = scratch.order_swap.data();
  const std::uint32_t span = high_key - low_key + 1;  // >= 1: count >= 2 when sorting
  const auto offset = [low_key](std::uint64_t entry) {
    return static_cast<std::uint32_t>(entry >> 48) - low_key;
  };
  if (span <= kOnePassKeys) {
    std::uint32_t start[kOnePassKeys + 1];
    for (std::uint32_t d = 0; d <= span; ++d) start[d] = 0;
    for (std::size_t i = 0; i < count; ++i) ++start[offset(in[i]) + 1];
    for (std::uint32_t d = 0; d < span; ++d) start[d + 1] += start[d];
    for (std::size_t i = 0; i < count; ++i) out[start[offset(in[i])]++] = in[i];
    std::swap(scratch.order, scratch.order_swap);
    return;
  }
  std::uint32_t low[257], high[257];
  for (int d = 0; d < 257; ++d) low[d] = high[d] = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t o = offset(in[i]);
    ++low[(o & 0xFF) + 1];
    ++high[(o >> 8) + 1];
  }
  for (int d = 0; d < 256; ++d) {
    low[d + 1] += low[d];
    high[d + 1] += high[d];
  }
  for (std::size_t i = 0; i < count; ++i) out[low[offset(in[i]) & 0xFF]++] = in[i];
  for (std::size_t i = 0; i < count; ++i) in[high[offset(out[i]) >> 8]++] = out[i];
}

// The chunk and chunk-local index of an order entry (key << 48 | chunk << 16 | local).
inline const Chunk& piece_chunk(const std::vector<Chunk>& chunks, std::uint64_t entry) {
  return chunks[(entry >> 16) & 0xFFFFFFFFu];
}
inline std::uint32_t piece_local(std::uint64_t entry) {
  return static_cast<std::uint32_t>(entry & 0xFFFF);
}
inline const TriangleSetup& piece_setup(const std::vector<Chunk>& chunks, std::uint64_t entry) {
  return piece_chunk(chunks, entry).setups[piece_local(entry)];
}
inline std::uint32_t piece_id(const std::vector<Chunk>& chunks, std::uint64_t entry) {
  return piece_chunk(chunks, entry).first_id + piece_local(entry);
}
// The piece's normal code, in frames that compute attributes.
inline const std::uint32_t& piece_normal(const std::vector<Chunk>& chunks, std::uint64_t entry) {
  return piece_chunk(chunks, entry).normals[piece_local(entry)];
}
// Starts fetching what drawing the piece reads first: its setup and, where the tile stores codes,
// its normal code.
inline void prefetch_piece(const std::vector<Chunk>& chunks, std::uint64_t entry,
                           const FlatAttributes& attributes) {
  __builtin_prefetch(&piece_setup(chunks, entry));
  if (attributes.payload_is_normal) __builtin_prefetch(&piece_normal(chunks, entry));
}
// What the piece writes to the tile's id plane: its id, or its normal code (payload_is_normal).
inline std::uint32_t piece_payload(const std::vector<Chunk>& chunks, std::uint64_t entry,
                                   const FlatAttributes& attributes) {
  return attributes.payload_is_normal ? piece_normal(chunks, entry) : piece_id(chunks, entry);
}

template <bool kCountFragments>
inline void raster_tile(const std::vector<Chunk>& chunks, int tx, int ty, RasterTargets& targets,
                        TileScratch& scratch, const FlatAttributes& attributes,
                        const ResolveOutputs& out) {
  const int tile = ty * targets.tiles_x + tx;
  const int tile_x0 = tx * kTileSize, tile_y0 = ty * kTileSize;
  const TileLoad work = tile_load(chunks, tx, ty, tile, scratch);
  const std::size_t count = work.pieces;
  targets.tile_written[tile] = count != 0 ? 1 : 0;
  if (count == 0) {  // empty tiles cost nothing but writing their background
    resolve_tile(nullptr, targets, attributes, tx, ty, out);
    if (out.reduced != nullptr) {
      reduce_tile(nullptr, attributes, *out.reduced, tx, ty);
    }
    return;
  }

  const std::size_t first = static_cast<std::size_t>(tile_y0) * targets.stride + tile_x0;
  TileView view;
  view.x0 = tile_x0;
  view.y0 = tile_y0;
  if constexpr (kCountFragments) {
    view.inv_w = targets.inv_w.data() + first;
    view.ids = targets.ids.data() + first;
    view.fragments = targets.fragments.data() + first;
    view.stride = targets.stride;
  } else {
    // The frame's buffers are 16 MB at 1080p and out of cache by the time a tile starts, so
    // clearing them in place read every line first; the scratch stays in L1/L2.
    view.inv_w = scratch.inv_w;
    view.ids = scratch.ids;
    view.stride = kTileSize;
  }
  const bool nearest_first =
      count >= 2 && work.area > kNearestFirstArea && work.area >= kNearestFirstMeanArea * count;
  scratch.tiles_nearest_first += nearest_first ? 1 : 0;
  order_tile_pieces(chunks, count, nearest_first, scratch);
  const std::uint64_t* order = scratch.order.data();
  // Setups are scattered over their chunks (one line each, 7.7 MB on sponza), and the first load
  // of one was the kernel's hottest instruction: fetch a few pieces ahead, further in nearest-
  // first order, which visits them in no address order. The first `ahead` are fetched here,
  // before the scratch is cleared, which the loop's look-ahead never reached.
  const std::size_t ahead = nearest_first ? kSortedPrefetchAhead : kPrefetchAhead;
  for (std::size_t k = 0; k < ahead && k < count; ++k) prefetch_piece(chunks, order[k], attributes);
  const float clear_depth = targets.clear_inv_w;
  const std::uint32_t clear_payload = background_payload(attributes);
  for (int y = 0; y < kTileSize; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * view.stride;
    for (int x = 0; x < kTileSize; ++x) {
      view.inv_w[row + x] = clear_depth;
      view.ids[row + x] = clear_payload;
      if constexpr (kCountFragments) view.fragments[row + x] = 0;
    }
  }
  TileHiZ hiz;
  hiz_clear(hiz, tile_x0, tile_y0, clear_depth);
  scratch.pieces += count;
  OutputPrefetch prefetch_out = output_prefetch(targets, out, tx, ty);
  const std::uint64_t tile_blocks = image_blocks(tile_x0, tile_y0, targets.width, targets.height);
  // Nearest first: once the whole tile lies in front of piece k's bound, every later piece is
  // hidden too (their bounds are no larger). Tried at k = 8, 16, 32, 64 and every 64th after.
  std::size_t next_stop_test = nearest_first && !kCountFragments ? 8 : count;
  for (std::size_t k = 0; k < count; ++k) {
    prefetch_out.step(kOutputLinesPerPiece);
    if constexpr (!kCountFragments) {
      if (k == next_stop_test) {
        next_stop_test = k < 64 ? 2 * k : k + 64;
        if (hiz_covers(hiz, view, tile_blocks,
                       key_bound(static_cast<std::uint16_t>(order[k] >> 48)))) {
          scratch.pieces_hidden += count - k;
          break;
        }
      }
    }
    if (k + ahead < count) prefetch_piece(chunks, order[k + ahead], attributes);
    const TriangleSetup& t = piece_setup(chunks, order[k]);
    const int x0 = t.min_x > tile_x0 ? t.min_x : tile_x0;
    const int y0 = t.min_y > tile_y0 ? t.min_y : tile_y0;
    const int x1 = t.max_x < tile_x0 + kTileSize - 1 ? t.max_x : tile_x0 + kTileSize - 1;
    const int y1 = t.max_y < tile_y0 + kTileSize - 1 ? t.max_y : tile_y0 + kTileSize - 1;
    // Fragment counts include hidden pixels, so only the plain kernel uses the hierarchical Z.
    if constexpr (!kCountFragments) {
      if (hiz_occluded(hiz, view, t, x0, y0, x1, y1)) {
        ++scratch.pieces_hidden;
        continue;
      }
    }
    const std::uint32_t id = piece_payload(chunks, order[k], attributes);
    if (t.spans != 0) {
      // Narrow: 8-pixel spans side by side, kept inside this tile. They cover disjoint columns
      // (one moved left to stay in the tile masks the lanes of its neighbour), so no pixel is
      // drawn or counted twice, and each starts inside the piece's box.
      const int last = tile_x0 + kTileSize - kSpanPixels;
      for (int begin = x0; begin <= x1; begin += kSpanPixels) {
        const int end = x1 < begin + kSpanPixels - 1 ? x1 : begin + kSpanPixels - 1;
        raster_span_rows<kCountFragments>(t, begin < last ? begin : last, begin, end, y0, y1, id,
                                          view, hiz);
      }
      continue;
    }
    raster_blocks<kCountFragments>(t, x0, x1, y0, y1, id, view, hiz);
  }
  // Resolved while the tile is still in cache.
  resolve_tile(&view, targets, attributes, tx, ty, out);
  if (out.reduced != nullptr) {
    reduce_tile(&view, attributes, *out.reduced, tx, ty);
  }
  if (!kCountFragments && out.keep_visibility) {
    // The visibility buffer stays for Rasterizer::resolve_reduced. Streaming stores: the lines
    // go to memory without being read first.
    for (int y = 0; y < kTileSize; ++y) {
      const std::size_t src = static_cast<std::size_t>(y) * kTileSize;
      const std::size_t dst = first + static_cast<std::size_t>(y) * targets.stride;
      for (int x = 0; x < kTileSize; x += kLanes) {
        stream(targets.inv_w.data() + dst + x, load(scratch.inv_w + src + x));
        stream(reinterpret_cast<float*>(targets.ids.data() + dst + x),
               load(reinterpret_cast<const float*>(scratch.ids + src + x)));
      }
    }
    stream_fence();
  }
}
