// softao — rasterizer kernels, written once against the 8-lane interface (simd_scalar or
// simd_avx2, brought in by the including translation unit). Both builds run the same operations
// in the same order, so they produce bit-identical buffers.
//
// Included inside namespace softao::raster::<isa> after `using namespace softao::simd_<isa>`.

// ---- vertex transform -----------------------------------------------------------------------

// 8 vertices at a time: view = M·p, then clip-space outcodes, 1/w and snapped screen position.
inline void transform_vertices(const float* positions, std::size_t count, const float* m,
                               const ScreenMapping& map, VertexBuffer& out, std::size_t out_begin) {
  const i32x8 lane3 = iota_i() * splat_i(3);
  for (std::size_t i = 0; i < count; i += kLanes) {
    const int n = static_cast<int>(count - i < static_cast<std::size_t>(kLanes) ? count - i : kLanes);
    const m8 active = mask_first(n);
    const float* base = positions + 3 * i;
    const f32x8 px = gather(base, lane3, active);
    const f32x8 py = gather(base + 1, lane3, active);
    const f32x8 pz = gather(base + 2, lane3, active);
    const f32x8 vx = splat(m[0]) * px + splat(m[1]) * py + splat(m[2]) * pz + splat(m[3]);
    const f32x8 vy = splat(m[4]) * px + splat(m[5]) * py + splat(m[6]) * pz + splat(m[7]);
    const f32x8 vz = splat(m[8]) * px + splat(m[9]) * py + splat(m[10]) * pz + splat(m[11]);

    const f32x8 w = splat(0.0f) - vz;
    const f32x8 xc = splat(map.p00) * vx;
    const f32x8 yc = splat(map.p11) * vy;
    const m8 finite = is_finite(vx) & is_finite(vy) & is_finite(vz);
    const m8 behind = w < splat(map.znear);
    const f32x8 inv_w = splat(1.0f) / select(behind, splat(1.0f), w);
    // Screen position in pixels, y down; clamped so the conversion below never overflows.
    const f32x8 sx_px = (xc * inv_w) * splat(map.half_width) + splat(map.half_width);
    const f32x8 sy_px = splat(map.half_height) - (yc * inv_w) * splat(map.half_height);
    const m8 outside_guard = !((sx_px >= splat(map.guard_min_x)) & (sx_px <= splat(map.guard_max_x)) &
                               (sy_px >= splat(map.guard_min_y)) & (sy_px <= splat(map.guard_max_y)));
    const f32x8 limit = splat(32000.0f * kSubpixel);
    const f32x8 sx_sub = min(max(round(sx_px * splat(float(kSubpixel))), splat(0.0f) - limit), limit);
    const f32x8 sy_sub = min(max(round(sy_px * splat(float(kSubpixel))), splat(0.0f) - limit), limit);

    i32x8 code = splat_i(0);
    code = code | select(behind, splat_i(kBehindNear), splat_i(0));
    code = code | select(w > splat(map.zfar), splat_i(kBeyondFar), splat_i(0));
    code = code | select(xc < splat(0.0f) - w, splat_i(kLeft), splat_i(0));
    code = code | select(xc > w, splat_i(kRight), splat_i(0));
    code = code | select(yc < splat(0.0f) - w, splat_i(kBelow), splat_i(0));
    code = code | select(yc > w, splat_i(kAbove), splat_i(0));
    code = code | select(outside_guard, splat_i(kOutsideGuard), splat_i(0));
    code = code | select(!finite, splat_i(kNonFinite), splat_i(0));

    const std::size_t o = out_begin + i;
    // Masked stores: the tail must not touch the next instance's vertices (another task's).
    store_masked(out.x.data() + o, active, vx);
    store_masked(out.y.data() + o, active, vy);
    store_masked(out.z.data() + o, active, vz);
    store_masked(out.inv_w.data() + o, active, inv_w);
    store_masked_i(out.sx.data() + o, active, to_int_trunc(select(finite, sx_sub, splat(0.0f))));
    store_masked_i(out.sy.data() + o, active, to_int_trunc(select(finite, sy_sub, splat(0.0f))));
    store_masked_i(out.outcode.data() + o, active, code);
  }
}

// ---- tile rasterization ---------------------------------------------------------------------

inline std::int64_t floor_div_subpixel(std::int64_t value) { return value >> kSubpixelBits; }

