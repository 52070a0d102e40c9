// softao CLI — writing the files a render run asked for.
//
// Every file goes through a temporary name renamed into place (softao's image writers do this),
// and if one output fails the ones already written by this run are removed again, so a failed
// run leaves nothing behind.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "options.hpp"
#include "softao/frame.hpp"
#include "softao/status.hpp"

namespace softao::cli {

// --depth-out .png: 255 at the nearest visible depth falling linearly to 26 at the farthest,
// background 0 (black).
std::vector<std::uint8_t> depth_to_gray8(std::span<const float> depth);
// --ao-out .png: round(255 × clamp(k_A, 0, 1)).
std::vector<std::uint8_t> ao_to_gray8(std::span<const float> ao);
// --normal-out .png: round(255 × (n·0.5 + 0.5)) per channel, background (0, 0, 0).
std::vector<std::uint8_t> normals_to_rgb8(const GBuffer& gbuffer);
// --normal-out .pfm: interleaved x, y, z.
std::vector<float> normals_interleaved(const GBuffer& gbuffer);

// Writes `text` to `path` through a temporary file ("-" writes to standard output).
Status write_text_file(const std::string& path, const std::string& text);

// Writes the image outputs of `options` from `result`, then `stats_json` to options.stats_json
// when set. On failure, removes whatever this call had written; the message names the flag.
Status write_outputs(const RenderOptions& options, const FrameResult& result,
                     const std::string& stats_json);

}  // namespace softao::cli
