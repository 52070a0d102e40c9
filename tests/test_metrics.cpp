// Error metrics (softao/metrics.hpp) against hand-computed values.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "softao/metrics.hpp"

using softao::compute_depth_metrics;
using softao::compute_error_metrics;
using softao::DepthMetrics;
using softao::ErrorMetrics;

namespace {

std::vector<float> ramp_image(int width, int height) {
  std::vector<float> image(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < image.size(); ++i) {
    image[i] = 0.2f + 0.5f * static_cast<float>((i * 37) % 101) / 100.0f;
  }
  return image;
}

}  // namespace

TEST_CASE("identical images have zero error and SSIM 1", "[metrics]") {
  const std::vector<float> image = ramp_image(23, 17);
  ErrorMetrics metrics;
  REQUIRE(compute_error_metrics(image, image, 23, 17, {}, metrics).ok());
  CHECK(metrics.count == 23u * 17u);
  CHECK(metrics.mae == 0.0);
  CHECK(metrics.rmse == 0.0);
  CHECK(metrics.p99 == 0.0);
  CHECK(metrics.max_abs == 0.0);
  CHECK(metrics.bias == 0.0);
  CHECK(std::isinf(metrics.psnr));
  CHECK(metrics.ssim == Approx(1.0).margin(1e-12));
}

TEST_CASE("a constant offset shows as bias and MAE", "[metrics]") {
  const std::vector<float> reference = ramp_image(32, 20);
  std::vector<float> test = reference;
  for (float& value : test) value += 0.125f;  // exact in float for these values
  ErrorMetrics metrics;
  REQUIRE(compute_error_metrics(reference, test, 32, 20, {}, metrics).ok());
  CHECK(metrics.bias == Approx(0.125).margin(1e-7));
  CHECK(metrics.mae == Approx(0.125).margin(1e-7));
  CHECK(metrics.rmse == Approx(0.125).margin(1e-7));
  CHECK(metrics.max_abs == Approx(0.125).margin(1e-7));
  CHECK(metrics.p99 == Approx(0.125).margin(1e-7));
  CHECK(metrics.psnr == Approx(10.0 * std::log10(64.0)).epsilon(1e-6));
  CHECK(metrics.ssim < 1.0);

  std::vector<float> darker = reference;
  for (float& value : darker) value -= 0.125f;
  REQUIRE(compute_error_metrics(reference, darker, 32, 20, {}, metrics).ok());
  CHECK(metrics.bias == Approx(-0.125).margin(1e-7));
  CHECK(metrics.mae == Approx(0.125).margin(1e-7));
}

TEST_CASE("a 2x2 case computed by hand", "[metrics]") {
  // Errors B - A: +0.1, 0, -0.2, 0.
  const std::vector<float> a = {0.0f, 0.5f, 1.0f, 0.25f};
  const std::vector<float> b = {0.1f, 0.5f, 0.8f, 0.25f};
  ErrorMetrics metrics;
  REQUIRE(compute_error_metrics(a, b, 2, 2, {}, metrics).ok());
  CHECK(metrics.count == 4u);
  CHECK(metrics.mae == Approx(0.3 / 4).margin(1e-7));
  CHECK(metrics.bias == Approx(-0.1 / 4).margin(1e-7));
  CHECK(metrics.rmse == Approx(std::sqrt(0.05 / 4)).margin(1e-7));
  CHECK(metrics.max_abs == Approx(0.2).margin(1e-7));
  CHECK(metrics.p99 == Approx(0.2).margin(1e-7));  // nearest rank: ceil(0.99 * 4) = 4th
  CHECK(metrics.psnr == Approx(10.0 * std::log10(4 / 0.05)).epsilon(1e-5));
}

TEST_CASE("p99 is the nearest-rank 99th percentile", "[metrics]") {
  // |errors| = 0.01, 0.02, ..., 1.00 (in a scrambled order): the 99th smallest is 0.99.
  std::vector<float> reference(100, 0.0f), test(100);
  for (int i = 0; i < 100; ++i) {
    test[static_cast<std::size_t>((i * 37) % 100)] = static_cast<float>(i + 1) / 100.0f;
  }
  ErrorMetrics metrics;
  REQUIRE(compute_error_metrics(reference, test, 10, 10, {}, metrics).ok());
  CHECK(metrics.p99 == Approx(0.99).margin(1e-6));
  CHECK(metrics.max_abs == Approx(1.0).margin(1e-6));
  CHECK(metrics.mae == Approx(0.505).margin(1e-6));
}

