// softao sweep — table, Pareto front and the error-against-time plot.
//
// One layout function draws the plot through a small Painter interface; an SVG painter writes
// elements, a Canvas painter rasterizes the same primitives for the PNG.
#include "sweep_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "sweep_canvas.hpp"

namespace softao::cli {

std::string SweepRow::label() const {
  std::string text = mode;
  if (!params.empty() && params != "-") text += " " + params;
  if (!resolution.empty() && resolution != "full") text += " " + resolution;
  return text + " " + blur;
}

void mark_pareto_front(std::vector<SweepRow>& rows) {
  for (SweepRow& row : rows) {
    row.pareto = true;
    for (const SweepRow& other : rows) {
      const bool as_good = other.ao_ms <= row.ao_ms && other.error.mae <= row.error.mae;
      const bool better = other.ao_ms < row.ao_ms || other.error.mae < row.error.mae;
      if (as_good && better) {
        row.pareto = false;
        break;
      }
    }
  }
}

std::optional<std::size_t> best_within_budget(const std::vector<SweepRow>& rows, double budget_ms) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!(rows[i].ao_ms <= budget_ms)) continue;
    if (!best || rows[i].error.mae < rows[*best].error.mae ||
        (rows[i].error.mae == rows[*best].error.mae && rows[i].ao_ms < rows[*best].ao_ms)) {
      best = i;
    }
  }
  return best;
}

namespace {

// printf-style with a fixed number of decimals ("%.4f") or significant digits ("%.6g").
std::string format(const char* pattern, double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const bool significant = std::string_view(pattern) == "%.6g";
  if (significant) {
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
  } else if (std::string_view(pattern) == "%.2f") {
    std::snprintf(buffer, sizeof buffer, "%.2f", value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.4f", value);
  }
  return buffer;
}

}  // namespace

std::string sweep_csv(const std::vector<SweepRow>& rows) {
  std::ostringstream csv;
  csv << "mode,params,blur,ao_ms,ao_pass_ms,blur_ms,frame_ms,frames,mae,rmse,p99,max_abs,bias,"
         "psnr,ssim,pareto,resolution\n";
  for (const SweepRow& row : rows) {
    const ErrorMetrics& e = row.error;
    csv << row.mode << ',' << row.params << ',' << row.blur << ',' << format("%.4f", row.ao_ms)
        << ',' << format("%.4f", row.ao_pass_ms) << ',' << format("%.4f", row.blur_ms) << ','
        << format("%.4f", row.frame_ms) << ',' << row.frames << ',' << format("%.6g", e.mae) << ','
        << format("%.6g", e.rmse) << ',' << format("%.6g", e.p99) << ','
        << format("%.6g", e.max_abs) << ',' << format("%.6g", e.bias) << ','
        << format("%.6g", e.psnr) << ',' << format("%.6g", e.ssim) << ',' << (row.pareto ? 1 : 0)
        << ',' << row.resolution << '\n';
  }
  return csv.str();
}

namespace {

// ---- drawing primitives ----------------------------------------------------------------------

enum class Marker { kCircle, kSquare, kTriangle };
enum class Anchor { kStart, kMiddle, kEnd };

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kMinorGrid{242, 242, 242};
constexpr Rgb kAxisText{60, 60, 60};
constexpr Rgb kLegendGray{110, 110, 110};

class Painter {
 public:
  virtual ~Painter() = default;
  virtual void line(double x0, double y0, double x1, double y1, Rgb colour, double width,
                    bool dashed) = 0;
  virtual void marker(Marker shape, double x, double y, double size, Rgb colour) = 0;
  virtual void ring(double x, double y, double radius, Rgb colour) = 0;
  // (x, y): the text's vertical centre at its start, middle or end.
  virtual void text(double x, double y, const std::string& text, double size, Anchor anchor,
                    Rgb colour, bool vertical = false) = 0;
};

std::string hex(Rgb c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

std::string escape_xml(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') {
      out += "&amp;";
    } else if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '"') {
      out += "&quot;";
    } else {
      out += c;
    }
  }
  return out;
}

std::string num(double v) {
  return format("%.2f", v);
}

