// softao sweep — a small RGB canvas for the PNG plot: anti-aliased lines and markers, filled
// rectangles and text in a built-in bitmap font (stb_easy_font, compiled in).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace softao::cli {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background);

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

  // Coordinates are in pixels, (0, 0) the top-left corner of the top-left pixel.
  void line(double x0, double y0, double x1, double y1, double thickness, Rgb colour);
  void fill_rect(double x0, double y0, double x1, double y1, Rgb colour);
  void disc(double cx, double cy, double radius, Rgb colour);
  void ring(double cx, double cy, double radius, double thickness, Rgb colour);
  // A convex polygon (any winding), 4x4 supersampled.
  void polygon(const std::vector<double>& xy, Rgb colour);
  // Text with its top-left corner at (x, y), `scale` pixels per font unit; vertical text runs
  // bottom to top with (x, y) its bottom-left corner.
  void text(double x, double y, const std::string& text, int scale, Rgb colour,
            bool vertical = false);
  static double text_width(const std::string& text, int scale);
  static double text_height(int scale);

 private:
  void blend(int x, int y, double coverage, Rgb colour);

  int width_;
  int height_;
  std::vector<std::uint8_t> rgb_;
};

}  // namespace softao::cli
