// softao — triangle setup: culling, clipping (near plane always, guard band only when a vertex
// would overflow fixed point), snapping, edge functions, depth plane, and binning into tiles.
//
// Scalar code (integer edge functions, double depth planes) compiled once per instruction set:
// included inside namespace softao::raster::<isa> by setup_scalar.cpp, setup_avx2.cpp and
// setup_avx512.cpp, whose flags let the compiler use three-operand VEX forms, pminsd/pmaxsd and
// its own vectorization of neighbouring operations (6% fewer instructions with AVX2, bin stage
// -0.4 ms on sponza: benchmarks/NOTES.md). Every path rounds alike (IEEE double, no
// contraction), so all give the same setups.

namespace {

struct ClipVertex {
  double x, y, w;  // clip space (z is not needed: depth is 1/w)
  int original;    // 0..2 for an unclipped input vertex, -1 for one made by clipping
};

// Snapped screen vertex as the edge setup consumes it.
struct ScreenVertex {
  std::int32_t x, y;
  float inv_w;
};

// floor(value / 256): an arithmetic shift (well defined for negative values since C++20).
std::int32_t floor_div_subpixel(std::int32_t value) {
  return value >> kSubpixelBits;
}

// Sutherland-Hodgman against one plane d(v) >= 0. The intersection is always computed from the
// inside vertex towards the outside one, so two triangles sharing a clipped edge get the very
// same new vertex (no cracks along clipped edges).
template <typename Distance>
int clip_polygon(const ClipVertex* in, int n, ClipVertex* out, Distance distance) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % n];
    const double da = distance(a), db = distance(b);
    if (da >= 0.0) out[m++] = a;
    if ((da >= 0.0) != (db >= 0.0)) {
      const ClipVertex& inside = da >= 0.0 ? a : b;
      const ClipVertex& outside = da >= 0.0 ? b : a;
      const double di = da >= 0.0 ? da : db, dout = da >= 0.0 ? db : da;
      const double t = di / (di - dout);
      out[m++] = {inside.x + t * (outside.x - inside.x), inside.y + t * (outside.y - inside.y),
                  inside.w + t * (outside.w - inside.w), -1};
    }
  }
  return m;
}

// A setup is read only by the tile stage, after every chunk is set up, and a frame's setups
// (7.7 MB on sponza) are out of cache by then: non-temporal stores skip reading each line from
// memory before writing it. Two 32-byte stores where AVX has them: bin 3.79 -> 3.49 ms against
// four 16-byte ones on sponza (AVX-512 build; 3.74 -> 3.46 with AVX2), while one 64-byte store
// was slower than either (its load from the just-assembled record waits on every field's store).
inline void store_streaming(TriangleSetup* destination, const TriangleSetup& setup) {
#if defined(__AVX__)
  static_assert(sizeof(TriangleSetup) == 64 && alignof(TriangleSetup) == 64);
  const auto* from = reinterpret_cast<const __m256i*>(&setup);
  auto* to = reinterpret_cast<__m256i*>(destination);
  _mm256_stream_si256(to, _mm256_load_si256(from));
  _mm256_stream_si256(to + 1, _mm256_load_si256(from + 1));
#elif defined(__SSE2__)
  static_assert(sizeof(TriangleSetup) % 16 == 0 && alignof(TriangleSetup) % 16 == 0);
  const auto* from = reinterpret_cast<const __m128i*>(&setup);
  auto* to = reinterpret_cast<__m128i*>(destination);
  for (std::size_t i = 0; i < sizeof(TriangleSetup) / 16; ++i) {
    _mm_stream_si128(to + i, _mm_load_si128(from + i));
  }
#else
  *destination = setup;
#endif
}

#include "piece_edges.inl"

// A triangle's three vertices in the frame's VertexBuffer.
struct VertexIds {
  std::size_t v[3];
};

