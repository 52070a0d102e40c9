// softao CLI — writes the stats JSON by hand (no JSON dependency for a flat object).
#include "stats_json.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

namespace softao::cli {
namespace {

// Timings with 4 decimals (0.1 µs) are plenty; parameters use the shortest exact form.
std::string json_ms(double value) {
  if (!std::isfinite(value)) return "null";
  std::array<char, 64> buffer{};
  const int length = std::snprintf(buffer.data(), buffer.size(), "%.4f", value);
  return std::string(buffer.data(), static_cast<std::size_t>(length));
}

// Shortest text that reads back to the same float (0.5236, not 0.5235999822616577).
std::string json_exact(float value) {
  if (!std::isfinite(value)) return "null";
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

// A flat, ordered object writer: `"key": value` pairs separated by commas.
class ObjectWriter {
 public:
  explicit ObjectWriter(int indent) : indent_(indent) {}
  ObjectWriter& raw(std::string_view key, const std::string& value) {
    text_ << (first_ ? "" : ",") << "\n"
          << std::string(static_cast<std::size_t>(indent_), ' ') << json_string(key) << ": "
          << value;
    first_ = false;
    return *this;
  }
  ObjectWriter& integer(std::string_view key, std::uint64_t value) {
    return raw(key, std::to_string(value));
  }
  ObjectWriter& ms(std::string_view key, double value) { return raw(key, json_ms(value)); }
  ObjectWriter& number(std::string_view key, float value) { return raw(key, json_exact(value)); }
  ObjectWriter& string(std::string_view key, std::string_view value) {
    return raw(key, json_string(value));
  }
  std::string finish() const {
    std::string text = "{";
    text += text_.str();
    text += '\n';
    text.append(static_cast<std::size_t>(indent_ - 2), ' ');
    text += '}';
    return text;
  }

 private:
  std::ostringstream text_;
  int indent_;
  bool first_ = true;
};

double median_of(const std::vector<FrameTimings>& frames,
                 const std::function<double(const FrameTimings&)>& pick) {
  std::vector<double> values;
  values.reserve(frames.size());
  for (const FrameTimings& frame : frames) values.push_back(pick(frame));
  return median(std::move(values));
}

std::string params_json(const RunStats& stats, const RenderOptions& options) {
  ObjectWriter params(4);
  params.number("radius", stats.radius);
  switch (stats.ao) {
    case AoMode::kHbao:
      params.integer("directions", static_cast<std::uint64_t>(options.directions))
          .integer("steps", static_cast<std::uint64_t>(options.steps))
          .number("angle_bias", options.angle_bias)
          .number("attenuation", options.attenuation)
          .number("contrast", options.contrast);
      break;
    case AoMode::kSsao:
      params.integer("samples", static_cast<std::uint64_t>(stats.samples))
          .number("bias", options.ssao_bias)
          .number("contrast", options.contrast);
      break;
    case AoMode::kUnsharp:
      params.number("strength", options.unsharp_strength);
      break;
    case AoMode::kRaytrace:
      params.integer("samples", static_cast<std::uint64_t>(stats.samples));
      break;
    case AoMode::kNone:
    case AoMode::kBaked:
      break;
  }
  // Effective: ray-traced and baked AO always run at full resolution.
  const bool reduces =
      stats.ao == AoMode::kHbao || stats.ao == AoMode::kSsao || stats.ao == AoMode::kUnsharp;
  params.string("ao_resolution", to_string(reduces ? options.ao_resolution : AoResolution::kFull));
  params.string("blur", to_string(stats.blur))
      .integer("blur_radius", static_cast<std::uint64_t>(options.blur_radius))
      .number("blur_sharpness", options.blur_sharpness);
  return params.finish();
}

}  // namespace

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  if (values.size() % 2 == 1) return values[middle];
  return 0.5 * (values[middle - 1] + values[middle]);
}

std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (byte < 0x20 || byte == 0x7F) {
          std::array<char, 8> escape{};
          std::snprintf(escape.data(), escape.size(), "\\u%04x", static_cast<unsigned>(byte));
          out += escape.data();
        } else {
          out += c;  // UTF-8 bytes pass through unchanged
        }
    }
  }
  return out + "\"";
}

std::string stats_to_json(const RunStats& stats, const RenderOptions& options) {
  const auto& frames = stats.frames;
  std::vector<double> totals;
  for (const FrameTimings& frame : frames) totals.push_back(frame.frame_ms);
  const double frame_min = totals.empty() ? 0.0 : *std::min_element(totals.begin(), totals.end());
  std::string frame_list = "[";
  for (std::size_t i = 0; i < totals.size(); ++i) {
    frame_list += (i == 0 ? "" : ", ") + json_ms(totals[i]);
  }
  frame_list += "]";

  ObjectWriter stages(4);
  stages.ms("transform_ms", median_of(frames, [](const auto& f) { return f.raster.transform_ms; }))
      .ms("bin_ms", median_of(frames, [](const auto& f) { return f.raster.bin_ms; }))
      .ms("tiles_ms", median_of(frames, [](const auto& f) { return f.raster.raster_ms; }))
      .ms("resolve_ms", median_of(frames, [](const auto& f) { return f.raster.resolve_ms; }));

  ObjectWriter root(2);
  root.integer("width", static_cast<std::uint64_t>(stats.width))
      .integer("height", static_cast<std::uint64_t>(stats.height))
      .integer("threads", static_cast<std::uint64_t>(stats.threads))
      .string("simd", to_string(stats.simd))
      .integer("triangles_in", stats.counts.triangles_in)
      .integer("triangles_rasterized", stats.counts.triangles_rasterized)
      .integer("triangles_dropped", stats.counts.triangles_dropped)
      .ms("raster_ms", median_of(frames, [](const auto& f) { return f.raster_ms; }))
      .ms("ao_ms", median_of(frames, [](const auto& f) { return f.ao_ms; }))
      .ms("blur_ms", median_of(frames, [](const auto& f) { return f.blur_ms; }))
      .ms("shade_ms", median_of(frames, [](const auto& f) { return f.shade_ms; }))
      .ms("frame_ms", median(totals))
      .ms("frame_min_ms", frame_min)
      .ms("prepare_ms", stats.prepare_ms)
      .raw("frames", frame_list)
      .string("camera", stats.camera_flags)
      // Extras beyond the contract.
      .integer("triangles_culled", stats.counts.triangles_culled)
      .integer("tile_pieces", stats.counts.tile_pieces)
      .integer("tile_pieces_hidden", stats.counts.tile_pieces_hidden)
      .integer("tiles_nearest_first", stats.counts.tiles_nearest_first)
      .raw("raster_stages", stages.finish())
      .ms("ao_upsample_ms", median_of(frames, [](const auto& f) { return f.ao_upsample_ms; }))
      .ms("load_ms", stats.load_ms)
      .string("mode", to_string(stats.ao))
      .raw("params", params_json(stats, options))
      .string("simd_requested", to_string(options.simd))
      .integer("repeat", static_cast<std::uint64_t>(frames.size()))
      .string("scene", stats.scene)
      .string("version", SOFTAO_VERSION);
  return root.finish() + "\n";
}

}  // namespace softao::cli
