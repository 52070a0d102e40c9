// softao sweep — the PNG plot's canvas. Simple, not fast: a plot has a few hundred primitives.
#include "sweep_canvas.hpp"

#include <algorithm>
#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

namespace softao::cli {
namespace {

int floor_int(double v) {
  return static_cast<int>(std::floor(v));
}
int ceil_int(double v) {
  return static_cast<int>(std::ceil(v));
}

double segment_distance(double px, double py, double x0, double y0, double x1, double y1) {
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0.0 ? ((px - x0) * dx + (py - y0) * dy) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
}

// One font quad: stb_easy_font emits 4 vertices of 16 bytes (x, y, z floats + RGBA).
struct FontQuad {
  double x0, y0, x1, y1;
};

std::vector<FontQuad> font_quads(const std::string& text) {
  std::string copy = text;
  std::vector<char> buffer(copy.size() * 300 + 64);
  const int quads = stb_easy_font_print(0.0f, 0.0f, copy.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  std::vector<FontQuad> out;
  out.reserve(static_cast<std::size_t>(quads));
  for (int q = 0; q < quads; ++q) {
    const float* v =
        reinterpret_cast<const float*>(buffer.data() + static_cast<std::size_t>(q) * 64);
    // Vertices 0 and 2 are opposite corners (16 bytes = 4 floats apart).
    out.push_back(
        {static_cast<double>(std::min(v[0], v[8])), static_cast<double>(std::min(v[1], v[9])),
         static_cast<double>(std::max(v[0], v[8])), static_cast<double>(std::max(v[1], v[9]))});
  }
  return out;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background)
    : width_(width), height_(height), rgb_(static_cast<std::size_t>(width) * height * 3) {
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

void Canvas::blend(int x, int y, double coverage, Rgb colour) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || !(coverage > 0.0)) return;
  coverage = std::min(coverage, 1.0);
  std::uint8_t* p = &rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3];
  const std::uint8_t c[3] = {colour.r, colour.g, colour.b};
  for (int k = 0; k < 3; ++k) {
    p[k] = static_cast<std::uint8_t>(std::lround(p[k] + (c[k] - p[k]) * coverage));
  }
}

void Canvas::line(double x0, double y0, double x1, double y1, double thickness, Rgb colour) {
  const double half = thickness * 0.5;
  const int xa = floor_int(std::min(x0, x1) - half - 1), xb = ceil_int(std::max(x0, x1) + half + 1);
  const int ya = floor_int(std::min(y0, y1) - half - 1), yb = ceil_int(std::max(y0, y1) + half + 1);
  for (int y = std::max(ya, 0); y <= std::min(yb, height_ - 1); ++y) {
    for (int x = std::max(xa, 0); x <= std::min(xb, width_ - 1); ++x) {
      const double d = segment_distance(x + 0.5, y + 0.5, x0, y0, x1, y1);
      blend(x, y, std::clamp(half + 0.5 - d, 0.0, 1.0), colour);
    }
  }
}

void Canvas::fill_rect(double x0, double y0, double x1, double y1, Rgb colour) {
  for (int y = std::max(floor_int(y0), 0); y < std::min(ceil_int(y1), height_); ++y) {
    const double cover_y = std::min(y + 1.0, y1) - std::max(static_cast<double>(y), y0);
    for (int x = std::max(floor_int(x0), 0); x < std::min(ceil_int(x1), width_); ++x) {
      const double cover_x = std::min(x + 1.0, x1) - std::max(static_cast<double>(x), x0);
      blend(x, y, cover_x * cover_y, colour);
    }
  }
}

void Canvas::disc(double cx, double cy, double radius, Rgb colour) {
  for (int y = floor_int(cy - radius - 1); y <= ceil_int(cy + radius + 1); ++y) {
    for (int x = floor_int(cx - radius - 1); x <= ceil_int(cx + radius + 1); ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      blend(x, y, std::clamp(radius + 0.5 - d, 0.0, 1.0), colour);
    }
  }
}

void Canvas::ring(double cx, double cy, double radius, double thickness, Rgb colour) {
  const double outer = radius + thickness;
  for (int y = floor_int(cy - outer - 1); y <= ceil_int(cy + outer + 1); ++y) {
    for (int x = floor_int(cx - outer - 1); x <= ceil_int(cx + outer + 1); ++x) {
      const double d =
          std::abs(std::hypot(x + 0.5 - cx, y + 0.5 - cy) - (radius + 0.5 * thickness));
      blend(x, y, std::clamp(0.5 * thickness + 0.5 - d, 0.0, 1.0), colour);
    }
  }
}

void Canvas::polygon(const std::vector<double>& xy, Rgb colour) {
  const std::size_t n = xy.size() / 2;
  if (n < 3) return;
  double xmin = xy[0], xmax = xy[0], ymin = xy[1], ymax = xy[1];
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, xy[2 * i]);
    xmax = std::max(xmax, xy[2 * i]);
    ymin = std::min(ymin, xy[2 * i + 1]);
    ymax = std::max(ymax, xy[2 * i + 1]);
    const std::size_t j = (i + 1) % n;
    area += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
  }
  const double orientation = area >= 0.0 ? 1.0 : -1.0;
  auto inside = [&](double px, double py) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const double edge = (xy[2 * j] - xy[2 * i]) * (py - xy[2 * i + 1]) -
                          (xy[2 * j + 1] - xy[2 * i + 1]) * (px - xy[2 * i]);
      if (edge * orientation < 0.0) return false;
    }
    return true;
  };
  for (int y = floor_int(ymin); y <= ceil_int(ymax); ++y) {
    for (int x = floor_int(xmin); x <= ceil_int(xmax); ++x) {
      int hits = 0;
      for (int sy = 0; sy < 4; ++sy) {
        for (int sx = 0; sx < 4; ++sx) hits += inside(x + (sx + 0.5) / 4.0, y + (sy + 0.5) / 4.0);
      }
      blend(x, y, hits / 16.0, colour);
    }
  }
}

void Canvas::text(double x, double y, const std::string& text, int scale, Rgb colour,
                  bool vertical) {
  const double s = static_cast<double>(scale);
  for (const FontQuad& q : font_quads(text)) {
    if (!vertical) {
      fill_rect(x + q.x0 * s, y + q.y0 * s, x + q.x1 * s, y + q.y1 * s, colour);
    } else {  // rotated 90 degrees counter-clockwise about (x, y): font x runs up, font y right
      fill_rect(x + q.y0 * s, y - q.x1 * s, x + q.y1 * s, y - q.x0 * s, colour);
    }
  }
}

double Canvas::text_width(const std::string& text, int scale) {
  std::string copy = text;
  return stb_easy_font_width(copy.data()) * static_cast<double>(scale);
}

double Canvas::text_height(int scale) {
  return 10.0 * scale;
}

}  // namespace softao::cli