// One 8×8 block of one triangle. Edges that cover the whole block are skipped per row; the others
// are evaluated exactly in int32 (see ScreenMapping's guard band for the bounds).
template <bool kCountFragments>
inline void raster_block(const TriangleSetup& t, int bx, int by, int x0, int x1, int y0, int y1,
                         std::uint32_t id, RasterTargets& targets) {
  i32x8 edge_row[3];
  i32x8 edge_dy[3];
  int crossing = 0;
  for (int e = 0; e < 3; ++e) {
    const std::int64_t at_block = t.edge_origin[e] +
                                  (static_cast<std::int64_t>(t.step_x[e]) * bx +
                                   static_cast<std::int64_t>(t.step_y[e]) * by) * kSubpixel;
    // inside <=> edge + bias >= 0 <=> floor((edge + bias) / 256) + i*step_x + j*step_y >= 0,
    // exactly, because the remainder lies in [0, 256).
    const std::int64_t q = floor_div_subpixel(at_block);
    const std::int64_t sx7 = static_cast<std::int64_t>(t.step_x[e]) * (kBlockSize - 1);
    const std::int64_t sy7 = static_cast<std::int64_t>(t.step_y[e]) * (kBlockSize - 1);
    const std::int64_t lo = q + (sx7 < 0 ? sx7 : 0) + (sy7 < 0 ? sy7 : 0);
    const std::int64_t hi = q + (sx7 > 0 ? sx7 : 0) + (sy7 > 0 ? sy7 : 0);
    if (hi < 0) return;       // the whole block is outside this edge
    if (lo >= 0) continue;    // the whole block is inside this edge
    edge_row[crossing] = splat_i(static_cast<std::int32_t>(q)) + iota_i() * splat_i(t.step_x[e]);
    edge_dy[crossing] = splat_i(t.step_y[e]);
    ++crossing;
  }

  const double depth_block = t.depth_origin + t.depth_dx * bx + t.depth_dy * by;
  const f32x8 depth_lanes = iota_f() * splat(static_cast<float>(t.depth_dx));
  const float depth_step_y = static_cast<float>(t.depth_dy);
  const float depth_base = static_cast<float>(depth_block);

  const i32x8 lane_x = iota_i() + splat_i(bx);
  const m8 in_x = (lane_x > splat_i(x0 - 1)) & (lane_x < splat_i(x1 + 1));
  const f32x8 id_lanes = bitcast_f(splat_i(static_cast<std::int32_t>(id)));

  for (int j = 0; j < kBlockSize; ++j) {
    const int y = by + j;
    if (y >= y0 && y <= y1) {
      m8 covered = in_x;
      for (int c = 0; c < crossing; ++c) covered = covered & ge_zero(edge_row[c]);
      if (any(covered)) {
        const std::size_t offset = static_cast<std::size_t>(y) * targets.stride + bx;
        if constexpr (kCountFragments) {
          for (int mask = bits(covered); mask != 0; mask &= mask - 1) {
            std::uint16_t& count = targets.fragments[offset + static_cast<std::size_t>(__builtin_ctz(static_cast<unsigned>(mask)))];
            if (count != 0xFFFF) ++count;
          }
        }
        float* depth_ptr = targets.inv_w.data() + offset;
        float* id_ptr = reinterpret_cast<float*>(targets.ids.data() + offset);
        const f32x8 depth = splat(depth_base + depth_step_y * static_cast<float>(j)) + depth_lanes;
        const m8 pass = covered & (depth > load(depth_ptr));
        store(depth_ptr, select(pass, depth, load(depth_ptr)));
        store(id_ptr, select(pass, id_lanes, load(id_ptr)));
      }
    }
    for (int c = 0; c < crossing; ++c) edge_row[c] = edge_row[c] + edge_dy[c];
  }
}

template <bool kCountFragments>
inline void raster_tile(const std::vector<Chunk>& chunks, int tx, int ty, RasterTargets& targets) {
  const int tile = ty * targets.tiles_x + tx;
  const int tile_x0 = tx * kTileSize, tile_y0 = ty * kTileSize;
  bool any_triangle = false;
  for (const Chunk& chunk : chunks) {
    if (chunk.bin_start[tile + 1] != chunk.bin_start[tile]) any_triangle = true;
  }
  targets.tile_written[tile] = any_triangle ? 1 : 0;
  if (!any_triangle) return;  // empty tiles cost nothing; resolve writes their background

  const float clear_depth = targets.clear_inv_w;
  for (int y = 0; y < kTileSize; ++y) {
    const std::size_t row = static_cast<std::size_t>(tile_y0 + y) * targets.stride + tile_x0;
    for (int x = 0; x < kTileSize; ++x) {
      targets.inv_w[row + x] = clear_depth;
      targets.ids[row + x] = kBackgroundId;
      if constexpr (kCountFragments) targets.fragments[row + x] = 0;
    }
  }

  for (std::size_t c = 0; c < chunks.size(); ++c) {
    const Chunk& chunk = chunks[c];
    for (std::uint32_t k = chunk.bin_start[tile]; k < chunk.bin_start[tile + 1]; ++k) {
      const std::uint16_t local = chunk.bin_items[k];
      const TriangleSetup& t = chunk.setups[local];
      const int x0 = t.min_x > tile_x0 ? t.min_x : tile_x0;
      const int y0 = t.min_y > tile_y0 ? t.min_y : tile_y0;
      const int x1 = t.max_x < tile_x0 + kTileSize - 1 ? t.max_x : tile_x0 + kTileSize - 1;
      const int y1 = t.max_y < tile_y0 + kTileSize - 1 ? t.max_y : tile_y0 + kTileSize - 1;
      const std::uint32_t id = (static_cast<std::uint32_t>(c) << 16) | local;
      for (int by = y0 & ~(kBlockSize - 1); by <= y1; by += kBlockSize) {
        for (int bx = x0 & ~(kBlockSize - 1); bx <= x1; bx += kBlockSize) {
          raster_block<kCountFragments>(t, bx, by, x0, x1, y0, y1, id, targets);
        }
      }
    }
  }
}
