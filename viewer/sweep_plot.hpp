// softao sweep — the results table (CSV), the Pareto front, the budget winners and the plot of
// error against AO time (SVG text and a PNG drawn on a Canvas from the same layout).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "softao/metrics.hpp"

namespace softao::cli {

struct SweepRow {
  std::string mode;    // hbao, ssao, unsharp, raytrace
  std::string params;  // hbao "8x6" (directions x steps), ssao "16" (kernel), raytrace "4spp", "-"
  std::string blur;    // none, gaussian, bilateral
  std::string resolution = "full";  // AO resolution: full, half, quarter
  double ao_ms = 0.0;               // median over the timed frames of AO + blur time
  double ao_pass_ms = 0.0;          // median AO pass alone
  double blur_ms = 0.0;             // median blur alone
  double frame_ms = 0.0;            // median whole frame
  int frames = 0;                   // timed frames
  ErrorMetrics error;               // against the reference, over pixels with depth > 0
  bool pareto = false;              // on the Pareto front of (ao_ms, mae)

  std::string label() const;  // "hbao 8x6 bilateral", "hbao 8x6 half bilateral"
};

// Marks the rows no other row beats in both ao_ms and mae (at least as good in both and
// strictly better in one).
void mark_pareto_front(std::vector<SweepRow>& rows);

// The lowest-MAE row with ao_ms <= budget_ms (ties: the faster); none when nothing fits.
std::optional<std::size_t> best_within_budget(const std::vector<SweepRow>& rows, double budget_ms);

// Header: mode,params,blur,ao_ms,ao_pass_ms,blur_ms,frame_ms,frames,mae,rmse,p99,max_abs,bias,
// psnr,ssim,pareto,resolution (psnr "inf" for an exact match).
std::string sweep_csv(const std::vector<SweepRow>& rows);

struct PlotText {
  std::string title;     // e.g. "builtin:cornell 1920x1080"
  std::string subtitle;  // e.g. "reference: raytrace 1024 spp, radius 0.069, 2 threads avx2"
};

inline constexpr int kPlotWidth = 1000;
inline constexpr int kPlotHeight = 640;

std::string sweep_svg(const std::vector<SweepRow>& rows, const PlotText& text);
// The same plot as kPlotWidth x kPlotHeight RGB pixels, top row first.
std::vector<std::uint8_t> sweep_png_pixels(const std::vector<SweepRow>& rows, const PlotText& text);

}  // namespace softao::cli