class SvgPainter final : public Painter {
 public:
  void line(double x0, double y0, double x1, double y1, Rgb colour, double width,
            bool dashed) override {
    out_ << "<line x1=\"" << num(x0) << "\" y1=\"" << num(y0) << "\" x2=\"" << num(x1) << "\" y2=\""
         << num(y1) << "\" stroke=\"" << hex(colour) << "\" stroke-width=\"" << num(width) << "\""
         << (dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
  }
  void marker(Marker shape, double x, double y, double size, Rgb colour) override {
    const std::string fill = "fill=\"" + hex(colour) + "\" stroke=\"#ffffff\" stroke-width=\"0.8\"";
    switch (shape) {
      case Marker::kCircle:
        out_ << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(size) << "\" "
             << fill << "/>\n";
        break;
      case Marker::kSquare:
        out_ << "<rect x=\"" << num(x - size) << "\" y=\"" << num(y - size) << "\" width=\""
             << num(2 * size) << "\" height=\"" << num(2 * size) << "\" " << fill << "/>\n";
        break;
      case Marker::kTriangle:
        out_ << "<polygon points=\"" << num(x) << "," << num(y - 1.2 * size) << " "
             << num(x + 1.1 * size) << "," << num(y + 0.8 * size) << " " << num(x - 1.1 * size)
             << "," << num(y + 0.8 * size) << "\" " << fill << "/>\n";
        break;
    }
  }
  void ring(double x, double y, double radius, Rgb colour) override {
    out_ << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(radius)
         << "\" fill=\"none\" stroke=\"" << hex(colour) << "\" stroke-width=\"1.5\"/>\n";
  }
  void text(double x, double y, const std::string& text, double size, Anchor anchor, Rgb colour,
            bool vertical) override {
    const char* anchors[] = {"start", "middle", "end"};
    out_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-size=\"" << num(size)
         << "\" text-anchor=\"" << anchors[static_cast<int>(anchor)]
         << "\" dominant-baseline=\"middle\" fill=\"" << hex(colour) << "\"";
    if (vertical) out_ << " transform=\"rotate(-90 " << num(x) << " " << num(y) << ")\"";
    out_ << ">" << escape_xml(text) << "</text>\n";
  }
  std::string finish() const {
    std::ostringstream svg;
    svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kPlotWidth << "\" height=\""
        << kPlotHeight << "\" viewBox=\"0 0 " << kPlotWidth << " " << kPlotHeight
        << "\" font-family=\"Helvetica, Arial, sans-serif\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
        << out_.str() << "</svg>\n";
    return svg.str();
  }

 private:
  std::ostringstream out_;
};

class CanvasPainter final : public Painter {
 public:
  explicit CanvasPainter(Canvas& canvas) : canvas_(canvas) {}
  void line(double x0, double y0, double x1, double y1, Rgb colour, double width,
            bool dashed) override {
    if (!dashed) {
      canvas_.line(x0, y0, x1, y1, width, colour);
      return;
    }
    const double length = std::hypot(x1 - x0, y1 - y0);
    for (double start = 0.0; start < length; start += 10.0) {  // 6 on, 4 off
      const double end = std::min(start + 6.0, length);
      const double a = start / length, b = end / length;
      canvas_.line(x0 + (x1 - x0) * a, y0 + (y1 - y0) * a, x0 + (x1 - x0) * b, y0 + (y1 - y0) * b,
                   width, colour);
    }
  }
  void marker(Marker shape, double x, double y, double size, Rgb colour) override {
    const Rgb white{255, 255, 255};
    switch (shape) {
      case Marker::kCircle:
        canvas_.disc(x, y, size + 0.8, white);
        canvas_.disc(x, y, size, colour);
        break;
      case Marker::kSquare:
        canvas_.fill_rect(x - size - 0.8, y - size - 0.8, x + size + 0.8, y + size + 0.8, white);
        canvas_.fill_rect(x - size, y - size, x + size, y + size, colour);
        break;
      case Marker::kTriangle:
        canvas_.polygon({x, y - 1.2 * size - 1, x + 1.1 * size + 1, y + 0.8 * size + 0.6,
                         x - 1.1 * size - 1, y + 0.8 * size + 0.6},
                        white);
        canvas_.polygon(
            {x, y - 1.2 * size, x + 1.1 * size, y + 0.8 * size, x - 1.1 * size, y + 0.8 * size},
            colour);
        break;
    }
  }
  void ring(double x, double y, double radius, Rgb colour) override {
    canvas_.ring(x, y, radius - 0.75, 1.5, colour);
  }
  void text(double x, double y, const std::string& text, double size, Anchor anchor, Rgb colour,
            bool vertical) override {
    const int scale = size >= 15.0 ? 2 : (size >= 11.0 ? 2 : 1);
    const double width = Canvas::text_width(text, scale);
    const double shift =
        anchor == Anchor::kStart ? 0.0 : (anchor == Anchor::kMiddle ? width / 2 : width);
    const double half_height = 3.5 * scale;  // the font's cap height is about 7 units
    if (!vertical) {
      canvas_.text(std::round(x - shift), std::round(y - half_height), text, scale, colour);
    } else {
      canvas_.text(std::round(x - half_height), std::round(y + shift), text, scale, colour, true);
    }
  }

