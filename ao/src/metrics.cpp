// softao — image error metrics (MAE, RMSE, p99, max, bias, PSNR, SSIM) and depth comparison.
#include "softao/metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace softao {
namespace {

constexpr int kSsimHalfWidth = 5;  // 11 × 11 window
constexpr double kSsimSigma = 1.5;
constexpr double kSsimC1 = 0.01 * 0.01;  // (K1 L)², L = 1
constexpr double kSsimC2 = 0.03 * 0.03;  // (K2 L)²

std::string pixel_name(std::size_t index, int width) {
  const std::size_t w = static_cast<std::size_t>(width);
  std::string name = "(";  // appended piecewise: GCC 12 misfires -Wrestrict on "(" + string
  name += std::to_string(index % w);
  name += ", ";
  name += std::to_string(index / w);
  name += ")";
  return name;
}

Status check_sizes(const char* what, std::span<const float> reference, std::span<const float> test,
                   int width, int height) {
  if (width <= 0 || height <= 0) {
    return Status::error(std::string(what) + ": bad image size " + std::to_string(width) + "x" +
                         std::to_string(height));
  }
  const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (reference.size() != expected || test.size() != expected) {
    return Status::error(std::string(what) + ": size mismatch: " + std::to_string(width) + "x" +
                         std::to_string(height) + " needs " + std::to_string(expected) +
                         " values, the reference has " + std::to_string(reference.size()) +
                         " and the test image " + std::to_string(test.size()));
  }
  return {};
}

std::array<double, 2 * kSsimHalfWidth + 1> gaussian_taps() {
  std::array<double, 2 * kSsimHalfWidth + 1> taps{};
  double sum = 0.0;
  for (int k = -kSsimHalfWidth; k <= kSsimHalfWidth; ++k) {
    const double weight = std::exp(-(k * k) / (2.0 * kSsimSigma * kSsimSigma));
    taps[static_cast<std::size_t>(k + kSsimHalfWidth)] = weight;
    sum += weight;
  }
  for (double& tap : taps) tap /= sum;
  return taps;
}

// Separable Gaussian filter of one plane with zeros outside the image.
void gaussian_filter(std::vector<double>& plane, std::vector<double>& scratch, int width,
                     int height) {
  static const auto taps = gaussian_taps();
  const auto at = [width](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  };
  scratch.assign(plane.size(), 0.0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double sum = 0.0;
      for (int k = -kSsimHalfWidth; k <= kSsimHalfWidth; ++k) {
        const int sx = x + k;
        if (sx >= 0 && sx < width) {
          sum += taps[static_cast<std::size_t>(k + kSsimHalfWidth)] * plane[at(sx, y)];
        }
      }
      scratch[at(x, y)] = sum;
    }
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double sum = 0.0;
      for (int k = -kSsimHalfWidth; k <= kSsimHalfWidth; ++k) {
        const int sy = y + k;
        if (sy >= 0 && sy < height) {
          sum += taps[static_cast<std::size_t>(k + kSsimHalfWidth)] * scratch[at(x, sy)];
        }
      }
      plane[at(x, y)] = sum;
    }
  }
}

// Mean SSIM over the pixels where `use` is set. A window's statistics are the Gaussian-weighted
// moments of its used pixels, the weights renormalised to sum to 1 (so borders and mask edges
// are handled alike): the six weighted sums are plain separable filters of masked planes.
double mean_ssim(std::span<const float> a, std::span<const float> b, const std::vector<char>& use,
                 int width, int height) {
  const std::size_t n = use.size();
  std::array<std::vector<double>, 6> planes;  // m, m a, m b, m a², m b², m a b
  for (auto& plane : planes) plane.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const double x = static_cast<double>(a[i]);
    const double y = static_cast<double>(b[i]);
    planes[0][i] = 1.0;
    planes[1][i] = x;
    planes[2][i] = y;
    planes[3][i] = x * x;
    planes[4][i] = y * y;
    planes[5][i] = x * y;
  }
  std::vector<double> scratch;
  for (auto& plane : planes) gaussian_filter(plane, scratch, width, height);

  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const double weight = planes[0][i];  // > 0: the centre tap is always used
    const double mean_a = planes[1][i] / weight;
    const double mean_b = planes[2][i] / weight;
    const double var_a = planes[3][i] / weight - mean_a * mean_a;
    const double var_b = planes[4][i] / weight - mean_b * mean_b;
    const double cov = planes[5][i] / weight - mean_a * mean_b;
    const double luminance =
        (2.0 * mean_a * mean_b + kSsimC1) / (mean_a * mean_a + mean_b * mean_b + kSsimC1);
    const double structure = (2.0 * cov + kSsimC2) / (var_a + var_b + kSsimC2);
    sum += luminance * structure;
    ++count;
  }
  return count > 0 ? sum / static_cast<double>(count) : 1.0;
}

}  // namespace

