// softao — error metrics of an AO image (or any single-channel image) against a reference, and
// of a depth buffer against a reference depth buffer. Used by `softao compare` and the sweeps.
//
// Images are width × height floats, row-major, top row first (as read_pfm returns them).
#pragma once
#include <cstdint>
#include <span>

#include "softao/status.hpp"

namespace softao {

// Errors are of B (test) against A (reference), over the masked pixels only.
struct ErrorMetrics {
  double mae = 0.0;      // mean |B - A|
  double rmse = 0.0;     // sqrt(mean (B - A)^2)
  double p99 = 0.0;      // 99th percentile of |B - A| (nearest rank: the ceil(0.99 n)-th smallest)
  double max_abs = 0.0;  // max |B - A|
  double bias = 0.0;     // mean (B - A): > 0 means B is too bright (under-occludes)
  double psnr = 0.0;     // 10 log10(1 / mse), peak 1; +infinity for identical images
  // Mean SSIM (Wang et al. 2004): Gaussian 11×11 window, sigma 1.5, C1 = 0.01², C2 = 0.03²
  // (dynamic range 1). With a mask the window statistics use masked pixels only (weights
  // renormalised), and the SSIM map is averaged over masked pixels. 1 for identical images.
  double ssim = 1.0;
  std::uint64_t count = 0;  // pixels compared
};

// `mask_depth` is optional (empty = every pixel): only pixels with mask_depth > 0 are compared,
// e.g. the reference's depth buffer so that background pixels do not dilute the error.
// Fails for a size mismatch or a non-finite value, naming the image and pixel.
Status compute_error_metrics(std::span<const float> reference, std::span<const float> test,
                             int width, int height, std::span<const float> mask_depth,
                             ErrorMetrics& out);

struct DepthMetrics {
  std::uint64_t coverage_mismatches = 0;  // pixels where exactly one of A, B has depth > 0
  std::uint64_t covered_in_both = 0;      // pixels where both have depth > 0
  double mean_relative_error = 0.0;       // mean |A - B| / A over covered_in_both
  double max_relative_error = 0.0;        // max  |A - B| / A over covered_in_both
};

// Depth buffers hold positive linear depth, 0 for background (as --depth-out writes them).
Status compute_depth_metrics(std::span<const float> reference, std::span<const float> test,
                             int width, int height, DepthMetrics& out);

}  // namespace softao
