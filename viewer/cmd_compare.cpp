// softao compare — error metrics of an AO image against a reference, or of two depth buffers.
//
//   softao compare A.pfm B.pfm [--mask DEPTH.pfm] [--json]   A is the reference
//   softao compare --depth A.pfm B.pfm [--json]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "softao/image.hpp"
#include "softao/metrics.hpp"
#include "stats_json.hpp"

namespace softao::cli {
namespace {

constexpr const char* kCompareHelp =
    "usage: softao compare A.pfm B.pfm [--mask DEPTH.pfm] [--json]\n"
    "       softao compare --depth A.pfm B.pfm [--json]\n\n"
    "Compares the 1-channel PFM image B against the reference A (e.g. --ao-out of a screen-space\n"
    "mode against --ao raytrace) and prints MAE, RMSE, p99 and max of |B - A|, the bias\n"
    "mean(B - A), PSNR (peak 1) and SSIM (Gaussian 11x11, sigma 1.5).\n\n"
    "  --mask DEPTH.pfm  compare only pixels where DEPTH > 0 (a --depth-out image)\n"
    "  --depth           A and B are depth buffers: count coverage mismatches (depth > 0 in\n"
    "                    exactly one) and the relative depth error |A - B| / A where both cover\n"
    "  --json            print one JSON object instead of text\n";

struct CompareOptions {
  std::vector<std::string> files;  // A, B
  std::string mask;
  bool depth = false;
  bool json = false;
  bool help = false;
};

std::optional<std::string> parse(const Args& args, CompareOptions& options) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const FlagToken token = split_flag(arg);
    if (token.name == "--help" || token.name == "-h") {
      options.help = true;
    } else if (token.name == "--json" || token.name == "--depth") {
      if (token.value) return std::string(token.name) + ": takes no value";
      (token.name == "--json" ? options.json : options.depth) = true;
    } else if (token.name == "--mask") {
      if (token.value) {
        options.mask = std::string(*token.value);
      } else if (i + 1 < args.size()) {
        options.mask = args[++i];
      } else {
        return std::string("--mask: missing value (a depth .pfm)");
      }
      if (options.mask.empty()) return std::string("--mask: empty file name");
    } else if (arg.size() > 1 && arg[0] == '-') {
      return "compare: unknown option '" + std::string(token.name) +
             "' (see softao compare --help)";
    } else {
      options.files.push_back(arg);
    }
  }
  if (options.help) return std::nullopt;
  if (options.files.size() != 2) {
    return "compare: needs two images, the reference A and the test B, got " +
           std::to_string(options.files.size()) + " (see softao compare --help)";
  }
  if (options.depth && !options.mask.empty()) {
    return std::string("--mask: does not apply to --depth (coverage is compared instead)");
  }
  return std::nullopt;
}

std::string quoted(const std::string& path) {
  std::string text = "'";  // appended piecewise: GCC 12 misfires -Wrestrict on "'" + string
  text += path;
  text += "'";
  return text;
}

struct Image {
  std::vector<float> pixels;
  int width = 0;
  int height = 0;
  int channels = 0;
};

Status read_single_channel(const std::string& path, Image& image) {
  if (Status status = read_pfm(path, image.pixels, image.width, image.height, image.channels);
      !status) {
    return status;
  }
  if (image.channels != 1) {
    return Status::error(quoted(path) + ": has " + std::to_string(image.channels) +
                         " channels; compare reads 1-channel (Pf) images");
  }
  return {};
}

Status check_same_shape(const std::string& a_path, const Image& a, const std::string& b_path,
                        const Image& b) {
  if (a.channels != b.channels) {
    return Status::error("channel mismatch: " + quoted(a_path) + " has " +
                         std::to_string(a.channels) + ", " + quoted(b_path) + " has " +
                         std::to_string(b.channels));
  }
  if (a.width != b.width || a.height != b.height) {
    return Status::error("size mismatch: " + quoted(a_path) + " is " + std::to_string(a.width) +
                         "x" + std::to_string(a.height) + ", " + quoted(b_path) + " is " +
                         std::to_string(b.width) + "x" + std::to_string(b.height));
  }
  return {};
}

// Reads A and B (any channel count, so a mismatch is reported as such) and checks their shapes.
Status read_pair(const CompareOptions& options, Image& a, Image& b) {
  const std::string& a_path = options.files[0];
  const std::string& b_path = options.files[1];
  if (Status status = read_pfm(a_path, a.pixels, a.width, a.height, a.channels); !status) {
    return status;
  }
  if (Status status = read_pfm(b_path, b.pixels, b.width, b.height, b.channels); !status) {
    return status;
  }
  if (Status status = check_same_shape(a_path, a, b_path, b); !status) return status;
  if (a.channels != 1) {
    return Status::error(quoted(a_path) + " and " + quoted(b_path) + ": have " +
                         std::to_string(a.channels) +
                         " channels; compare reads 1-channel (Pf) images");
  }
  return {};
}