Status compute_error_metrics(std::span<const float> reference, std::span<const float> test,
                             int width, int height, std::span<const float> mask_depth,
                             ErrorMetrics& out) {
  out = {};
  if (Status status = check_sizes("compare", reference, test, width, height); !status) {
    return status;
  }
  const std::size_t n = reference.size();
  if (!mask_depth.empty() && mask_depth.size() != n) {
    return Status::error("compare: mask size mismatch: " + std::to_string(mask_depth.size()) +
                         " values for a " + std::to_string(width) + "x" + std::to_string(height) +
                         " image");
  }

  std::vector<char> use(n, 1);
  std::vector<double> abs_errors;
  abs_errors.reserve(n);
  double sum_abs = 0.0, sum_sq = 0.0, sum_signed = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask_depth.empty() && !(mask_depth[i] > 0.0f)) {
      use[i] = 0;
      continue;
    }
    if (!std::isfinite(reference[i])) {
      return Status::error("compare: the reference has a non-finite value at pixel " +
                           pixel_name(i, width));
    }
    if (!std::isfinite(test[i])) {
      return Status::error("compare: the test image has a non-finite value at pixel " +
                           pixel_name(i, width));
    }
    const double error = static_cast<double>(test[i]) - static_cast<double>(reference[i]);
    sum_signed += error;
    sum_abs += std::abs(error);
    sum_sq += error * error;
    abs_errors.push_back(std::abs(error));
  }
  out.count = abs_errors.size();
  if (out.count == 0) {
    out.psnr = std::numeric_limits<double>::infinity();
    return {};
  }
  const double count = static_cast<double>(out.count);
  out.mae = sum_abs / count;
  out.bias = sum_signed / count;
  const double mse = sum_sq / count;
  out.rmse = std::sqrt(mse);
  out.psnr = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  out.max_abs = *std::max_element(abs_errors.begin(), abs_errors.end());
  const std::size_t rank = (99 * abs_errors.size() + 99) / 100;  // ceil(0.99 n), >= 1
  std::nth_element(abs_errors.begin(), abs_errors.begin() + static_cast<std::ptrdiff_t>(rank - 1),
                   abs_errors.end());
  out.p99 = abs_errors[rank - 1];
  out.ssim = mean_ssim(reference, test, use, width, height);
  return {};
}

Status compute_depth_metrics(std::span<const float> reference, std::span<const float> test,
                             int width, int height, DepthMetrics& out) {
  out = {};
  if (Status status = check_sizes("compare --depth", reference, test, width, height); !status) {
    return status;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (!std::isfinite(reference[i]) || !std::isfinite(test[i])) {
      return Status::error(std::string("compare --depth: the ") +
                           (std::isfinite(reference[i]) ? "test" : "reference") +
                           " depth has a non-finite value at pixel " + pixel_name(i, width));
    }
    const bool covered_a = reference[i] > 0.0f;
    const bool covered_b = test[i] > 0.0f;
    if (covered_a != covered_b) ++out.coverage_mismatches;
    if (!covered_a || !covered_b) continue;
    const double a = static_cast<double>(reference[i]);
    const double relative = std::abs(a - static_cast<double>(test[i])) / a;
    sum += relative;
    out.max_relative_error = std::max(out.max_relative_error, relative);
    ++out.covered_in_both;
  }
  if (out.covered_in_both > 0) {
    out.mean_relative_error = sum / static_cast<double>(out.covered_in_both);
  }
  return {};
}

}  // namespace softao
