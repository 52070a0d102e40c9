// softao — a piece's three edge functions, derived from the snapped vertices its TriangleSetup
// keeps. Shared by setup (its tile-overlap test) and the tile kernels, and included inside each
// instruction set's namespace (softao::raster::<isa>, or an anonymous one), so no build of it is
// ever shared between translation units compiled for different instruction sets.
//
// Integer arithmetic only: every path and every caller gets the same values.

// Edge e runs from vertex e to vertex e + 1 (mod 3); a pixel centre is inside where all three
// are >= 0.
struct PieceEdges {
  std::int64_t origin[3];  // edge function + fill-rule bias at pixel (0, 0)'s centre
  std::int32_t step_x[3];  // edge change per pixel in x, in units of kSubpixel
  std::int32_t step_y[3];  // ... in y
};

inline PieceEdges piece_edges(const TriangleSetup& t) {
  constexpr std::int64_t kHalf = kSubpixel / 2;
  PieceEdges edges;
  for (int e = 0; e < 3; ++e) {
    const int f = e == 2 ? 0 : e + 1;
    const std::int32_t ax = t.x[e], ay = t.y[e], bx = t.x[f], by = t.y[f];
    const std::int32_t dx = bx - ax, dy = by - ay;
    // Top-left rule (y down, inside positive): left edges go up (dy < 0), top edges go right
    // (dy == 0, dx > 0), i.e. exactly when dy * 2^32 - dx < 0. Its sign bit gives the bias
    // without a data-dependent branch: 0 on top-left edges, else -1.
    const std::int64_t order = static_cast<std::int64_t>(dy) * (std::int64_t{1} << 32) - dx;
    const std::int64_t bias = ~(order >> 63);
    edges.step_x[e] = -dy;
    edges.step_y[e] = dx;
    // -dy * (kHalf - a.x) + dx * (kHalf - a.y), regrouped (exact in 64 bits: snapped coordinates
    // stay below 2^23, see kGuardBandPixels): the cross term needs no per-edge differences.
    edges.origin[e] = kHalf * (static_cast<std::int64_t>(dx) - dy) +
                      (static_cast<std::int64_t>(ax) * by - static_cast<std::int64_t>(bx) * ay) +
                      bias;
  }
  return edges;
}