std::string number(double value) {
  if (!std::isfinite(value)) return "null";  // JSON has no infinity (identical images' PSNR)
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string text_number(double value) {
  if (std::isinf(value)) return "inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

void print_metrics(const CompareOptions& options, const Image& image, const ErrorMetrics& m) {
  if (options.json) {
    std::cout << "{\"reference\": " << json_string(options.files[0])
              << ", \"test\": " << json_string(options.files[1]) << ", \"mask\": "
              << (options.mask.empty() ? std::string("null") : json_string(options.mask))
              << ", \"width\": " << image.width << ", \"height\": " << image.height
              << ", \"count\": " << m.count << ", \"mae\": " << number(m.mae)
              << ", \"rmse\": " << number(m.rmse) << ", \"p99\": " << number(m.p99)
              << ", \"max_abs\": " << number(m.max_abs) << ", \"bias\": " << number(m.bias)
              << ", \"psnr\": " << number(m.psnr) << ", \"ssim\": " << number(m.ssim) << "}\n";
    return;
  }
  std::cout << "reference  " << options.files[0] << "\n"
            << "test       " << options.files[1] << "\n";
  if (!options.mask.empty()) std::cout << "mask       " << options.mask << " (depth > 0)\n";
  std::cout << "pixels     " << m.count << " of " << image.width << "x" << image.height << "\n"
            << "mae        " << text_number(m.mae) << "\n"
            << "rmse       " << text_number(m.rmse) << "\n"
            << "p99        " << text_number(m.p99) << "\n"
            << "max_abs    " << text_number(m.max_abs) << "\n"
            << "bias       " << text_number(m.bias) << "  (mean of B - A)\n"
            << "psnr       " << text_number(m.psnr) << " dB\n"
            << "ssim       " << text_number(m.ssim) << "\n";
}

void print_depth_metrics(const CompareOptions& options, const Image& image, const DepthMetrics& m) {
  if (options.json) {
    std::cout << "{\"reference\": " << json_string(options.files[0])
              << ", \"test\": " << json_string(options.files[1]) << ", \"width\": " << image.width
              << ", \"height\": " << image.height
              << ", \"coverage_mismatches\": " << m.coverage_mismatches
              << ", \"covered_in_both\": " << m.covered_in_both
              << ", \"mean_relative_error\": " << number(m.mean_relative_error)
              << ", \"max_relative_error\": " << number(m.max_relative_error) << "}\n";
    return;
  }
  std::cout << "reference            " << options.files[0] << "\n"
            << "test                 " << options.files[1] << "\n"
            << "pixels               " << image.width << "x" << image.height << "\n"
            << "coverage_mismatches  " << m.coverage_mismatches << "\n"
            << "covered_in_both      " << m.covered_in_both << "\n"
            << "mean_relative_error  " << text_number(m.mean_relative_error) << "\n"
            << "max_relative_error   " << text_number(m.max_relative_error) << "\n";
}

}  // namespace

int run_compare(const Args& args) {
  CompareOptions options;
  if (std::optional<std::string> error = parse(args, options)) {
    return report_error(kExitUsage, *error);
  }
  if (options.help) {
    std::cout << kCompareHelp;
    return kExitOk;
  }
  Image a, b;
  if (Status status = read_pair(options, a, b); !status) {
    return report_error(kExitUsage, status.message());
  }
  if (options.depth) {
    DepthMetrics metrics;
    if (Status status = compute_depth_metrics(a.pixels, b.pixels, a.width, a.height, metrics);
        !status) {
      return report_error(kExitUsage, status.message());
    }
    print_depth_metrics(options, a, metrics);
    return kExitOk;
  }
  Image mask;
  if (!options.mask.empty()) {
    if (Status status = read_single_channel(options.mask, mask); !status) {
      return report_error(kExitUsage, "--mask: " + status.message());
    }
    if (mask.width != a.width || mask.height != a.height) {
      return report_error(kExitUsage, "--mask: size mismatch: " + quoted(options.mask) + " is " +
                                          std::to_string(mask.width) + "x" +
                                          std::to_string(mask.height) + ", the images are " +
                                          std::to_string(a.width) + "x" + std::to_string(a.height));
    }
  }
  ErrorMetrics metrics;
  if (Status status =
          compute_error_metrics(a.pixels, b.pixels, a.width, a.height, mask.pixels, metrics);
      !status) {
    return report_error(kExitUsage, status.message());
  }
  print_metrics(options, a, metrics);
  return kExitOk;
}

}  // namespace softao::cli
