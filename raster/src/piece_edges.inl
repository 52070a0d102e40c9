// softao — a piece's three edge functions, derived from the snapped vertices its TriangleSetup
// keeps. Shared by setup (its tile-overlap test) and the tile kernels, and included inside each
// instruction set's namespace (softao::raster::<isa>, or an anonymous one), so no build of it is
// ever shared between translation units compiled for different instruction sets.
//
// Integer arithmetic only: every path and every caller gets the same values.

// Edge e of a piece runs from vertex e to vertex e + 1 (mod 3); a pixel centre is inside where
// all three are >= 0. Derived per edge where a walk starts, in that walk's own scope: a struct of
// all three, made once per piece in raster_tile, lived on the stack there (its registers are all
// taken), and cost ~114 instructions per piece-tile pair on builtin:city:408 (benchmarks/NOTES.md).
struct PieceEdge {
  std::int32_t from_x, from_y;  // the edge's first vertex, sub-pixel
  std::int32_t step_x;          // edge change per pixel in x, in units of kSubpixel
  std::int32_t step_y;          // ... in y
  std::int32_t bias;            // fill rule: 0 on top-left edges, else -1
  // The edge function plus bias at pixel (x, y)'s centre, exact in 64 bits: pixel centres of
  // the image and the snapped vertices stay below 2^24 sub-pixel units apart and the steps
  // below 2^24 (see kGuardBandPixels).
  std::int64_t at(int x, int y) const {
    const std::int64_t px = std::int64_t{x} * kSubpixel + kSubpixel / 2 - from_x;
    const std::int64_t py = std::int64_t{y} * kSubpixel + kSubpixel / 2 - from_y;
    return std::int64_t{step_x} * px + std::int64_t{step_y} * py + bias;
  }
};

inline PieceEdge piece_edge(const TriangleSetup& t, int e) {
  const int f = e == 2 ? 0 : e + 1;
  const std::int32_t dx = t.x[f] - t.x[e], dy = t.y[f] - t.y[e];
  // Top-left rule (y down, inside positive): left edges go up (dy < 0), top edges go right
  // (dy == 0, dx > 0), i.e. exactly when dy * 2^32 - dx < 0. Its sign bit gives the bias
  // without a data-dependent branch: 0 on top-left edges, else -1.
  const std::int64_t order = static_cast<std::int64_t>(dy) * (std::int64_t{1} << 32) - dx;
  return {t.x[e], t.y[e], -dy, dx, static_cast<std::int32_t>(~(order >> 63))};
}
