// softao — HBAO kernel (Bavoil & Sainz 2008), written once against the 8-lane wrapper.
// Included from hbao_scalar.cpp and hbao_avx2.cpp inside
//   namespace softao::hbao_<path> { using namespace simd_<path>; ... }
// Eight horizontally adjacent pixels are marched together; every per-lane decision is a mask and
// a select, and the only branches are on whole groups (all lanes done), so both paths execute
// the same operations in the same order and give bit-identical results.

namespace {

using hbao_detail::KernelParams;

// Eight floats of `row` from x0, lanes past `count` read as 0 (background).
inline vfloat load_group(const float* row, int x0, int count) {
  if (count == kLanes) return load(row + x0);
  return gather(row + x0, iota_i(), mask_first(count));
}

inline vmask is_foreground(vfloat depth) {
  return is_finite(depth) & (depth > splat(0.0f));
}

// The per-pixel state that stays fixed while the directions are marched.
struct PixelGroup {
  vmask active;                 // foreground with a projected radius of at least one pixel
  vfloat depth;               // z of P (linear depth)
  vfloat centre_x, centre_y;  // pixel centre, image coordinates
  vfloat px, py;              // P.x, P.y (P.z = -depth)
  vfloat rx, ry;              // eye ray r = P / z (r.z = -1)
  vfloat nx, ny, nz;          // face normal, turned to face the camera
  vfloat n_dot_r;             // N . r  (<= 0)
  vfloat step_count;          // n = min(steps, floor(Rpx)) as a float
  vfloat step_pixels;         // Rpx / (n + 1)
  vfloat rotation_cos, rotation_sin, jitter;
};

inline PixelGroup setup_group(const KernelParams& p, int x0, int y, int count, vfloat depth) {
  PixelGroup g;
  const vmask foreground = is_foreground(depth);
  const vfloat safe_depth = select(foreground, depth, splat(1.0f));
  const vfloat radius_pixels =
      min(splat(p.radius * p.focal_pixels) / safe_depth, splat(hbao_detail::kMaxRadiusPixels));
  g.active = foreground & (radius_pixels >= splat(1.0f));
  g.depth = safe_depth;
  g.centre_x = iota_f() + splat(static_cast<float>(x0) + 0.5f);
  g.centre_y = splat(static_cast<float>(y) + 0.5f);
  // Same affine form as the samples' reconstruction, so S at P's own pixel is exactly P.
  g.rx = fma(iota_f() + splat(static_cast<float>(x0)), splat(p.ray_step_x), splat(p.ray_origin_x));
  g.ry = fma(splat(static_cast<float>(y)), splat(p.ray_step_y), splat(p.ray_origin_y));
  g.px = g.rx * safe_depth;
  g.py = g.ry * safe_depth;

  const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  vfloat nx = load_group(p.normal_x + row, x0, count);
  vfloat ny = load_group(p.normal_y + row, x0, count);
  vfloat nz = load_group(p.normal_z + row, x0, count);
  // N . r with r.z = -1; a normal facing away from the eye is turned around (then the tangent
  // below always points along the march direction).
  vfloat n_dot_r = nx * g.rx + ny * g.ry - nz;
  const vmask facing_away = n_dot_r > splat(0.0f);
  const vfloat zero = splat(0.0f);
  g.nx = select(facing_away, zero - nx, nx);
  g.ny = select(facing_away, zero - ny, ny);
  g.nz = select(facing_away, zero - nz, nz);
  g.n_dot_r = select(facing_away, zero - n_dot_r, n_dot_r);

  g.step_count = min(splat(static_cast<float>(p.steps)), floor(radius_pixels));
  g.step_pixels = radius_pixels / (g.step_count + splat(1.0f));
  const int tile_row = y & (noise::kTileSize - 1);
  g.rotation_cos = load(p.noise_cos[tile_row]);
  g.rotation_sin = load(p.noise_sin[tile_row]);
  g.jitter = load(p.noise_jitter[tile_row]);
  return g;
}

// sin(h0) for h0 = min(t + bias, pi/2), t the elevation of the face tangent along the march.
// The tangent T = (N.Rv) r - (N.r) Rv is exact under perspective: it lies in the face plane
// (T.N = 0) and in the slice plane spanned by the eye ray r and its per-pixel change Rv.
inline vfloat initial_sin_horizon(const KernelParams& p, const PixelGroup& g, vfloat dir_x,
                                 vfloat dir_y) {
  const vfloat ray_step_x = dir_x * splat(p.ray_step_x);
  const vfloat ray_step_y = dir_y * splat(p.ray_step_y);
  const vfloat n_dot_step = g.nx * ray_step_x + g.ny * ray_step_y;
  const vfloat tx = n_dot_step * g.rx - g.n_dot_r * ray_step_x;
  const vfloat ty = n_dot_step * g.ry - g.n_dot_r * ray_step_y;
  const vfloat tz = splat(0.0f) - n_dot_step;  // r.z = -1, Rv.z = 0
  const vfloat txy_squared = tx * tx + ty * ty;
  const vfloat inv_length = splat(1.0f) / sqrt(max(txy_squared + tz * tz, splat(1e-30f)));
  const vfloat sin_t = tz * inv_length;
  const vfloat cos_t = sqrt(txy_squared) * inv_length;
  const vfloat sin_h = sin_t * splat(p.cos_bias) + cos_t * splat(p.sin_bias);
  const vfloat cos_h = cos_t * splat(p.cos_bias) - sin_t * splat(p.sin_bias);
  return select(cos_h < splat(0.0f), splat(1.0f), sin_h);  // t + bias past pi/2: clamp
}

// Distance in pixels along (dir_x, dir_y) from the pixel centre to the image border: samples at
// or beyond it are off screen, and so is every later one on the same ray.
inline vfloat distance_to_border(const KernelParams& p, const PixelGroup& g, vfloat dir_x,
                                vfloat dir_y) {
  const vfloat zero = splat(0.0f), huge = splat(3.0e38f);
  const vfloat to_x =
      select(dir_x > zero, splat(static_cast<float>(p.width)) - g.centre_x, zero - g.centre_x);
  const vfloat to_y =
      select(dir_y > zero, splat(static_cast<float>(p.height)) - g.centre_y, zero - g.centre_y);
  const vfloat tx = select(dir_x == zero, huge, to_x / select(dir_x == zero, splat(1.0f), dir_x));
  const vfloat ty = select(dir_y == zero, huge, to_y / select(dir_y == zero, splat(1.0f), dir_y));
  return min(tx, ty);
}

// The march state of one direction for all lanes.
struct March {
  vfloat dir_x, dir_y;
  vfloat border;  // distance_to_border
  vfloat sin_h;   // current horizon
  vfloat ao;      // attenuated horizon sum
  vmask alive;
};

inline March start_march(const KernelParams& p, const PixelGroup& g, vfloat dir_x, vfloat dir_y) {
  March m;
  m.dir_x = dir_x;
  m.dir_y = dir_y;
  m.border = distance_to_border(p, g, dir_x, dir_y);
  m.sin_h = initial_sin_horizon(p, g, dir_x, dir_y);
  m.ao = splat(0.0f);
  m.alive = g.active;
  return m;
}

// One step of one direction. Eye-ray reconstruction is affine in the snapped pixel:
// ray_x(q + 0.5) = q * ray_step_x + ray_origin_x, evaluated with one FMA (both paths).
inline void march_step(const KernelParams& p, const PixelGroup& g, vfloat step, vfloat distance,
                       March& m) {
  m.alive = m.alive & (step <= g.step_count) & (distance < m.border);
  const vfloat sample_x = fma(m.dir_x, distance, g.centre_x);
  const vfloat sample_y = fma(m.dir_y, distance, g.centre_y);
  // Snap to the pixel holding the point (clamped: the index must stay in the image).
  const vfloat qx = floor(min(max(sample_x, splat(0.0f)), splat(static_cast<float>(p.width - 1))));
  const vfloat qy = floor(min(max(sample_y, splat(0.0f)), splat(static_cast<float>(p.height - 1))));
  const vint index = to_int_trunc(qy) * splat_i(p.width) + to_int_trunc(qx);
  const vfloat sample_depth = gather(p.depth, index, m.alive);
  // Background (0), NaN and negative depths fail this; +Inf fails the radius test below.
  const vmask occluder = m.alive & (sample_depth > splat(0.0f));
  const vfloat vx =
      fma(fma(qx, splat(p.ray_step_x), splat(p.ray_origin_x)), sample_depth, splat(0.0f) - g.px);
  const vfloat vy =
      fma(fma(qy, splat(p.ray_step_y), splat(p.ray_origin_y)), sample_depth, splat(0.0f) - g.py);
  const vfloat vz = g.depth - sample_depth;  // S.z - P.z, positive towards the eye
  const vfloat distance_squared = fma(vx, vx, fma(vy, vy, vz * vz));
  const vfloat sin_s = vz / sqrt(max(distance_squared, splat(1e-30f)));
  const vmask raise = occluder & (distance_squared < splat(p.radius_squared)) & (sin_s > m.sin_h);
  const vfloat falloff = fma(distance_squared, splat(-p.inv_radius_squared), splat(1.0f));
  m.ao = m.ao + select(raise, falloff * (sin_s - m.sin_h), splat(0.0f));
  m.sin_h = select(raise, sin_s, m.sin_h);
}

// Marches kCount directions together: their steps are independent, so interleaving them hides
// the gather and sqrt/divide latencies of one behind the other. kCount is a compile-time
// constant so the march states stay in registers.
template <int kCount>
inline vfloat march_directions(const KernelParams& p, const PixelGroup& g, March* m) {
  const vfloat jitter_distance = g.jitter * g.step_pixels;
  for (int s = 1; s <= p.steps; ++s) {
    const vfloat step = splat(static_cast<float>(s));
    const vfloat distance = fma(step, g.step_pixels, jitter_distance);
    vmask any_alive = m[0].alive;
    for (int k = 1; k < kCount; ++k) any_alive = any_alive | m[k].alive;
    if (!any(any_alive)) break;
    for (int k = 0; k < kCount; ++k) march_step(p, g, step, distance, m[k]);
  }
  vfloat sum = m[0].ao;
  for (int k = 1; k < kCount; ++k) sum = sum + m[k].ao;
  return sum;
}

inline vfloat hbao_group(const KernelParams& p, const PixelGroup& g) {
  vfloat sum = splat(0.0f);
  for (int d = 0; d < p.directions; d += 2) {
    March m[2];
    const int count = d + 1 < p.directions ? 2 : 1;
    for (int k = 0; k < count; ++k) {
      // Base direction rotated by the per-pixel angle, image coordinates (y down).
      const vfloat base_cos = splat(p.direction_cos[d + k]);
      const vfloat base_sin = splat(p.direction_sin[d + k]);
      const vfloat dir_x = base_cos * g.rotation_cos - base_sin * g.rotation_sin;
      const vfloat dir_y = base_sin * g.rotation_cos + base_cos * g.rotation_sin;
      m[k] = start_march(p, g, dir_x, dir_y);
    }
    sum = sum + (count == 2 ? march_directions<2>(p, g, m) : march_directions<1>(p, g, m));
  }
  const vfloat k_a = min(max(splat(1.0f) - splat(p.scale) * sum, splat(0.0f)), splat(1.0f));
  return select(g.active, k_a, splat(1.0f));
}

}  // namespace

void hbao_row(const KernelParams& p, int y, float* out_row) {
  const float* depth_row =
      p.depth + static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  for (int x0 = 0; x0 < p.width; x0 += kLanes) {
    const int count = p.width - x0 < kLanes ? p.width - x0 : kLanes;
    const vfloat depth = load_group(depth_row, x0, count);
    vfloat k_a = splat(1.0f);
    if (any(is_foreground(depth))) {  // all-background groups cost nothing
      const PixelGroup group = setup_group(p, x0, y, count, depth);
      if (any(group.active)) k_a = hbao_group(p, group);
    }
    if (count == kLanes) {
      store(out_row + x0, k_a);
    } else {
      store_masked(out_row + x0, mask_first(count), k_a);
    }
  }
}