 private:
  Canvas& canvas_;
};

// ---- layout ----------------------------------------------------------------------------------

Rgb mode_colour(const std::string& mode) {
  if (mode == "hbao") return {31, 119, 180};
  if (mode == "ssao") return {255, 127, 14};
  if (mode == "unsharp") return {44, 160, 44};
  if (mode == "raytrace") return {214, 39, 40};
  return {148, 103, 189};
}

Marker blur_marker(const std::string& blur) {
  if (blur == "gaussian") return Marker::kSquare;
  if (blur == "bilateral") return Marker::kTriangle;
  return Marker::kCircle;
}

double nice_step(double range, int target_ticks) {
  const double raw = range / target_ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (factor * magnitude >= raw) return factor * magnitude;
  }
  return 10.0 * magnitude;
}

std::string tick_label(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

struct Frame {
  double left = 90, right = kPlotWidth - 240.0, top = 70, bottom = kPlotHeight - 70.0;
  double log_lo = 0, log_hi = 1;  // log10 ms
  double y_max = 1;
  double x(double ms) const {
    const double l = std::log10(std::max(ms, 1e-4));
    return left + (l - log_lo) / (log_hi - log_lo) * (right - left);
  }
  double y(double mae) const { return bottom - mae / y_max * (bottom - top); }
};

Frame make_frame(const std::vector<SweepRow>& rows) {
  Frame frame;
  double t_min = 1e300, t_max = 0.0, e_max = 0.0;
  for (const SweepRow& row : rows) {
    t_min = std::min(t_min, std::max(row.ao_ms, 1e-4));
    t_max = std::max(t_max, std::max(row.ao_ms, 1e-4));
    e_max = std::max(e_max, row.error.mae);
  }
  if (rows.empty()) t_min = t_max = 1.0;
  frame.log_lo = std::floor(std::log10(t_min));
  frame.log_hi = std::ceil(std::log10(t_max));
  if (frame.log_hi <= frame.log_lo) frame.log_hi = frame.log_lo + 1;
  if (!(e_max > 0.0)) e_max = 0.01;
  const double step = nice_step(e_max * 1.05, 6);
  frame.y_max = std::ceil(e_max * 1.05 / step) * step;
  return frame;
}

void draw_axes(Painter& p, const Frame& f) {
  const int decades = static_cast<int>(f.log_hi - f.log_lo);
  for (int d = static_cast<int>(f.log_lo); d < static_cast<int>(f.log_hi); ++d) {
    for (int m = 2; m <= 9; ++m) {
      const double x = f.x(m * std::pow(10.0, d));
      p.line(x, f.top, x, f.bottom, kMinorGrid, 1.0, false);
      if (decades <= 2 && (m == 2 || m == 5)) {
        p.text(x, f.bottom + 16, tick_label(m * std::pow(10.0, d)), 11, Anchor::kMiddle, kAxisText);
      }
    }
  }
  for (int d = static_cast<int>(f.log_lo); d <= static_cast<int>(f.log_hi); ++d) {
    const double x = f.x(std::pow(10.0, d));
    p.line(x, f.top, x, f.bottom, kGrid, 1.0, false);
    p.line(x, f.bottom, x, f.bottom + 6, kBlack, 1.0, false);
    p.text(x, f.bottom + 16, tick_label(std::pow(10.0, d)), 12, Anchor::kMiddle, kAxisText);
  }
  const double step = nice_step(f.y_max, 6);
  for (int i = 0; i * step <= f.y_max * (1 + 1e-9); ++i) {
    const double y = f.y(i * step);
    p.line(f.left, y, f.right, y, kGrid, 1.0, false);
    p.line(f.left - 6, y, f.left, y, kBlack, 1.0, false);
    p.text(f.left - 10, y, tick_label(i * step), 12, Anchor::kEnd, kAxisText);
  }
  p.line(f.left, f.top, f.right, f.top, kBlack, 1.0, false);
  p.line(f.left, f.bottom, f.right, f.bottom, kBlack, 1.0, false);
  p.line(f.left, f.top, f.left, f.bottom, kBlack, 1.0, false);
  p.line(f.right, f.top, f.right, f.bottom, kBlack, 1.0, false);
  p.text((f.left + f.right) / 2, f.bottom + 42, "AO + blur time per frame, ms (log scale)", 13,
         Anchor::kMiddle, kBlack);
  p.text(f.left - 62, (f.top + f.bottom) / 2, "MAE against the reference", 13, Anchor::kMiddle,
         kBlack, true);
}

void draw_series(Painter& p, const Frame& f, const std::vector<SweepRow>& rows) {
  // One polyline per (mode, blur) in sweep order, then the markers on top.
  std::map<std::string, std::vector<const SweepRow*>> groups;
  std::vector<std::string> order;
  for (const SweepRow& row : rows) {
    const std::string key = row.mode + "|" + row.blur + "|" + row.resolution;
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&row);
  }
  for (const std::string& key : order) {
    const auto& members = groups[key];
    for (std::size_t i = 1; i < members.size(); ++i) {
      p.line(f.x(members[i - 1]->ao_ms), f.y(members[i - 1]->error.mae), f.x(members[i]->ao_ms),
             f.y(members[i]->error.mae), mode_colour(members[i]->mode), 1.2, false);
    }
  }
  for (const SweepRow& row : rows) {
    p.marker(blur_marker(row.blur), f.x(row.ao_ms), f.y(row.error.mae), 4.5, mode_colour(row.mode));
  }
}