// What the per-triangle loop needs of one instance, copied so that it stays in registers across
// the stores of a chunk (which the compiler must otherwise assume may alias the instance).
struct InstanceState {
  std::size_t first_vertex;
  std::uint32_t material;
  bool cull_back, mirrored;
};

class ChunkBuilder {
 public:
  ChunkBuilder(const SetupFrame& frame, Chunk& chunk)
      : chunk_(chunk),
        mapping_(frame.mapping),
        vertex_(frame.vertices->records.data()),
        last_x_(frame.width - 1),
        last_y_(frame.height - 1),
        tiles_x_(frame.tiles_x),
        attributes_(frame.attributes),
        setups_(chunk.setups.data()),
        order_keys_(chunk.order_keys.data()),
        faces_(chunk.faces.data()),
        bin_area_(chunk.bin_area.data()),
        bin_count_(chunk.bin_start.data() + 1),
        setup_capacity_(chunk.setups.size()),
        pairs_(chunk.scratch_pairs.data()),
        pair_capacity_(chunk.scratch_pairs.size()) {}

  // Triangles [begin, end) of the global order, all of `instance`.
  void instance_triangles(const InstanceRange& instance, std::size_t begin, std::size_t end) {
    const InstanceState state{instance.first_vertex, instance.material, instance.cull_back,
                              instance.mirrored};
    const std::uint32_t* index =
        instance.mesh->indices.data() + 3 * (begin - instance.first_triangle);
    // Vertex indices are checked as they are read (a max over the range, while it is in cache):
    // a hand-built scene with a bad one gets an error from render, not an out-of-bounds read.
    std::uint32_t largest = 0;
    for (std::size_t k = 0; k < 3 * (end - begin); ++k) largest = std::max(largest, index[k]);
    if (largest >= instance.mesh->positions.size()) {
      if (chunk_.bad_mesh == nullptr) {
        chunk_.bad_mesh = instance.mesh;
        chunk_.bad_index = largest;
      }
      return;
    }
    for (std::size_t g = begin; g < end; ++g, index += 3) triangle(state, index);
  }

  // Writes the counters back; returns how many (tile, local) pairs scratch_pairs holds.
  std::size_t finish() {
    chunk_.setup_count = setup_count_;
    chunk_.rasterized = setup_count_;  // every binned piece got exactly one setup
    chunk_.dropped = dropped_;
    chunk_.culled = culled_;
    return pair_count_;
  }

 private:
  void triangle(const InstanceState& instance, const std::uint32_t* index) {
    const VertexIds ids{{instance.first_vertex + index[0], instance.first_vertex + index[1],
                         instance.first_vertex + index[2]}};
    const std::size_t* i = ids.v;
    const VertexRecord &r0 = vertex_[i[0]], &r1 = vertex_[i[1]], &r2 = vertex_[i[2]];
    const std::int32_t c0 = r0.outcode, c1 = r1.outcode, c2 = r2.outcode;
    const std::int32_t any = c0 | c1 | c2;
    if (any & kNonFinite) {
      ++dropped_;
      return;
    }
    constexpr std::int32_t kFrustum = kBehindNear | kBeyondFar | kLeft | kRight | kBelow | kAbove;
    if (c0 & c1 & c2 & kFrustum) {
      ++culled_;
      return;
    }
    if ((any & (kBehindNear | kOutsideGuard)) == 0) {
      const ScreenVertex s0 = screen_vertex(r0), s1 = screen_vertex(r1), s2 = screen_vertex(r2);
      const std::int64_t area = signed_area(s0, s1, s2);
      if (area == 0) {
        ++dropped_;
        return;
      }
      // y points down on screen: a counter-clockwise triangle (as seen) has negative area.
      const bool front = (area < 0) != instance.mirrored;
      if (instance.cull_back && !front) {
        ++culled_;
        return;
      }
      if (!emit(s0, s1, s2, area, ids, instance.material)) ++culled_;
      return;
    }
    clipped_triangle(instance, ids);
  }

