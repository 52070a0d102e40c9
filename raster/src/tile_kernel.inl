// softao — rasterizer kernels, written once against the 8-lane interface (simd_scalar or
// simd_avx2, brought in by the including translation unit). Both builds run the same operations
// in the same order, so they produce bit-identical buffers.
//
// Included inside namespace softao::raster::<isa> after `using namespace softao::simd_<isa>`.

// ---- vertex transform -----------------------------------------------------------------------

// 8 vertices at a time: view = M·p, then clip-space outcodes, 1/w and snapped screen position.
inline void transform_vertices(const float* positions, std::size_t count, const float* m,
                               const ScreenMapping& map, VertexBuffer& out, std::size_t out_begin) {
  const vint lane3 = iota_i() * splat_i(3);
  for (std::size_t i = 0; i < count; i += kLanes) {
    const int n =
        static_cast<int>(count - i < static_cast<std::size_t>(kLanes) ? count - i : kLanes);
    const vmask active = mask_first(n);
    const float* base = positions + 3 * i;
    const vfloat px = gather(base, lane3, active);
    const vfloat py = gather(base + 1, lane3, active);
    const vfloat pz = gather(base + 2, lane3, active);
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

inline std::int64_t floor_div_subpixel(std::int64_t value) {
  return value >> kSubpixelBits;
}

// One 8×8 block of one triangle. Edges that cover the whole block are skipped per row; the others
// are evaluated exactly in int32 (see ScreenMapping's guard band for the bounds).
template <bool kCountFragments>
inline void raster_block(const TriangleSetup& t, int bx, int by, int x0, int x1, int y0, int y1,
                         std::uint32_t id, RasterTargets& targets) {
  vint edge_row[3];
  vint edge_dy[3];
  int crossing = 0;
  for (int e = 0; e < 3; ++e) {
    const std::int64_t at_block = t.edge_origin[e] + (static_cast<std::int64_t>(t.step_x[e]) * bx +
                                                      static_cast<std::int64_t>(t.step_y[e]) * by) *
                                                         kSubpixel;
    // inside <=> edge + bias >= 0 <=> floor((edge + bias) / 256) + i*step_x + j*step_y >= 0,
    // exactly, because the remainder lies in [0, 256).
    const std::int64_t q = floor_div_subpixel(at_block);
    const std::int64_t sx7 = static_cast<std::int64_t>(t.step_x[e]) * (kBlockSize - 1);
    const std::int64_t sy7 = static_cast<std::int64_t>(t.step_y[e]) * (kBlockSize - 1);
    const std::int64_t lo = q + (sx7 < 0 ? sx7 : 0) + (sy7 < 0 ? sy7 : 0);
    const std::int64_t hi = q + (sx7 > 0 ? sx7 : 0) + (sy7 > 0 ? sy7 : 0);
    if (hi < 0) return;     // the whole block is outside this edge
    if (lo >= 0) continue;  // the whole block is inside this edge
    edge_row[crossing] = splat_i(static_cast<std::int32_t>(q)) + iota_i() * splat_i(t.step_x[e]);
    edge_dy[crossing] = splat_i(t.step_y[e]);
    ++crossing;
  }

  const double depth_block = t.depth_origin + t.depth_dx * bx + t.depth_dy * by;
  const vfloat depth_lanes = iota_f() * splat(static_cast<float>(t.depth_dx));
  const float depth_step_y = static_cast<float>(t.depth_dy);
  const float depth_base = static_cast<float>(depth_block);

  const vint lane_x = iota_i() + splat_i(bx);
  const vmask in_x = (lane_x > splat_i(x0 - 1)) & (lane_x < splat_i(x1 + 1));
  const vfloat id_lanes = bitcast_f(splat_i(static_cast<std::int32_t>(id)));

  // Only the block's rows inside the triangle's (tile-clamped) bounding box.
  const int j0 = y0 > by ? y0 - by : 0;
  const int j1 = y1 < by + kBlockSize - 1 ? y1 - by : kBlockSize - 1;
  for (int c = 0; c < crossing; ++c) edge_row[c] = edge_row[c] + edge_dy[c] * splat_i(j0);
  for (int j = j0; j <= j1; ++j) {
    const int y = by + j;
    {
      vmask covered = in_x;
      for (int c = 0; c < crossing; ++c) covered = covered & ge_zero(edge_row[c]);
      if (any(covered)) {
        const std::size_t offset = static_cast<std::size_t>(y) * targets.stride + bx;
        if constexpr (kCountFragments) {
          for (int mask = bits(covered); mask != 0; mask &= mask - 1) {
            std::uint16_t& count =
                targets.fragments[offset + static_cast<std::size_t>(
                                               __builtin_ctz(static_cast<unsigned>(mask)))];
            if (count != 0xFFFF) ++count;
          }
        }
        float* depth_ptr = targets.inv_w.data() + offset;
        float* id_ptr = reinterpret_cast<float*>(targets.ids.data() + offset);
        const vfloat depth = splat(depth_base + depth_step_y * static_cast<float>(j)) + depth_lanes;
        const vmask pass = covered & (depth > load(depth_ptr));
        store(depth_ptr, select(pass, depth, load(depth_ptr)));
        store(id_ptr, select(pass, id_lanes, load(id_ptr)));
      }
    }
    for (int c = 0; c < crossing; ++c) edge_row[c] = edge_row[c] + edge_dy[c];
  }
}

// Rows y0..y1 of a narrow triangle, as one 8-pixel span per row starting at span_x. Narrow
// triangles have x deltas under 8 pixels, which bounds every edge value in the span to int32.
template <bool kCountFragments>
inline void raster_span_rows(const TriangleSetup& t, int span_x, int x0, int x1, int y0, int y1,
                             std::uint32_t id, RasterTargets& targets) {
  vint edge[3];
  vint edge_dy[3];
  for (int e = 0; e < 3; ++e) {
    const std::int64_t at = t.edge_origin[e] + (static_cast<std::int64_t>(t.step_x[e]) * span_x +
                                                static_cast<std::int64_t>(t.step_y[e]) * y0) *
                                                   kSubpixel;
    edge[e] = splat_i(static_cast<std::int32_t>(floor_div_subpixel(at))) +
              iota_i() * splat_i(t.step_x[e]);
    edge_dy[e] = splat_i(t.step_y[e]);
  }
  const double depth_start = t.depth_origin + t.depth_dx * span_x + t.depth_dy * y0;
  const vfloat depth_lanes = iota_f() * splat(static_cast<float>(t.depth_dx));
  const float depth_step_y = static_cast<float>(t.depth_dy);
  const float depth_base = static_cast<float>(depth_start);
  const vint lane_x = iota_i() + splat_i(span_x);
  const vmask in_x = (lane_x > splat_i(x0 - 1)) & (lane_x < splat_i(x1 + 1));
  const vfloat id_lanes = bitcast_f(splat_i(static_cast<std::int32_t>(id)));
  for (int y = y0; y <= y1; ++y) {
    const vmask covered = in_x & ge_zero(edge[0]) & ge_zero(edge[1]) & ge_zero(edge[2]);
    if (any(covered)) {
      const std::size_t offset = static_cast<std::size_t>(y) * targets.stride + span_x;
      if constexpr (kCountFragments) {
        for (int mask = bits(covered); mask != 0; mask &= mask - 1) {
          std::uint16_t& count = targets.fragments[offset + static_cast<std::size_t>(__builtin_ctz(
                                                                static_cast<unsigned>(mask)))];
          if (count != 0xFFFF) ++count;
        }
      }
      float* depth_ptr = targets.inv_w.data() + offset;
      float* id_ptr = reinterpret_cast<float*>(targets.ids.data() + offset);
      const vfloat depth =
          splat(depth_base + depth_step_y * static_cast<float>(y - y0)) + depth_lanes;
      const vfloat stored = load(depth_ptr);
      const vmask pass = covered & (depth > stored);
      store(depth_ptr, select(pass, depth, stored));
      store(id_ptr, select(pass, id_lanes, load(id_ptr)));
    }
    edge[0] = edge[0] + edge_dy[0];
    edge[1] = edge[1] + edge_dy[1];
    edge[2] = edge[2] + edge_dy[2];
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

  for (const Chunk& chunk : chunks) {
    for (std::uint32_t k = chunk.bin_start[tile]; k < chunk.bin_start[tile + 1]; ++k) {
      const std::uint16_t local = chunk.bin_items[k];
      const TriangleSetup& t = chunk.setups[local];
      const int x0 = t.min_x > tile_x0 ? t.min_x : tile_x0;
      const int y0 = t.min_y > tile_y0 ? t.min_y : tile_y0;
      const int x1 = t.max_x < tile_x0 + kTileSize - 1 ? t.max_x : tile_x0 + kTileSize - 1;
      const int y1 = t.max_y < tile_y0 + kTileSize - 1 ? t.max_y : tile_y0 + kTileSize - 1;
      const std::uint32_t id = chunk.first_id + local;
      if (t.narrow) {
        // At most 8 pixels wide: one 8-lane span per row, kept inside this tile.
        const int span_x = x0 < tile_x0 + kTileSize - kLanes ? x0 : tile_x0 + kTileSize - kLanes;
        raster_span_rows<kCountFragments>(t, span_x, x0, x1, y0, y1, id, targets);
        continue;
      }
      for (int by = y0 & ~(kBlockSize - 1); by <= y1; by += kBlockSize) {
        for (int bx = x0 & ~(kBlockSize - 1); bx <= x1; bx += kBlockSize) {
          raster_block<kCountFragments>(t, bx, by, x0, x1, y0, y1, id, targets);
        }
      }
    }
  }
}

// ---- resolve ------------------------------------------------------------------------------

// Linear depth = 1 / (1/w) and gathered face normals for one tile; background gets 0. Output
// rows are tight (stride = width): the last group of a row is stored masked, since the next
// row's pixels may belong to another thread's tile.
inline void resolve_tile(const RasterTargets& targets, const FlatAttributes& attributes, int tx,
                         int ty, float* depth, float* normal_x, float* normal_y, float* normal_z) {
  const int width = targets.width;
  const int x0 = tx * kTileSize, y0 = ty * kTileSize;
  const int x1 = x0 + kTileSize < width ? x0 + kTileSize : width;
  const int y1 = y0 + kTileSize < targets.height ? y0 + kTileSize : targets.height;
  const bool written =
      targets.tile_written[static_cast<std::size_t>(ty) * targets.tiles_x + tx] != 0;
  const vint background = splat_i(static_cast<std::int32_t>(kBackgroundId));
  for (int y = y0; y < y1; ++y) {
    const std::size_t src = static_cast<std::size_t>(y) * targets.stride;
    const std::size_t dst = static_cast<std::size_t>(y) * width;
    for (int x = x0; x < x1; x += kLanes) {
      const vmask lanes = mask_first(x1 - x);
      const vint id =
          written ? load_i(reinterpret_cast<const std::int32_t*>(targets.ids.data() + src + x))
                  : background;
      const vmask drawn = !(id == background);
      const vfloat inv_w = written ? load(targets.inv_w.data() + src + x) : splat(1.0f);
      store_masked(depth + dst + x, lanes, select(drawn, splat(1.0f) / inv_w, splat(0.0f)));
      if (normal_x != nullptr) {
        store_masked(normal_x + dst + x, lanes, gather(attributes.normal_x.data(), id, drawn));
        store_masked(normal_y + dst + x, lanes, gather(attributes.normal_y.data(), id, drawn));
        store_masked(normal_z + dst + x, lanes, gather(attributes.normal_z.data(), id, drawn));
      }
    }
  }
}
