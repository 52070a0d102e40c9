// softao CLI — the output files of `softao render`.
#include "outputs.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <system_error>

#include <unistd.h>

#include "softao/image.hpp"

namespace softao::cli {
namespace {

std::uint8_t to_byte(float unit) {
  const float clamped = std::clamp(unit, 0.0f, 1.0f);
  return static_cast<std::uint8_t>(std::lround(clamped * 255.0f));
}

bool ends_with_png(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".png";
}

Status with_flag(std::string_view flag, const Status& status) {
  if (status) return status;
  return Status::error(std::string(flag) + ": " + status.message());
}

// One requested file: its flag, path and how to write it.
struct PendingOutput {
  std::string_view flag;
  std::string path;
  std::function<Status(const std::string&)> write;
};

std::vector<PendingOutput> image_outputs(const RenderOptions& options, const FrameResult& result) {
  const GBuffer& g = result.gbuffer;
  const int w = g.width;
  const int h = g.height;
  std::vector<PendingOutput> outputs;
  if (!options.out.empty()) {
    outputs.push_back({"-o", options.out, [&result, w, h](const std::string& path) {
                         if (result.rgb.size() != static_cast<std::size_t>(w) * h * 3) {
                           return Status::error("no shaded image was produced");
                         }
                         return ends_with_png(path) ? write_png(path, result.rgb.data(), w, h, 3)
                                                    : write_ppm(path, result.rgb.data(), w, h);
                       }});
  }
  if (!options.ao_out.empty()) {
    outputs.push_back({"--ao-out", options.ao_out, [&result, w, h](const std::string& path) {
                         if (result.ao.size() != static_cast<std::size_t>(w) * h) {
                           return Status::error("no AO term was produced");
                         }
                         if (!ends_with_png(path)) {
                           return write_pfm(path, result.ao.data(), w, h, 1);
                         }
                         const auto gray = ao_to_gray8(result.ao);
                         return write_png(path, gray.data(), w, h, 1);
                       }});
  }
  if (!options.depth_out.empty()) {
    outputs.push_back({"--depth-out", options.depth_out, [&g, w, h](const std::string& path) {
                         if (g.depth.size() != g.pixel_count()) {
                           return Status::error("no depth buffer was produced");
                         }
                         if (!ends_with_png(path)) return write_pfm(path, g.depth.data(), w, h, 1);
                         const auto gray = depth_to_gray8(g.depth);
                         return write_png(path, gray.data(), w, h, 1);
                       }});
  }
  if (!options.normal_out.empty()) {
    outputs.push_back({"--normal-out", options.normal_out, [&g, w, h](const std::string& path) {
                         if (!g.has_normals()) return Status::error("no normals were produced");
                         if (ends_with_png(path)) {
                           const auto rgb = normals_to_rgb8(g);
                           return write_png(path, rgb.data(), w, h, 3);
                         }
                         const auto xyz = normals_interleaved(g);
                         return write_pfm(path, xyz.data(), w, h, 3);
                       }});
  }
  return outputs;
}

std::string temporary_sibling(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp" + std::to_string(static_cast<long>(::getpid())) + "-" +
         std::to_string(counter.fetch_add(1));
}

}  // namespace

std::vector<std::uint8_t> depth_to_gray8(std::span<const float> depth) {
  float nearest = std::numeric_limits<float>::infinity();
  float farthest = 0.0f;
  for (const float d : depth) {
    if (d > 0.0f && std::isfinite(d)) {
      nearest = std::min(nearest, d);
      farthest = std::max(farthest, d);
    }
  }
  const float span = farthest - nearest;
  std::vector<std::uint8_t> gray(depth.size(), 0);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const float d = depth[i];
    if (!(d > 0.0f) || !std::isfinite(d)) continue;  // background stays black
    const float t = span > 0.0f ? (d - nearest) / span : 0.0f;
    gray[i] = to_byte(1.0f - 0.9f * t);
  }
  return gray;
}

std::vector<std::uint8_t> ao_to_gray8(std::span<const float> ao) {
  std::vector<std::uint8_t> gray(ao.size());
  std::transform(ao.begin(), ao.end(), gray.begin(),
                 [](float a) { return to_byte(std::isfinite(a) ? a : 0.0f); });
  return gray;
}

std::vector<std::uint8_t> normals_to_rgb8(const GBuffer& g) {
  const std::vector<float> xyz = normals_interleaved(g);
  std::vector<std::uint8_t> rgb(g.pixel_count() * 3, 0);
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    const bool background = g.depth[i] <= 0.0f;
    if (background) continue;
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = to_byte(xyz[3 * i + c] * 0.5f + 0.5f);
  }
  return rgb;
}

std::vector<float> normals_interleaved(const GBuffer& g) {
  std::vector<float> xyz(g.pixel_count() * 3);
  decode_normals(g.normal.data(), g.pixel_count(), xyz.data());
  return xyz;
}

Status write_text_file(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text << std::flush;
    return std::cout ? Status() : Status::error("cannot write to standard output");
  }
  const std::string temp = temporary_sibling(path);
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) {
    return Status::error("cannot write '" + path + "': " + std::strerror(errno));
  }
  bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int saved_errno = errno;
  ok = (std::fclose(file) == 0) && ok;
  std::error_code error;
  if (ok) std::filesystem::rename(temp, path, error);
  if (!ok || error) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    const std::string reason =
        error ? error.message() : std::string(std::strerror(saved_errno != 0 ? saved_errno : EIO));
    return Status::error("cannot write '" + path + "': " + reason);
  }
  return {};
}

Status write_outputs(const RenderOptions& options, const FrameResult& result,
                     const std::string& stats_json) {
  std::vector<PendingOutput> outputs = image_outputs(options, result);
  if (!options.stats_json.empty()) {
    outputs.push_back({"--stats-json", options.stats_json, [&stats_json](const std::string& path) {
                         return write_text_file(path, stats_json);
                       }});
  }
  std::vector<std::string> written;
  for (const PendingOutput& output : outputs) {
    const Status status = with_flag(output.flag, output.write(output.path));
    if (!status) {
      for (const std::string& path : written) {
        std::error_code ignored;
        std::filesystem::remove(path, ignored);
      }
      return status;
    }
    if (output.path != "-") written.push_back(output.path);
  }
  return {};
}

}  // namespace softao::cli