TEST_CASE("SSIM of two constant images is the luminance term", "[metrics]") {
  const std::vector<float> a(16 * 16, 0.5f), b(16 * 16, 0.6f);
  ErrorMetrics metrics;
  REQUIRE(compute_error_metrics(a, b, 16, 16, {}, metrics).ok());
  const double x = 0.5, y = static_cast<double>(0.6f), c1 = 1e-4;
  CHECK(metrics.ssim == Approx((2 * x * y + c1) / (x * x + y * y + c1)).epsilon(1e-9));
}

TEST_CASE("SSIM of a 2x1 image with swapped values, by hand", "[metrics]") {
  // Each pixel's clipped window holds itself (tap 1) and its neighbour (tap e^{-1/4.5}),
  // renormalised to w0 + w1 = 1; A = (0, 1) and B = (1, 0) give both pixels the same statistics:
  // means w1 and w0, variances w0 w1, covariance -w0 w1.
  const std::vector<float> a = {0.0f, 1.0f}, b = {1.0f, 0.0f};
  ErrorMetrics metrics;
  REQUIRE(compute_error_metrics(a, b, 2, 1, {}, metrics).ok());
  const double g1 = std::exp(-1.0 / 4.5);
  const double w0 = 1.0 / (1.0 + g1), w1 = g1 / (1.0 + g1);
  const double c1 = 1e-4, c2 = 9e-4;
  const double expected =
      (2 * w0 * w1 + c1) / (w0 * w0 + w1 * w1 + c1) * (-2 * w0 * w1 + c2) / (2 * w0 * w1 + c2);
  CHECK(metrics.ssim == Approx(expected).epsilon(1e-9));
  CHECK(metrics.ssim < 0.0);  // anti-correlated
}

TEST_CASE("the depth mask restricts the compared pixels", "[metrics]") {
  const std::vector<float> a = {0.5f, 0.5f, 0.5f, 1.0f};
  const std::vector<float> b = {0.5f, 0.75f, 0.5f, 0.0f};  // last pixel: background, ignored
  const std::vector<float> depth = {1.0f, 2.0f, 3.0f, 0.0f};
  ErrorMetrics metrics;
  REQUIRE(compute_error_metrics(a, b, 4, 1, depth, metrics).ok());
  CHECK(metrics.count == 3u);
  CHECK(metrics.max_abs == Approx(0.25));
  CHECK(metrics.mae == Approx(0.25 / 3));
  CHECK(metrics.bias == Approx(0.25 / 3));

  const std::vector<float> nothing(4, 0.0f);
  REQUIRE(compute_error_metrics(a, b, 4, 1, nothing, metrics).ok());
  CHECK(metrics.count == 0u);
  CHECK(metrics.mae == 0.0);
}

TEST_CASE("metrics reject size mismatches and non-finite values", "[metrics]") {
  const std::vector<float> four(4, 0.5f), six(6, 0.5f);
  ErrorMetrics metrics;
  softao::Status status = compute_error_metrics(four, six, 2, 2, {}, metrics);
  CHECK_FALSE(status.ok());
  CHECK_THAT(status.message(), Catch::Contains("size mismatch"));
  CHECK_FALSE(compute_error_metrics(four, four, 3, 2, {}, metrics).ok());
  CHECK_FALSE(compute_error_metrics(four, four, 2, 2, six, metrics).ok());
  CHECK_FALSE(compute_error_metrics(four, four, 0, 0, {}, metrics).ok());

  std::vector<float> broken = four;
  broken[3] = std::numeric_limits<float>::quiet_NaN();
  status = compute_error_metrics(four, broken, 2, 2, {}, metrics);
  CHECK_FALSE(status.ok());
  CHECK_THAT(status.message(), Catch::Contains("(1, 1)"));
}

TEST_CASE("depth comparison counts coverage mismatches and relative error", "[metrics]") {
  const std::vector<float> a = {0.0f, 1.0f, 2.0f, 4.0f, 0.0f, 8.0f};
  const std::vector<float> b = {1.0f, 0.0f, 2.2f, 4.0f, 0.0f, 6.0f};
  DepthMetrics metrics;
  REQUIRE(compute_depth_metrics(a, b, 3, 2, metrics).ok());
  CHECK(metrics.coverage_mismatches == 2u);
  CHECK(metrics.covered_in_both == 3u);
  CHECK(metrics.mean_relative_error == Approx((0.1 + 0.0 + 0.25) / 3).epsilon(1e-6));
  CHECK(metrics.max_relative_error == Approx(0.25).epsilon(1e-6));

  const std::vector<float> short_b(5, 1.0f);
  CHECK_FALSE(compute_depth_metrics(a, short_b, 3, 2, metrics).ok());
}

