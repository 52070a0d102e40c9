// softao — the representative (nearest foreground) pixel of each reduced block, written once
// against the SIMD wrapper. Included from downsample_scalar.cpp, downsample_avx2.cpp and
// downsample_avx512.cpp inside
//   namespace softao::downsample_<path> { using namespace simd_<path>; ... }
// Every path visits a block's pixels in scan order and takes a pixel only when strictly nearer,
// so all of them choose the same pixel (the first of the nearest) and agree bit for bit.
//
// Aligned factor-2 and factor-4 columns run whole groups of lanes: each block row is read as
// contiguous vectors and split by parity (deinterleave), so lane i holds block i's k-th pixel
// without a gather. Other sizes, and a row's last partial group, go pixel by pixel.

namespace {

using downsample_detail::KernelParams;

// One reduced pixel, any block shape.
void pick_pixel(const KernelParams& p, int x, int y_begin, int y_end, std::size_t out) {
  const auto full_width = static_cast<std::size_t>(p.full_width);
  float nearest = __builtin_inff();
  std::size_t chosen = 0;
  for (int fy = y_begin; fy < y_end; ++fy) {
    const std::size_t row = static_cast<std::size_t>(fy) * full_width;
    for (int fx = p.columns[x]; fx < p.columns[x + 1]; ++fx) {
      const float z = p.depth[row + static_cast<std::size_t>(fx)];
      // Foreground is finite and > 0; NaN, +Inf, 0 and negatives all fail one of these.
      if (z > 0.0f && z < nearest) {
        nearest = z;
        chosen = row + static_cast<std::size_t>(fx);
      }
    }
  }
  const bool found = nearest < __builtin_inff();
  p.out_depth[out] = found ? nearest : 0.0f;
  if (p.normal != nullptr) {
    p.out_normal[out] = found ? p.normal[chosen] : kNoNormal;
  }
}

// kLanes reduced pixels from x0 of an aligned row: lane i's block starts at column kFactor·(x0+i).
template <int kFactor>
inline void pick_group(const KernelParams& p, int x0, int y_begin, int y_end, std::size_t out) {
  static_assert(kFactor == 2 || kFactor == 4);
  const auto full_width = static_cast<std::size_t>(p.full_width);
  const vfloat infinity = splat(__builtin_inff()), zero = splat(0.0f);
  const vint lane_offset = iota_i() * splat_i(kFactor);
  vfloat nearest = infinity;
  vint chosen = splat_i(0);
  for (int fy = y_begin; fy < y_end; ++fy) {
    const std::size_t first = static_cast<std::size_t>(fy) * full_width +
                              static_cast<std::size_t>(kFactor) * static_cast<std::size_t>(x0);
    const float* src = p.depth + first;
    vfloat pixel[kFactor];  // pixel[k]: the k-th pixel of each lane's block in this row
    if constexpr (kFactor == 2) {
      deinterleave(load(src), load(src + kLanes), pixel[0], pixel[1]);
    } else {
      vfloat even_a, odd_a, even_b, odd_b;
      deinterleave(load(src), load(src + kLanes), even_a, odd_a);
      deinterleave(load(src + std::ptrdiff_t{2} * kLanes), load(src + std::ptrdiff_t{3} * kLanes),
                   even_b, odd_b);
      deinterleave(even_a, even_b, pixel[0], pixel[2]);
      deinterleave(odd_a, odd_b, pixel[1], pixel[3]);
    }
    const vint index = splat_i(static_cast<std::int32_t>(first)) + lane_offset;
    for (int k = 0; k < kFactor; ++k) {
      const vmask take = (pixel[k] > zero) & (pixel[k] < nearest);
      nearest = select(take, pixel[k], nearest);
      chosen = select(take, index + splat_i(k), chosen);
    }
  }
  const vmask found = nearest < infinity;
  store(p.out_depth + out, select(found, nearest, zero));
  if (p.normal != nullptr) {
    const auto* normal = reinterpret_cast<const std::int32_t*>(p.normal);
    store_i(reinterpret_cast<std::int32_t*>(p.out_normal + out),
            select(found, gather_i(normal, chosen, found),
                   splat_i(static_cast<std::int32_t>(kNoNormal))));
  }
}

}  // namespace

void downsample_row(const KernelParams& p, int y, int y_begin, int y_end) {
  const std::size_t out = static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  int x = 0;
  if (p.aligned_columns && p.factor == 2) {
    for (; x + kLanes <= p.width; x += kLanes) pick_group<2>(p, x, y_begin, y_end, out + x);
  } else if (p.aligned_columns && p.factor == 4) {
    for (; x + kLanes <= p.width; x += kLanes) pick_group<4>(p, x, y_begin, y_end, out + x);
  }
  for (; x < p.width; ++x) pick_pixel(p, x, y_begin, y_end, out + static_cast<std::size_t>(x));
}
