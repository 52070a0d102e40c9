// softao — depth-aware (joint bilateral) upsample of a reduced-resolution AO term, written once
// against the SIMD wrapper. Included from upsample_scalar.cpp and upsample_avx2.cpp inside
//   namespace softao::upsample_<path> { using namespace simd_<path>; ... }
// Each full-resolution pixel blends the four reduced pixels around its centre with
//   bilinear weight * (1 - t^2)^2,  t = |z_i - z| / (tolerance * z), 0 for t >= 1,
// so a sample across a depth discontinuity weighs exactly 0 (no halo). When every weight
// vanishes the reduced sample nearest in depth among the 4x4 around the pixel is copied. Lanes are
// adjacent pixels of one row; every per-lane decision is a select, so both paths execute the same
// operations in the same order.
//
// A reduced row is first expanded to full width (its left and right sample's depth and AO per
// full column, exact copies), once per band for all the full rows that use it, so the blend
// reads contiguous vectors instead of gathering eight values per group.

namespace {

using upsample_detail::KernelParams;

// `count` floats of `row` from x0, the rest read as 0 (background).
inline vfloat load_group(const float* row, int x0, int count) {
  if (count == kLanes) return load(row + x0);
  return gather(row + x0, iota_i(), mask_first(count));
}

// One reduced row expanded to full width: depth and AO of the left and right sample per column.
struct ExpandedRow {
  float* depth_left;
  float* depth_right;
  float* ao_left;
  float* ao_right;
  int row = -1;  // the reduced row held, -1 for none
};

void expand(const KernelParams& p, int reduced_row, ExpandedRow& e) {
  const std::size_t offset =
      static_cast<std::size_t>(reduced_row) * static_cast<std::size_t>(p.reduced_width);
  const float* depth = p.reduced_depth + offset;
  const float* ao = p.reduced_ao + offset;
  for (int x = 0; x < p.padded_width; ++x) {
    const int left = p.column_left[x], right = p.column_right[x];
    e.depth_left[x] = depth[left];
    e.depth_right[x] = depth[right];
    e.ao_left[x] = ao[left];
    e.ao_right[x] = ao[right];
  }
  e.row = reduced_row;
}

struct Blend {
  vfloat weight_sum;
  vfloat ao_sum;
};

// One of the four reduced samples for all lanes. `bilinear` is its spatial weight.
inline void add_sample(Blend& b, vfloat sample_depth, vfloat sample_ao, vfloat depth,
                       vfloat depth_scale, vfloat bilinear) {
  const vfloat zero = splat(0.0f);
  const vmask valid = sample_depth > zero;  // reduced depth is finite > 0 or exactly 0
  const vfloat difference = sample_depth - depth;
  const vfloat t = difference * depth_scale;
  const vfloat falloff = max(splat(1.0f) - t * t, zero);
  const vfloat weight = select(valid, bilinear * (falloff * falloff), zero);
  b.weight_sum = b.weight_sum + weight;
  b.ao_sum = b.ao_sum + weight * sample_ao;
}

// The fallback where a pixel's four bilinear weights all vanished: the value of the reduced
// sample nearest in depth to z among the 4x4 around the pixel (the four bilinear ones and a ring
// of one more), so a pixel just outside a silhouette whose four samples all lie on the nearer
// object still finds its own surface one reduced pixel farther out. All `lost` lanes at once
// (on sponza at half resolution, grazing floors make it common enough that the per-lane scalar
// loop was a third of the upsample). Candidates go in scan order and a strictly nearer one
// wins, so ties go to the first; clamping at the image edges only repeats a candidate right
// after itself, which never changes the choice.
inline vfloat nearest_in_depth(const KernelParams& p, int x0, int top_row, vfloat z, vmask lost) {
  const int last_row = p.reduced_height - 1;
  const vint last_column = splat_i(p.reduced_width - 1), one_i = splat_i(1);
  const vint left = load_i(p.column_left + x0), right = load_i(p.column_right + x0);
  const vint column[4] = {max_i(left - one_i, splat_i(0)), left, right,
                          min_i(right + one_i, last_column)};
  const int row[4] = {top_row > 0 ? top_row - 1 : 0, top_row,
                      top_row + 1 < last_row ? top_row + 1 : last_row,
                      top_row + 2 < last_row ? top_row + 2 : last_row};
  const vfloat zero = splat(0.0f);
  vfloat best_distance = splat(__builtin_inff());
  vint best = splat_i(0);
  for (int r = 0; r < 4; ++r) {
    const vint row_start = splat_i(row[r] * p.reduced_width);
    for (int c = 0; c < 4; ++c) {
      const vint index = row_start + column[c];
      const vfloat d = gather(p.reduced_depth, index, lost);
      const vfloat distance = abs(d - z);
      const vmask take = lost & (d > zero) & (distance < best_distance);
      best_distance = select(take, distance, best_distance);
      best = select(take, index, best);
    }
  }
  // No foreground sample at all: open.
  const vmask found = lost & (best_distance < splat(__builtin_inff()));
  return select(found, gather(p.reduced_ao, best, found), splat(1.0f));
}

void upsample_row(const KernelParams& p, int y, const ExpandedRow& top, const ExpandedRow& bottom,
                  float fy, float* out_row) {
  const float* depth_row =
      p.depth + static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  const vfloat zero = splat(0.0f), one = splat(1.0f);
  const vfloat weight_y1 = splat(fy);
  const vfloat weight_y0 = splat(1.0f - fy);
  for (int x0 = 0; x0 < p.width; x0 += kLanes) {
    const int count = p.width - x0 < kLanes ? p.width - x0 : kLanes;
    const vfloat depth = load_group(depth_row, x0, count);
    const vmask foreground = is_finite(depth) & (depth > zero);
    vfloat result = one;
    if (any(foreground)) {
      const vfloat safe_depth = select(foreground, depth, one);
      const vfloat depth_scale = splat(p.inv_tolerance) / safe_depth;
      const vfloat weight_x1 = load(p.column_fx + x0);
      const vfloat weight_x0 = one - weight_x1;
      Blend b{zero, zero};
      add_sample(b, load(top.depth_left + x0), load(top.ao_left + x0), safe_depth, depth_scale,
                 weight_x0 * weight_y0);
      add_sample(b, load(top.depth_right + x0), load(top.ao_right + x0), safe_depth, depth_scale,
                 weight_x1 * weight_y0);
      add_sample(b, load(bottom.depth_left + x0), load(bottom.ao_left + x0), safe_depth,
                 depth_scale, weight_x0 * weight_y1);
      add_sample(b, load(bottom.depth_right + x0), load(bottom.ao_right + x0), safe_depth,
                 depth_scale, weight_x1 * weight_y1);
      const vmask blended = b.weight_sum > splat(upsample_detail::kMinWeightSum);
      const vfloat average = b.ao_sum / select(blended, b.weight_sum, one);
      vfloat value = select(blended, average, one);
      // Weights vanished where the four samples lie across a depth jump from the pixel (about
      // f/2 pixels along silhouettes): look one reduced pixel farther for the pixel's surface.
      const vmask lost = andnot(blended, foreground);
      if (any(lost)) value = select(lost, nearest_in_depth(p, x0, top.row, depth, lost), value);
      // Rounding can push a normalised average a hair past 1.
      result = select(foreground, min(max(value, zero), one), one);
    }
    if (count == kLanes) {
      store(out_row + x0, result);
    } else {
      store_masked(out_row + x0, mask_first(count), result);
    }
  }
}

}  // namespace