#ifdef SOFTAO_CLI_PATH
// `softao compare` as scripts see it (the binary built alongside).
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "softao/image.hpp"
#include "test_util.hpp"

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

CliRun softao_compare(const std::string& args) {
  const std::string base = softao::test::temp_path("compare_run");
  const std::string command = std::string("'") + SOFTAO_CLI_PATH + "' compare " + args + " >'" +
                              base + ".out' 2>'" + base + ".err'";
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(base + ".out");
  run.err = slurp(base + ".err");
  return run;
}

std::string write_image(const std::string& name, const std::vector<float>& pixels, int width,
                        int height, int channels = 1) {
  const std::string path = softao::test::temp_path(name);
  REQUIRE(softao::write_pfm(path, pixels.data(), width, height, channels).ok());
  return path;
}

bool one_error_line(const std::string& err) {
  return err.rfind("softao: ", 0) == 0 && err.find('\n') == err.size() - 1;
}

}  // namespace

TEST_CASE("softao compare prints the metrics as text and JSON", "[metrics][cli]") {
  const std::string a = write_image("cmp_a.pfm", {0.0f, 0.5f, 1.0f, 0.25f}, 2, 2);
  const std::string b = write_image("cmp_b.pfm", {0.1f, 0.5f, 0.8f, 0.25f}, 2, 2);
  const std::string depth = write_image("cmp_depth.pfm", {1.0f, 0.0f, 1.0f, 1.0f}, 2, 2);

  const CliRun text = softao_compare("'" + a + "' '" + b + "'");
  CHECK(text.exit_code == 0);
  CHECK(text.out.find("mae        0.075") != std::string::npos);
  CHECK(text.out.find("bias       -0.025") != std::string::npos);

  const CliRun json = softao_compare("'" + a + "' '" + b + "' --json --mask='" + depth + "'");
  CHECK(json.exit_code == 0);
  CHECK(json.out.front() == '{');
  CHECK(json.out.find("\"count\": 3") != std::string::npos);             // pixel (1, 0) masked out
  CHECK(json.out.find("\"max_abs\": 0.19999998") != std::string::npos);  // 1 - 0.8f
  CHECK(json.out.find("\"ssim\": ") != std::string::npos);

  const CliRun same = softao_compare("'" + a + "' '" + a + "' --json");
  CHECK(same.out.find("\"psnr\": null") != std::string::npos);
  CHECK(same.out.find("\"mae\": 0,") != std::string::npos);

  const CliRun depths = softao_compare("--depth '" + depth + "' '" + b + "'");
  CHECK(depths.exit_code == 0);
  CHECK(depths.out.find("coverage_mismatches  1") != std::string::npos);  // b's (0,0) is > 0
}

TEST_CASE("softao compare fails in one line for bad input", "[metrics][cli]") {
  const std::string a = write_image("cmp_bad_a.pfm", std::vector<float>(6, 0.5f), 3, 2);
  const std::string wide = write_image("cmp_bad_wide.pfm", std::vector<float>(8, 0.5f), 4, 2);
  const std::string rgb = write_image("cmp_bad_rgb.pfm", std::vector<float>(18, 0.5f), 3, 2, 3);
  const std::string junk = softao::test::temp_path("cmp_bad_junk.pfm");
  std::ofstream(junk) << "P6\n1 1\n255\n";

  struct Case {
    std::string args;
    std::string says;
  };
  const Case cases[] = {
      {"'" + a + "'", "two images"},
      {"'" + a + "' '" + softao::test::temp_path("cmp_missing.pfm") + "'", "cmp_missing.pfm"},
      {"'" + a + "' '" + junk + "'", "not a PFM"},
      {"'" + a + "' '" + wide + "'", "size mismatch"},
      {"'" + a + "' '" + rgb + "'", "channel mismatch"},
      {"'" + a + "' '" + a + "' --mask '" + wide + "'", "--mask"},
      {"'" + a + "' '" + a + "' --frobnicate", "--frobnicate"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const CliRun run = softao_compare(c.args);
    CHECK(run.exit_code == 2);
    CHECK(one_error_line(run.err));
    CHECK(run.err.find(c.says) != std::string::npos);
    CHECK(run.out.empty());
  }
}
#endif  // SOFTAO_CLI_PATH
