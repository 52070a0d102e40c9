// softao view — drawing overlay text into RGB8 pixels.
#include "view_overlay.hpp"

#include <algorithm>
#include <cmath>

#include "view_font.hpp"

namespace softao::view {
namespace {

constexpr int kMargin = 3;  // backdrop margin around the text, before scaling

std::uint8_t* pixel_at(RgbImage& image, int x, int y) {
  const std::size_t index = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                             static_cast<std::size_t>(x)) *
                            3;
  return image.pixels.data() + index;
}

void darken_box(RgbImage& image, int x0, int y0, int x1, int y1, float keep) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = pixel_at(image, x, y);
      for (int c = 0; c < 3; ++c) {
        p[c] = static_cast<std::uint8_t>(std::lround(static_cast<float>(p[c]) * keep));
      }
    }
  }
}

void fill_square(RgbImage& image, int x0, int y0, int size, const std::uint8_t color[3]) {
  for (int y = std::max(y0, 0); y < std::min(y0 + size, image.height); ++y) {
    for (int x = std::max(x0, 0); x < std::min(x0 + size, image.width); ++x) {
      std::uint8_t* p = pixel_at(image, x, y);
      p[0] = color[0];
      p[1] = color[1];
      p[2] = color[2];
    }
  }
}

void draw_char(RgbImage& image, int x, int y, char c, const TextStyle& style) {
  const Glyph& glyph = glyph_for(c);
  for (int column = 0; column < kGlyphWidth; ++column) {
    for (int row = 0; row < kGlyphHeight; ++row) {
      if (!glyph_pixel(glyph, column, row)) continue;
      fill_square(image, x + column * style.scale, y + row * style.scale, style.scale, style.color);
    }
  }
}

}  // namespace

int text_cell_width(int scale) {
  return (kGlyphWidth + 1) * scale;
}
int text_cell_height(int scale) {
  return (kGlyphHeight + 2) * scale;
}

int text_block_width(const std::vector<std::string>& lines, int scale) {
  std::size_t longest = 0;
  for (const std::string& line : lines) longest = std::max(longest, line.size());
  return static_cast<int>(longest) * text_cell_width(scale);
}

void draw_text_block(RgbImage& image, int x, int y, const std::vector<std::string>& lines,
                     const TextStyle& style) {
  if (lines.empty() || image.width <= 0 || image.height <= 0) return;
  const int scale = std::max(style.scale, 1);
  TextStyle scaled = style;
  scaled.scale = scale;
  const int margin = kMargin * scale;
  const int width = text_block_width(lines, scale);
  const int height = static_cast<int>(lines.size()) * text_cell_height(scale);
  darken_box(image, x - margin, y - margin, x + width + margin - scale,
             y + height + margin - 2 * scale, style.backdrop);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_y = y + static_cast<int>(i) * text_cell_height(scale);
    if (line_y >= image.height) break;
    for (std::size_t j = 0; j < lines[i].size(); ++j) {
      const int char_x = x + static_cast<int>(j) * text_cell_width(scale);
      if (char_x >= image.width) break;
      draw_char(image, char_x, line_y, lines[i][j], scaled);
    }
  }
}

int overlay_scale(int image_width) {
  return image_width >= 1000 ? 2 : 1;
}

}  // namespace softao::view
