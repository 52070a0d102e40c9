// softao view — text drawn into an RGB8 buffer with the built-in font (the on-screen overlay).
// Pure pixel code, no SDL: the viewer draws into a copy of the displayed frame just before
// upload, so screenshots never contain it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace softao::view {

// An RGB8 image, 3 bytes per pixel, rows top first, tightly packed.
struct RgbImage {
  std::vector<std::uint8_t> pixels;
  int width = 0;
  int height = 0;
};

struct TextStyle {
  int scale = 1;  // each font pixel becomes scale × scale
  std::uint8_t color[3] = {255, 255, 255};
  float backdrop = 0.35f;  // the box behind the text keeps this much
};

// Text cell size in pixels (a 1-pixel gap right of and below each glyph, times the scale).
int text_cell_width(int scale);
int text_cell_height(int scale);
// Width in pixels of the longest line of `lines`.
int text_block_width(const std::vector<std::string>& lines, int scale);

// Darkens a box behind `lines` at (x, y) (with a margin), then draws the lines over it.
// Everything is clipped to the image; nothing outside the box is touched.
void draw_text_block(RgbImage& image, int x, int y, const std::vector<std::string>& lines,
                     const TextStyle& style);

// A scale that keeps the overlay readable: 2 for windows at least 1000 pixels wide, else 1.
int overlay_scale(int image_width);

}  // namespace softao::view
