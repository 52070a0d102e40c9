// softao — a piece's three edge functions, derived from the snapped vertices its TriangleSetup
// keeps. Shared by setup (its tile-overlap test) and the tile kernels, and included inside each
// instruction set's namespace (softao::raster::<isa>, or an anonymous one), so no build of it is
// ever shared between translation units compiled for different instruction sets.
//
// Integer arithmetic only: every path and every caller gets the same values.

// Edge e runs from vertex e to vertex e + 1 (mod 3); a pixel centre is inside where all three
// are >= 0.
struct PieceEdges {
  std::int32_t from_x[3], from_y[3];  // edge e's first vertex, sub-pixel
  std::int32_t step_x[3];             // edge change per pixel in x, in units of kSubpixel
  std::int32_t step_y[3];             // ... in y
  std::int32_t bias[3];               // fill rule: 0 on top-left edges, else -1
  // Edge e's function plus bias at pixel (x, y)'s centre, exact in 64 bits: pixel centres of
  // the image and the snapped vertices stay below 2^24 sub-pixel units apart and the steps
  // below 2^24 (see kGuardBandPixels). Evaluated where a span or block walk starts, once per
  // edge, rather than from a value at pixel (0, 0), whose cross term would cost two more
  // products per edge.
  std::int64_t at(int e, int x, int y) const {
    const std::int64_t px = std::int64_t{x} * kSubpixel + kSubpixel / 2 - from_x[e];
    const std::int64_t py = std::int64_t{y} * kSubpixel + kSubpixel / 2 - from_y[e];
    return std::int64_t{step_x[e]} * px + std::int64_t{step_y[e]} * py + bias[e];
  }
};

inline PieceEdges piece_edges(const TriangleSetup& t) {
  PieceEdges edges;
  for (int e = 0; e < 3; ++e) {
    const int f = e == 2 ? 0 : e + 1;
    const std::int32_t dx = t.x[f] - t.x[e], dy = t.y[f] - t.y[e];
    // Top-left rule (y down, inside positive): left edges go up (dy < 0), top edges go right
    // (dy == 0, dx > 0), i.e. exactly when dy * 2^32 - dx < 0. Its sign bit gives the bias
    // without a data-dependent branch: 0 on top-left edges, else -1.
    const std::int64_t order = static_cast<std::int64_t>(dy) * (std::int64_t{1} << 32) - dx;
    edges.bias[e] = static_cast<std::int32_t>(~(order >> 63));
    edges.from_x[e] = t.x[e];
    edges.from_y[e] = t.y[e];
    edges.step_x[e] = -dy;
    edges.step_y[e] = dx;
  }
  return edges;
}