  static std::int64_t signed_area(const ScreenVertex& a, const ScreenVertex& b,
                                  const ScreenVertex& c) {
    return static_cast<std::int64_t>(b.x - a.x) * (c.y - a.y) -
           static_cast<std::int64_t>(c.x - a.x) * (b.y - a.y);
  }

  static ScreenVertex screen_vertex(const VertexRecord& r) { return {r.sx, r.sy, r.inv_w}; }
  glm::dvec3 view_position(std::size_t i) const {
    return {vertex_[i].x, vertex_[i].y, vertex_[i].z};
  }

  // Rare (a vertex behind the near plane or outside the guard band): kept out of the hot loop.
  [[gnu::noinline]] void clipped_triangle(const InstanceState& instance, VertexIds ids) {
    const std::size_t* i = ids.v;
    const ScreenMapping& map = mapping_;
    const glm::dvec3 p[3] = {view_position(i[0]), view_position(i[1]), view_position(i[2])};
    const double facing = glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), -p[0]);
    if (facing == 0.0 || !std::isfinite(facing)) {
      ++dropped_;
      return;
    }
    const bool seen_ccw = facing > 0.0;
    const bool front = seen_ccw != instance.mirrored;
    if (instance.cull_back && !front) {
      ++culled_;
      return;
    }
    ClipVertex a[16], b[16];
    for (int k = 0; k < 3; ++k) {
      a[k] = {double(map.p00) * p[k].x, double(map.p11) * p[k].y, -p[k].z, k};
    }
    const double znear = double(map.znear);
    int n = clip_polygon(a, 3, b, [&](const ClipVertex& c) { return c.w - znear; });
    ClipVertex* poly = b;
    // Guard-band planes, slightly inset so clipped vertices snap safely inside the band.
    const double hw = double(map.half_width), hh = double(map.half_height);
    const double gx0 = double(map.guard_min_x) + 1.0, gx1 = double(map.guard_max_x) - 1.0;
    const double gy0 = double(map.guard_min_y) + 1.0, gy1 = double(map.guard_max_y) - 1.0;
    bool outside = false;
    for (int k = 0; k < n; ++k) {
      const double sx = poly[k].x / poly[k].w * hw + hw, sy = hh - poly[k].y / poly[k].w * hh;
      outside = outside || !(sx >= gx0 && sx <= gx1 && sy >= gy0 && sy <= gy1);
    }
    if (outside) {
      n = clip_polygon(b, n, a, [&](const ClipVertex& c) { return c.x * hw + (hw - gx0) * c.w; });
      n = clip_polygon(a, n, b, [&](const ClipVertex& c) { return (gx1 - hw) * c.w - c.x * hw; });
      n = clip_polygon(b, n, a, [&](const ClipVertex& c) { return (hh - gy0) * c.w - c.y * hh; });
      n = clip_polygon(a, n, b, [&](const ClipVertex& c) { return c.y * hh + (gy1 - hh) * c.w; });
    }
    if (n < 3) {
      ++culled_;
      return;
    }
    ScreenVertex s[16];
    for (int k = 0; k < n; ++k) {
      const int o = poly[k].original;
      if (o >= 0 && (vertex_[i[o]].outcode & (kBehindNear | kOutsideGuard)) == 0) {
        s[k] = screen_vertex(vertex_[i[o]]);  // exactly as its unclipped neighbours
      } else {
        const double sx = poly[k].x / poly[k].w * hw + hw, sy = hh - poly[k].y / poly[k].w * hh;
        s[k] = {static_cast<std::int32_t>(std::llround(sx * kSubpixel)),
                static_cast<std::int32_t>(std::llround(sy * kSubpixel)),
                static_cast<float>(1.0 / poly[k].w)};
      }
    }
    bool any = false;
    for (int k = 1; k + 1 < n; ++k) {
      const std::int64_t area = signed_area(s[0], s[k], s[k + 1]);
      // A piece whose snapped winding disagrees with the triangle's is a snapping sliver.
      if (area == 0 || (area < 0) != seen_ccw) continue;
      any = emit(s[0], s[k], s[k + 1], area, ids, instance.material) || any;
    }
    if (!any) ++culled_;
  }

  // Edge functions, depth plane, bounding box and bins of one piece. Returns false when it covers
  // no pixel centre's bounding box inside the image.
  // `snapped_area` is the caller's signed_area(v0, v1, v2), passed in rather than recomputed.
  // `vertex` and `material` give the attributes, computed only for pieces that get binned, and
  // only in frames that read them.
  // Inlined into the hot loop, so the vertices stay in registers rather than being passed.
  [[gnu::always_inline]] bool emit(ScreenVertex v0, ScreenVertex v1, ScreenVertex v2,
                                   std::int64_t snapped_area, const VertexIds& vertex,
                                   std::uint32_t material) {
    if (snapped_area < 0) std::swap(v1, v2);  // make the inside positive
    const std::int32_t min_x = min3(v0.x, v1.x, v2.x), max_x = max3(v0.x, v1.x, v2.x);
    const std::int32_t min_y = min3(v0.y, v1.y, v2.y), max_y = max3(v0.y, v1.y, v2.y);
    // Pixel centres inside the snapped bounds, in 32 bits: snapped coordinates stay below 2^23
    // (see kGuardBandPixels), so nothing here can overflow.
    constexpr std::int32_t kHalf = kSubpixel / 2;
    TriangleSetup t;  // every field is assigned below
    const std::int32_t box_x0 = std::max(floor_div_subpixel(min_x - kHalf + kSubpixel - 1), 0);
    const std::int32_t box_y0 = std::max(floor_div_subpixel(min_y - kHalf + kSubpixel - 1), 0);
    const std::int32_t box_x1 = std::min(floor_div_subpixel(max_x - kHalf), last_x_);
    const std::int32_t box_y1 = std::min(floor_div_subpixel(max_y - kHalf), last_y_);
    if (box_x0 > box_x1 || box_y0 > box_y1) return false;
    // Inside the image now, whose sides are at most kMaxImageSide = 2^14: 16 bits suffice.
    t.min_x = static_cast<std::int16_t>(box_x0);
    t.min_y = static_cast<std::int16_t>(box_y0);
    t.max_x = static_cast<std::int16_t>(box_x1);
    t.max_y = static_cast<std::int16_t>(box_y1);
    // As many 8-pixel spans side by side as its snapped x extent needs, up to kMaxSpans.
    const std::int32_t spans = (max_x - min_x) / (kSpanPixels * kSubpixel) + 1;
    t.spans = static_cast<std::uint8_t>(spans <= kMaxSpans ? spans : 0);
    t.x[0] = v0.x;
    t.x[1] = v1.x;
    t.x[2] = v2.x;
    t.y[0] = v0.y;
    t.y[1] = v1.y;
    t.y[2] = v2.y;

    // Depth plane of 1/w over pixel coordinates, from the snapped vertices.
    const double x0 = v0.x / double(kSubpixel), y0 = v0.y / double(kSubpixel);
    const double x1 = v1.x / double(kSubpixel) - x0, y1 = v1.y / double(kSubpixel) - y0;
    const double x2 = v2.x / double(kSubpixel) - x0, y2 = v2.y / double(kSubpixel) - y0;
    const double z0 = double(v0.inv_w);
    const double z1 = double(v1.inv_w) - z0, z2 = double(v2.inv_w) - z0;
    const double area = x1 * y2 - x2 * y1;
    t.depth_dx = (z1 * y2 - z2 * y1) / area;
    t.depth_dy = (z2 * x1 - z1 * x2) / area;
    t.depth_origin = z0 + t.depth_dx * (0.5 - x0) + t.depth_dy * (0.5 - y0);
    t.depth_bound = depth_bound(t, v0.inv_w, v1.inv_w, v2.inv_w);

    const std::size_t local = setup_count_;
    const int tx0 = t.min_x / kTileSize, tx1 = t.max_x / kTileSize;
    const int ty0 = t.min_y / kTileSize, ty1 = t.max_y / kTileSize;
    const std::uint32_t id = static_cast<std::uint32_t>(local);
    // Each binned tile's overdraw estimate gets the box's area, at most one tile's (exact for a
    // piece inside one tile; a rough share is enough for the others).
    const std::uint32_t tile_share = static_cast<std::uint32_t>(
        std::min<std::int64_t>(std::int64_t{t.max_x - t.min_x + 1} * (t.max_y - t.min_y + 1),
                               std::int64_t{kTileSize} * kTileSize));
    if (tx0 == tx1 && ty0 == ty1) {  // most pieces lie in one tile
      reserve_pairs(1);
      const int tile = ty0 * tiles_x_ + tx0;
      pairs_[pair_count_++] = (static_cast<std::uint32_t>(tile) << 16) | id;
      bin_area_[tile] += tile_share;
      ++bin_count_[tile];
    } else if (!bin_tiles(t, id, tile_share, tx0, tx1, ty0, ty1)) {
      return false;
    }
    if (local == setup_capacity_) grow_setups();
    store_streaming(setups_ + local, t);
    order_keys_[local] = nearest_first_key(std::bit_cast<std::uint32_t>(t.depth_bound));
    setup_count_ = local + 1;
    // The attributes are computed after the chunk, in vectors (Kernels::face_attributes).
    if (attributes_) {
      faces_[local] = {
          {static_cast<std::uint32_t>(vertex.v[0]), static_cast<std::uint32_t>(vertex.v[1]),
           static_cast<std::uint32_t>(vertex.v[2])},
          material};
    }
    return true;
  }

  // Bins a piece whose box covers tiles [tx0, tx1] × [ty0, ty1] (more than one) to each of them
  // that it may overlap; false when that is none. Out of the per-triangle loop: a fifth of
  // sponza's pieces come here.
  [[gnu::noinline]] bool bin_tiles(const TriangleSetup& t, std::uint32_t id,
                                   std::uint32_t tile_share, int tx0, int tx1, int ty0, int ty1) {
    reserve_pairs(static_cast<std::size_t>(tx1 - tx0 + 1) *
                  static_cast<std::size_t>(ty1 - ty0 + 1));
    std::uint32_t* out = pairs_ + pair_count_;
    const auto add = [&](int tx, int ty) {
      *out++ = (static_cast<std::uint32_t>(ty * tiles_x_ + tx) << 16) | id;
      bin_area_[ty * tiles_x_ + tx] += tile_share;
      ++bin_count_[ty * tiles_x_ + tx];
    };
    if ((tx1 - tx0) > 1 && (ty1 - ty0) > 1) {  // wide enough in both directions to miss some
      const PieceEdge edges[3] = {piece_edge(t, 0), piece_edge(t, 1), piece_edge(t, 2)};
      for (int ty = ty0; ty <= ty1; ++ty) {
        for (int tx = tx0; tx <= tx1; ++tx) {
          if (overlaps_tile(edges, tx * kTileSize, ty * kTileSize)) add(tx, ty);
        }
      }
    } else {
      for (int ty = ty0; ty <= ty1; ++ty) {
        for (int tx = tx0; tx <= tx1; ++tx) add(tx, ty);
      }
    }
    const std::size_t binned = static_cast<std::size_t>(out - (pairs_ + pair_count_));
    pair_count_ += binned;
    return binned != 0;
  }

  // Upper bound of every depth the tile kernels compute for a pixel the piece covers: the plane
  // is linear, so its exact value there is at most the largest vertex 1/w; the kernels' float
  // evaluation from a block or span origin up to 7 pixels outside the box adds a few roundings
  // of at most 2^-24 of magnitudes below 1/w + 14 (|dx| + |dy|), which kDepthBoundSlack of the
  // terms below covers (as the tile kernel's DepthBound), plus kDepthBoundFloor. 1/w > 0, so
  // scaling by 1 + 2^-22 before rounding to the nearest float keeps the float above the bound.
  // NaN when the plane is: a NaN bound never skips anything. No branches: on sponza an exact
  // round-up with std::nextafter cost 42 instructions and a misprediction in three per piece.
  static float depth_bound(const TriangleSetup& t, float w0, float w1, float w2) {
    // 1/w > 0, so the largest bit pattern is the largest value, and the integer max compiles to
    // conditional moves (a floating max keeps std::max's NaN rule, which GCC branches on).
    const std::int32_t b0 = std::bit_cast<std::int32_t>(w0), b1 = std::bit_cast<std::int32_t>(w1);
    const std::int32_t b2 = std::bit_cast<std::int32_t>(w2);
    const double nearest =
        static_cast<double>(std::bit_cast<float>(std::max(std::max(b0, b1), b2)));
    const double size = nearest + std::fabs(t.depth_dx) * (t.max_x - t.min_x + 16) +
                        std::fabs(t.depth_dy) * (t.max_y - t.min_y + 16);
    return static_cast<float>((nearest + size * kDepthBoundSlack + kDepthBoundFloor) *
                              (1.0 + 0x1p-22));
  }

  static std::int32_t min3(std::int32_t a, std::int32_t b, std::int32_t c) {
    const std::int32_t ab = a < b ? a : b;
    return ab < c ? ab : c;
  }
  static std::int32_t max3(std::int32_t a, std::int32_t b, std::int32_t c) {
    const std::int32_t ab = a > b ? a : b;
    return ab > c ? ab : c;
  }

  // Room for `more` pairs past pair_count_. scratch_pairs is never shrunk (its size is the
  // capacity here), so once grown a frame writes it through a plain pointer.
  void reserve_pairs(std::size_t more) {
    if (pair_count_ + more <= pair_capacity_) [[likely]] {
      return;
    }
    chunk_.scratch_pairs.resize(
        std::max<std::size_t>({1024, 2 * pair_capacity_, pair_count_ + more}));
    pairs_ = chunk_.scratch_pairs.data();
    pair_capacity_ = chunk_.scratch_pairs.size();
  }

  [[gnu::noinline]] void grow_setups() {
    chunk_.setups.resize(std::max<std::size_t>(256, 2 * setup_capacity_));
    chunk_.order_keys.resize(chunk_.setups.size());
    chunk_.faces.resize(chunk_.setups.size());
    setups_ = chunk_.setups.data();
    order_keys_ = chunk_.order_keys.data();
    faces_ = chunk_.faces.data();
    setup_capacity_ = chunk_.setups.size();
  }

  // Conservative: false only if some edge excludes every pixel centre of the tile.
  static bool overlaps_tile(const PieceEdge (&edges)[3], int x, int y) {
    for (const PieceEdge& edge : edges) {
      const std::int64_t at = edge.at(x, y);
      const std::int64_t sx = std::int64_t{edge.step_x} * (kTileSize - 1) * kSubpixel;
      const std::int64_t sy = std::int64_t{edge.step_y} * (kTileSize - 1) * kSubpixel;
      if (at + std::max<std::int64_t>(sx, 0) + std::max<std::int64_t>(sy, 0) < 0) return false;
    }
    return true;
  }

  Chunk& chunk_;
  const ScreenMapping mapping_;
  // The vertex records, looked up once per chunk rather than through the vector per triangle.
  const VertexRecord* const vertex_;
  const std::int32_t last_x_, last_y_;  // the image's last pixel column and row
  const int tiles_x_;
  const bool attributes_;
  // The chunk's setups: [0, setup_count_) written, setup_capacity_ = setups.size().
  TriangleSetup* setups_;
  std::uint16_t* order_keys_;  // sized like setups
  FaceSource* faces_;          // sized like setups
  std::uint32_t* bin_area_;    // per tile, cleared before the chunk is set up
  // Per tile, its pairs (bin_start[t + 1], cleared before the chunk; prefix-summed after it).
  std::uint32_t* bin_count_;
  std::size_t setup_capacity_;
  std::size_t setup_count_ = 0;
  // The chunk's scratch pairs: [0, pair_count_) written, pair_capacity_ = scratch_pairs.size().
  std::uint32_t* pairs_;
  std::size_t pair_capacity_;
  std::size_t pair_count_ = 0;
  std::uint64_t dropped_ = 0, culled_ = 0;
};

}  // namespace

