// softao — the 8×8 transpose of 32-bit lanes that both the AVX2 and the AVX-512 wrappers use to
// store whole vertex records (store_records8): plain AVX2 intrinsics, written once. Included
// inside each wrapper's own namespace, never shared: an inline function compiled for AVX-512 in
// one translation unit and for AVX2 in another would be one symbol, and the linker could hand
// the AVX-512 build to the AVX2 path. Needs <immintrin.h> and <cstddef>.

// Rows [0, count) of the 8×8 transpose of g (row r = lane r of g[0..7]) to p + 8 r, p 32-byte
// aligned: unpacks, shuffles and 128-bit permutes, then one whole-row store each, masked off (no
// access) from row `count` on.
inline void store_transposed8(float* p, const __m256 (&g)[8], int count) {
  const __m256 t0 = _mm256_unpacklo_ps(g[0], g[1]), t1 = _mm256_unpackhi_ps(g[0], g[1]);
  const __m256 t2 = _mm256_unpacklo_ps(g[2], g[3]), t3 = _mm256_unpackhi_ps(g[2], g[3]);
  const __m256 t4 = _mm256_unpacklo_ps(g[4], g[5]), t5 = _mm256_unpackhi_ps(g[4], g[5]);
  const __m256 t6 = _mm256_unpacklo_ps(g[6], g[7]), t7 = _mm256_unpackhi_ps(g[6], g[7]);
  // Columns 0-3 (u[0..3]) and 4-7 (u[4..7]) of rows (0 | 4), (1 | 5), (2 | 6), (3 | 7).
  const __m256 u[8] = {_mm256_shuffle_ps(t0, t2, 0x44), _mm256_shuffle_ps(t0, t2, 0xEE),
                       _mm256_shuffle_ps(t1, t3, 0x44), _mm256_shuffle_ps(t1, t3, 0xEE),
                       _mm256_shuffle_ps(t4, t6, 0x44), _mm256_shuffle_ps(t4, t6, 0xEE),
                       _mm256_shuffle_ps(t5, t7, 0x44), _mm256_shuffle_ps(t5, t7, 0xEE)};
  if (count >= 8) {
    for (std::ptrdiff_t r = 0; r < 4; ++r) {
      _mm256_store_ps(p + 8 * r, _mm256_permute2f128_ps(u[r], u[r + 4], 0x20));
      _mm256_store_ps(p + 8 * (r + 4), _mm256_permute2f128_ps(u[r], u[r + 4], 0x31));
    }
    return;
  }
  const auto keep = [count](std::ptrdiff_t r) { return _mm256_set1_epi32(r < count ? -1 : 0); };
  for (std::ptrdiff_t r = 0; r < 4; ++r) {
    _mm256_maskstore_ps(p + 8 * r, keep(r), _mm256_permute2f128_ps(u[r], u[r + 4], 0x20));
    _mm256_maskstore_ps(p + 8 * (r + 4), keep(r + 4), _mm256_permute2f128_ps(u[r], u[r + 4], 0x31));
  }
}