void upsample_rows(const KernelParams& p, int y_begin, int y_end, float* out, float* scratch) {
  const auto w = static_cast<std::size_t>(p.padded_width);
  ExpandedRow slots[2] = {{scratch, scratch + w, scratch + 2 * w, scratch + 3 * w},
                          {scratch + 4 * w, scratch + 5 * w, scratch + 6 * w, scratch + 7 * w}};
  const int last_row = p.reduced_height - 1;
  for (int y = y_begin; y < y_end; ++y) {
    // The two reduced rows around this row's centre, clamped at the image edges (scalar: the
    // same for every lane).
    const float v = (static_cast<float>(y) + 0.5f) * p.scale_y - 0.5f;
    const float v0 = std::floor(v);
    const float fy = v - v0;
    const int r0 = static_cast<int>(v0);
    const int top_row = r0 < 0 ? 0 : (r0 > last_row ? last_row : r0);
    const int bottom_row = r0 + 1 > last_row ? last_row : (r0 + 1 < 0 ? 0 : r0 + 1);
    // Rows only move down: reuse a slot that already holds one of the two, refill the other.
    const ExpandedRow* top = nullptr;
    const ExpandedRow* bottom = nullptr;
    for (const ExpandedRow& slot : slots) {
      if (slot.row == top_row) top = &slot;
      if (slot.row == bottom_row) bottom = &slot;
    }
    if (top == nullptr) {
      ExpandedRow& free_slot = (bottom == &slots[0]) ? slots[1] : slots[0];
      expand(p, top_row, free_slot);
      top = &free_slot;
      if (bottom_row == top_row) bottom = top;
    }
    if (bottom == nullptr) {
      ExpandedRow& free_slot = (top == &slots[0]) ? slots[1] : slots[0];
      expand(p, bottom_row, free_slot);
      bottom = &free_slot;
    }
    upsample_row(p, y, *top, *bottom, fy,
                 out + static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width));
  }
}