void draw_pareto(Painter& p, const Frame& f, const std::vector<SweepRow>& rows) {
  std::vector<const SweepRow*> front;
  for (const SweepRow& row : rows) {
    if (row.pareto) front.push_back(&row);
  }
  std::sort(front.begin(), front.end(),
            [](const SweepRow* a, const SweepRow* b) { return a->ao_ms < b->ao_ms; });
  for (std::size_t i = 1; i < front.size(); ++i) {  // staircase: what the budget buys
    const double x0 = f.x(front[i - 1]->ao_ms), y0 = f.y(front[i - 1]->error.mae);
    const double x1 = f.x(front[i]->ao_ms), y1 = f.y(front[i]->error.mae);
    p.line(x0, y0, x1, y0, kBlack, 1.5, true);
    p.line(x1, y0, x1, y1, kBlack, 1.5, true);
  }
  double last_x = -1e9, last_y = -1e9;
  for (const SweepRow* row : front) {
    const double x = f.x(row->ao_ms), y = f.y(row->error.mae);
    p.ring(x, y, 8.5, kBlack);
    // Labels only where they do not run into the previous one.
    if (x - last_x > 130.0 || std::abs(y - last_y) > 14.0) {
      p.text(x + 11, y - 9, row->label(), 10, Anchor::kStart, kAxisText);
      last_x = x;
      last_y = y;
    }
  }
}

void draw_legend(Painter& p, const Frame& f, const std::vector<SweepRow>& rows) {
  double x = f.right + 24;
  double y = f.top + 8;
  p.text(x, y, "mode (colour)", 13, Anchor::kStart, kBlack);
  y += 24;
  std::vector<std::string> modes;
  std::vector<std::string> blurs;
  for (const SweepRow& row : rows) {
    if (std::find(modes.begin(), modes.end(), row.mode) == modes.end()) modes.push_back(row.mode);
    if (std::find(blurs.begin(), blurs.end(), row.blur) == blurs.end()) blurs.push_back(row.blur);
  }
  for (const std::string& mode : modes) {
    p.line(x, y, x + 24, y, mode_colour(mode), 1.2, false);
    p.marker(Marker::kCircle, x + 12, y, 4.5, mode_colour(mode));
    p.text(x + 34, y, mode, 12, Anchor::kStart, kBlack);
    y += 22;
  }
  y += 12;
  p.text(x, y, "blur (marker)", 13, Anchor::kStart, kBlack);
  y += 24;
  for (const std::string& blur : blurs) {
    p.marker(blur_marker(blur), x + 12, y, 4.5, kLegendGray);
    p.text(x + 34, y, blur, 12, Anchor::kStart, kBlack);
    y += 22;
  }
  y += 12;
  p.line(x, y, x + 24, y, kBlack, 1.5, true);
  p.ring(x + 12, y, 8.5, kBlack);
  p.text(x + 34, y, "Pareto front", 12, Anchor::kStart, kBlack);
}

void draw_plot(Painter& p, const std::vector<SweepRow>& rows, const PlotText& text) {
  const Frame frame = make_frame(rows);
  p.text(kPlotWidth / 2.0, 22, "AO error against run time: " + text.title, 16, Anchor::kMiddle,
         kBlack);
  p.text(kPlotWidth / 2.0, 46, text.subtitle, 12, Anchor::kMiddle, kAxisText);
  draw_axes(p, frame);
  draw_series(p, frame, rows);
  draw_pareto(p, frame, rows);
  draw_legend(p, frame, rows);
}

}  // namespace

std::string sweep_svg(const std::vector<SweepRow>& rows, const PlotText& text) {
  SvgPainter painter;
  draw_plot(painter, rows, text);
  return painter.finish();
}

std::vector<std::uint8_t> sweep_png_pixels(const std::vector<SweepRow>& rows,
                                           const PlotText& text) {
  Canvas canvas(kPlotWidth, kPlotHeight, Rgb{255, 255, 255});
  CanvasPainter painter(canvas);
  draw_plot(painter, rows, text);
  return canvas.rgb();
}

}  // namespace softao::cli