void setup_and_bin_chunk(const SetupFrame& frame, std::size_t first, std::size_t count,
                         Chunk& chunk) {
  chunk.bad_mesh = nullptr;
  const std::size_t tiles = static_cast<std::size_t>(frame.tiles_x) * frame.tiles_y;
  chunk.bin_area.assign(tiles, 0);
  chunk.bin_start.assign(tiles + 1, 0);
  // setups, order_keys, faces and scratch_pairs keep their size: see ChunkBuilder.

  const std::vector<InstanceRange>& instances = *frame.instances;
  // The instance holding triangle `first`: the last one starting at or before it.
  auto it =
      std::upper_bound(instances.begin(), instances.end(), first,
                       [](std::size_t g, const InstanceRange& r) { return g < r.first_triangle; });
  std::size_t k = static_cast<std::size_t>(it - instances.begin()) - 1;
  ChunkBuilder builder(frame, chunk);
  const std::size_t last = first + count;
  // Instance by instance: instance k holds [first_triangle, the next one's first_triangle).
  for (std::size_t g = first; g < last; ++k) {
    const std::size_t next = k + 1 < instances.size() ? instances[k + 1].first_triangle : last;
    const std::size_t end = std::min(next, last);
    if (g >= end) continue;  // an instance without triangles
    builder.instance_triangles(instances[k], g, end);
    g = end;
  }
  const std::size_t pair_count = builder.finish();
  const std::uint32_t* pairs = chunk.scratch_pairs.data();

  // Counting sort of (tile, local) pairs by tile; stable, so each bin keeps submission order.
  // bin_start[t + 1] holds tile t's count (ChunkBuilder::emit).
  // The box of the tiles holding pieces, from the counts (cheaper than tracking it per piece).
  chunk.tile_x0 = frame.tiles_x;
  chunk.tile_x1 = -1;
  chunk.tile_y0 = frame.tiles_y;
  chunk.tile_y1 = -1;
  for (int ty = 0; ty < frame.tiles_y; ++ty) {
    for (int tx = 0; tx < frame.tiles_x; ++tx) {
      if (chunk.bin_start[static_cast<std::size_t>(ty) * frame.tiles_x + tx + 1] == 0) continue;
      chunk.tile_x0 = std::min(chunk.tile_x0, tx);
      chunk.tile_x1 = std::max(chunk.tile_x1, tx);
      chunk.tile_y0 = std::min(chunk.tile_y0, ty);
      chunk.tile_y1 = std::max(chunk.tile_y1, ty);
    }
  }
  for (std::size_t t = 0; t < tiles; ++t) chunk.bin_start[t + 1] += chunk.bin_start[t];
  chunk.bin_items.resize(pair_count);
  std::vector<std::uint32_t>& cursor = chunk.scratch_cursor;
  cursor.assign(chunk.bin_start.begin(), chunk.bin_start.end() - 1);
  const std::uint16_t* keys = chunk.order_keys.data();
  for (std::size_t p = 0; p < pair_count; ++p) {
    const std::uint32_t local = pairs[p] & 0xFFFF;
    chunk.bin_items[cursor[pairs[p] >> 16]++] = (std::uint32_t{keys[local]} << 16) | local;
  }
#if defined(__SSE2__)
  _mm_sfence();  // the streamed setups are visible before the tile stage reads them
#endif
}
