// softao — separable Gaussian / bilateral blur of the AO term, written once against the 8-lane
// wrapper. Included from blur_scalar.cpp and blur_avx2.cpp inside
//   namespace softao::blur_<path> { using namespace simd_<path>; ... }
// Weight of the tap at offset i with depth z_i around a centre of depth z_c:
//   spatial[|i|] * exp(-sharpness * ((z_i - z_c) / z_c)^2)
// evaluated as spatial[|i|] * 2^-y with y = ((z_i - z_c) * sqrt(sharpness * log2 e) / z_c)^2.
// Background and off-image taps weigh 0; background centres pass through untouched.
// Both passes walk 8 adjacent pixels of one row with contiguous loads; the y pass works on
// tiles so the 2r + 1 rows it reads stay in L1.

namespace {

using blur_detail::KernelParams;

// Weights below 2^-64 (relative to the centre's 1, so far below float rounding) count as 0;
// keeps 2^-n a normal float.
constexpr float kCutoff = 64.0f;

// kGaussian: sharpness 0. kBilateral: any sharpness > 0. kBilateralSharp: sharpness * log2 e
// >= 1.5 kCutoff, where a tap of depth <= 0 has y >= sharpness * log2 e and so fails the
// cutoff by itself (as do NaN and +-inf): one compare tells foreground taps.
enum Mode { kGaussian, kBilateral, kBilateralSharp };

// Eight floats row[start .. start+7]; lanes outside [0, width) read as 0 (= background depth).
inline vfloat load_span(const float* row, int start, int width) {
  if (start >= 0 && start + kLanes <= width) return load(row + start);
  const vint index = iota_i() + splat_i(start);
  const vmask inside = ge_zero(index) & (index < splat_i(width));
  return gather(row, index, inside);
}

// Contiguous load where the caller knows the span is inside the row.
template <bool kInterior>
inline vfloat fetch(const float* row, int start, int width) {
  if constexpr (kInterior) {
    static_cast<void>(width);
    return load(row + start);
  } else {
    return load_span(row, start, width);
  }
}

// 2^-y for y in [0, kCutoff], branch-free, from FMA, round and exponent bits only (Cephes
// exp2f polynomial on [-0.5, 0.5], relative error ~2e-7), so every SIMD path rounds
// identically; 2^-0 is exactly 1. Horner steps are explicit FMAs: half the instructions of
// a multiply and an add, and one rounding each.
inline vfloat exp2_negative(vfloat y) {
  const vfloat n = round(y);
  const vfloat f = n - y;  // in [-0.5, 0.5]
  vfloat poly = splat(1.535336188319500e-4f);
  poly = fma(poly, f, splat(1.339887440266574e-3f));
  poly = fma(poly, f, splat(9.618437357674640e-3f));
  poly = fma(poly, f, splat(5.550332471162809e-2f));
  poly = fma(poly, f, splat(2.402264791363012e-1f));
  poly = fma(poly, f, splat(6.931472028550421e-1f));
  poly = fma(poly, f, splat(1.0f));
  const vfloat two_to_minus_n = bitcast_f(shl(splat_i(127) - to_int_trunc(n), 23));
  return poly * two_to_minus_n;
}

struct Accumulator {
  vfloat sum;
  vfloat weight_sum;
};

// The centre tap of a group: foreground lanes, depth (1 for background lanes) and the depth
// scale sqrt(sharpness * log2 e) / z_c, computed once per pixel.
struct Centre {
  vmask foreground;
  vfloat depth;
  vfloat depth_scale;
  vfloat ao;
};

template <bool kInterior>
inline Centre load_centre(const KernelParams& p, const float* in_row, const float* depth_row,
                          int x0) {
  Centre c;
  const vfloat depth = fetch<kInterior>(depth_row, x0, p.width);
  c.foreground = is_finite(depth) & (depth > splat(0.0f));
  c.depth = select(c.foreground, depth, splat(1.0f));
  c.depth_scale = splat(p.depth_scale) / c.depth;
  c.ao = fetch<kInterior>(in_row, x0, p.width);
  return c;
}

// One tap for all lanes. A tap is foreground iff 0 < z_i < inf (NaN fails z_i > 0); in the
// bilateral case +inf gives y = inf and fails y < kCutoff, so one compare covers both.
template <int kMode>
inline void add_tap(Accumulator& acc, const Centre& c, vfloat spatial, vfloat tap_ao,
                    vfloat tap_depth) {
  const vfloat zero = splat(0.0f);
  vfloat weight;
  vmask valid;
  if constexpr (kMode != kGaussian) {
    const vfloat q = (tap_depth - c.depth) * c.depth_scale;
    const vfloat y = q * q;
    valid = y < splat(kCutoff);
    if constexpr (kMode == kBilateral) valid = valid & (tap_depth > zero);
    weight = spatial * exp2_negative(min(y, splat(kCutoff)));  // min: NaN lanes -> kCutoff
  } else {
    static_cast<void>(c);
    valid = (tap_depth > zero) & (tap_depth < splat(__builtin_inff()));
    weight = spatial;
  }
  weight = select(valid, weight, zero);
  acc.sum = acc.sum + select(valid, weight * tap_ao, zero);  // a background AO never enters
  acc.weight_sum = acc.weight_sum + weight;
}

inline void store_group(float* out_row, int x0, int width, const Centre& c, vfloat blurred) {
  const vfloat result = select(c.foreground, blurred, c.ao);
  const int count = width - x0 < kLanes ? width - x0 : kLanes;
  if (count == kLanes) {
    store(out_row + x0, result);
  } else {
    store_masked(out_row + x0, mask_first(count), result);
  }
}

// x pass, one group of 8 pixels; kInterior: all taps x0 - r .. x0 + 7 + r inside the row.
template <int kMode, bool kInterior>
inline void blur_group_x(const KernelParams& p, const float* in_row, const float* depth_row,
                         float* out_row, int x0) {
  const Centre c = load_centre<kInterior>(p, in_row, depth_row, x0);
  if (!any(c.foreground)) {
    store_group(out_row, x0, p.width, c, c.ao);
    return;
  }
  Accumulator acc{c.ao, splat(1.0f)};  // centre weight 1 (spatial 1, depth term 1)
  for (int i = 1; i <= p.radius; ++i) {
    const vfloat spatial = splat(p.spatial[i]);
    add_tap<kMode>(acc, c, spatial, fetch<kInterior>(in_row, x0 - i, p.width),
                   fetch<kInterior>(depth_row, x0 - i, p.width));
    add_tap<kMode>(acc, c, spatial, fetch<kInterior>(in_row, x0 + i, p.width),
                   fetch<kInterior>(depth_row, x0 + i, p.width));
  }
  store_group(out_row, x0, p.width, c, acc.sum / acc.weight_sum);
}

template <int kMode>
void blur_rows_x_impl(const KernelParams& p, const float* in, float* out, int y_begin, int y_end) {
  const auto width = static_cast<std::size_t>(p.width);
  const int interior_begin = (p.radius + kLanes - 1) / kLanes * kLanes;
  const int interior_end = p.width - kLanes - p.radius;  // last x0 with all taps inside
  for (int y = y_begin; y < y_end; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * width;
    const float* in_row = in + row;
    const float* depth_row = p.depth + row;
    float* out_row = out + row;
    for (int x0 = 0; x0 < p.width; x0 += kLanes) {
      if (x0 >= interior_begin && x0 <= interior_end) {
        blur_group_x<kMode, true>(p, in_row, depth_row, out_row, x0);
      } else {
        blur_group_x<kMode, false>(p, in_row, depth_row, out_row, x0);
      }
    }
  }
}

// y pass, one group of 8 pixels of row y; kInterior: the 8 columns are inside the image.
// Taps alternate -i, +i as in the x pass; rows off the image are skipped for all lanes.
template <int kMode, bool kInterior>
inline void blur_group_y(const KernelParams& p, const float* in, float* out, int x0, int y) {
  const auto width = static_cast<std::size_t>(p.width);
  const std::size_t row = static_cast<std::size_t>(y) * width;
  const Centre c = load_centre<kInterior>(p, in + row, p.depth + row, x0);
  if (!any(c.foreground)) {
    store_group(out + row, x0, p.width, c, c.ao);
    return;
  }
  const int up = y < p.radius ? y : p.radius;
  const int down = p.height - 1 - y < p.radius ? p.height - 1 - y : p.radius;
  Accumulator acc{c.ao, splat(1.0f)};
  for (int i = 1; i <= p.radius; ++i) {
    const vfloat spatial = splat(p.spatial[i]);
    if (i <= up) {
      const std::size_t tap = row - static_cast<std::size_t>(i) * width;
      add_tap<kMode>(acc, c, spatial, fetch<kInterior>(in + tap, x0, p.width),
                     fetch<kInterior>(p.depth + tap, x0, p.width));
    }
    if (i <= down) {
      const std::size_t tap = row + static_cast<std::size_t>(i) * width;
      add_tap<kMode>(acc, c, spatial, fetch<kInterior>(in + tap, x0, p.width),
                     fetch<kInterior>(p.depth + tap, x0, p.width));
    }
  }
  store_group(out + row, x0, p.width, c, acc.sum / acc.weight_sum);
}

template <int kMode>
void blur_tile_y_impl(const KernelParams& p, const float* in, float* out, int x_begin, int x_end,
                      int y_begin, int y_end) {
  for (int y = y_begin; y < y_end; ++y) {
    for (int x0 = x_begin; x0 < x_end; x0 += kLanes) {
      if (x0 + kLanes <= p.width) {
        blur_group_y<kMode, true>(p, in, out, x0, y);
      } else {
        blur_group_y<kMode, false>(p, in, out, x0, y);
      }
    }
  }
}

Mode mode_of(const KernelParams& p) {
  if (!(p.sharpness > 0.0f)) return kGaussian;
  return p.depth_scale * p.depth_scale >= 1.5f * kCutoff ? kBilateralSharp : kBilateral;
}

}  // namespace

void blur_rows_x(const KernelParams& p, const float* in, float* out, int y_begin, int y_end) {
  switch (mode_of(p)) {
    case kGaussian:
      blur_rows_x_impl<kGaussian>(p, in, out, y_begin, y_end);
      break;
    case kBilateral:
      blur_rows_x_impl<kBilateral>(p, in, out, y_begin, y_end);
      break;
    case kBilateralSharp:
      blur_rows_x_impl<kBilateralSharp>(p, in, out, y_begin, y_end);
      break;
  }
}

void blur_tile_y(const KernelParams& p, const float* in, float* out, int x_begin, int x_end,
                 int y_begin, int y_end) {
  switch (mode_of(p)) {
    case kGaussian:
      blur_tile_y_impl<kGaussian>(p, in, out, x_begin, x_end, y_begin, y_end);
      break;
    case kBilateral:
      blur_tile_y_impl<kBilateral>(p, in, out, x_begin, x_end, y_begin, y_end);
      break;
    case kBilateralSharp:
      blur_tile_y_impl<kBilateralSharp>(p, in, out, x_begin, x_end, y_begin, y_end);
      break;
  }
}
