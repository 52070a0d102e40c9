// softao CLI — the --stats-json document (CONTRACT.md "Stats JSON" plus extras).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "options.hpp"
#include "softao/frame.hpp"

namespace softao::cli {

// Everything one `render` run reports.
struct RunStats {
  std::string scene;  // path or builtin:NAME
  int width = 0;
  int height = 0;
  int threads = 0;
  SimdPath simd = SimdPath::kScalar;  // the path that ran
  RasterStats counts;                 // triangle counts (the same for every frame)
  double prepare_ms = 0.0;            // one-off scene preparation (ray-tracing BVH)
  double load_ms = 0.0;               // scene loading (extra; not part of frame_ms)
  std::vector<FrameTimings> frames;   // the timed frames (warm-up excluded)
  std::string camera_flags;           // Camera::to_flags()
  // Effective parameters.
  AoMode ao = AoMode::kHbao;
  float radius = 0.0f;
  int samples = 0;
  BlurMode blur = BlurMode::kNone;
};

// Median (mean of the middle two for an even count); 0 for an empty list.
double median(std::vector<double> values);

// The JSON object, keys in a fixed order, ending in a newline.
std::string stats_to_json(const RunStats& stats, const RenderOptions& options);

// JSON string literal with quotes and escapes (control characters as \u00XX).
std::string json_string(std::string_view text);

}  // namespace softao::cli
