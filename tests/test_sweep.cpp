// softao sweep: the table, Pareto front, budget winners and plots (viewer/sweep_plot.cpp), and —
// when the build has Embree — the command itself on a tiny builtin scene.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "sweep_plot.hpp"
#include "test_util.hpp"

namespace {

using softao::cli::SweepRow;

SweepRow row(const std::string& mode, const std::string& params, const std::string& blur,
             double ao_ms, double mae) {
  SweepRow r;
  r.mode = mode;
  r.params = params;
  r.blur = blur;
  r.ao_ms = ao_ms;
  r.error.mae = mae;
  return r;
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> out;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, separator)) out.push_back(field);
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("Pareto front keeps exactly the undominated settings", "[sweep]") {
  std::vector<SweepRow> rows = {
      row("hbao", "2x2", "none", 1.0, 0.10),         // fastest: on the front
      row("hbao", "8x6", "none", 4.0, 0.05),         // on the front
      row("hbao", "8x6", "gaussian", 5.0, 0.06),     // dominated by 8x6 none
      row("ssao", "16", "none", 4.0, 0.07),          // same time as 8x6, worse: dominated
      row("raytrace", "64spp", "none", 50.0, 0.01),  // most accurate: on the front
  };
  softao::cli::mark_pareto_front(rows);
  CHECK(rows[0].pareto);
  CHECK(rows[1].pareto);
  CHECK_FALSE(rows[2].pareto);
  CHECK_FALSE(rows[3].pareto);
  CHECK(rows[4].pareto);

  CHECK(softao::cli::best_within_budget(rows, 0.5) == std::nullopt);
  CHECK(softao::cli::best_within_budget(rows, 1.0) == std::optional<std::size_t>(0));
  CHECK(softao::cli::best_within_budget(rows, 10.0) == std::optional<std::size_t>(1));
  CHECK(softao::cli::best_within_budget(rows, 100.0) == std::optional<std::size_t>(4));
}

TEST_CASE("sweep CSV, SVG and PNG have the expected shape", "[sweep]") {
  std::vector<SweepRow> rows = {row("hbao", "8x6", "bilateral", 3.0, 0.04),
                                row("unsharp", "-", "none", 0.5, 0.09),
                                row("raytrace", "4spp", "none", 30.0, 0.02)};
  rows[2].error.psnr = std::numeric_limits<double>::infinity();
  softao::cli::mark_pareto_front(rows);
  const std::string csv = softao::cli::sweep_csv(rows);
  const std::vector<std::string> lines = split(csv, '\n');
  REQUIRE(lines.size() == 4);
  const std::vector<std::string> header = split(lines[0], ',');
  for (const char* column : {"mode", "params", "blur", "ao_ms", "frame_ms", "mae", "rmse", "ssim",
                             "p99", "bias", "pareto"}) {
    CHECK(std::find(header.begin(), header.end(), column) != header.end());
  }
  for (std::size_t i = 1; i < lines.size(); ++i) {
    CHECK(split(lines[i], ',').size() == header.size());
  }
  CHECK(lines[3].find(",inf,") != std::string::npos);

  const softao::cli::PlotText text{"test 64x48", "subtitle"};
  const std::string svg = softao::cli::sweep_svg(rows, text);
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("Pareto front") != std::string::npos);
  CHECK(svg.find("raytrace") != std::string::npos);

  const std::vector<std::uint8_t> pixels = softao::cli::sweep_png_pixels(rows, text);
  REQUIRE(pixels.size() ==
          static_cast<std::size_t>(softao::cli::kPlotWidth) * softao::cli::kPlotHeight * 3);
  // Something was drawn in each series colour (hbao blue, unsharp green, raytrace red).
  std::map<std::uint32_t, int> colours;
  for (std::size_t i = 0; i < pixels.size(); i += 3) {
    ++colours[(std::uint32_t{pixels[i]} << 16) | (std::uint32_t{pixels[i + 1]} << 8) |
              pixels[i + 2]];
  }
  CHECK(colours[0x1f77b4] > 20);
  CHECK(colours[0x2ca02c] > 20);
  CHECK(colours[0xd62728] > 20);
  CHECK(colours[0x000000] > 200);  // axes, text
}

#ifdef SOFTAO_SWEEP_CLI
TEST_CASE("softao sweep on a tiny scene writes the table and plots", "[sweep][cli]") {
  const std::string dir = softao::test::temp_path("sweep_cli");
  std::filesystem::remove_all(dir);
  const std::string log = dir + ".log";
  const std::string command = std::string("'") + SOFTAO_CLI_PATH +
                              "' sweep builtin:cornell --camera front --size 64x48 --threads 2"
                              " --repeat 2 --reference-samples 256 --out-dir '" +
                              dir + "' >'" + log + "' 2>'" + log + ".err'";
  const int status = std::system(command.c_str());
  INFO(read_text(log + ".err"));
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  const std::string out = read_text(log);
  CHECK(out.find("best within  5 ms") != std::string::npos);
  CHECK(out.find("best within 20 ms") != std::string::npos);
  CHECK(read_text(log + ".err").find("sweep: 45/45") != std::string::npos);

  const std::vector<std::string> lines = split(read_text(dir + "/sweep.csv"), '\n');
  REQUIRE(lines.size() == 46);  // header + 6 hbao x 3 + 4 ssao x 3 + 3 unsharp + 4 raytrace x 3
  const std::vector<std::string> header = split(lines[0], ',');
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::map<std::string, double> raytrace_mae;
  int pareto = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = split(lines[i], ',');
    REQUIRE(f.size() == header.size());
    const double mae = std::stod(f[column("mae")]);
    CHECK(mae >= 0.0);
    CHECK(mae < 0.5);
    CHECK(std::stod(f[column("ssim")]) <= 1.0);
    CHECK(std::stod(f[column("ao_ms")]) > 0.0);
    pareto += f[column("pareto")] == "1";
    if (f[column("mode")] == "raytrace" && f[column("blur")] == "none") {
      raytrace_mae[f[column("params")]] = mae;
    }
  }
  CHECK(pareto >= 1);
  REQUIRE(raytrace_mae.count("1spp") == 1);
  REQUIRE(raytrace_mae.count("64spp") == 1);
  CHECK(raytrace_mae["64spp"] < raytrace_mae["1spp"]);

  const std::string svg = read_text(dir + "/sweep.svg");
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
  const std::string png = read_text(dir + "/sweep.png");
  REQUIRE(png.size() > 24);
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  // IHDR width and height, big-endian.
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t{static_cast<unsigned char>(png[at])} << 24) |
           (std::uint32_t{static_cast<unsigned char>(png[at + 1])} << 16) |
           (std::uint32_t{static_cast<unsigned char>(png[at + 2])} << 8) |
           std::uint32_t{static_cast<unsigned char>(png[at + 3])};
  };
  CHECK(be32(16) == static_cast<std::uint32_t>(softao::cli::kPlotWidth));
  CHECK(be32(20) == static_cast<std::uint32_t>(softao::cli::kPlotHeight));

  // A second run reuses the cached reference.
  const int again = std::system(command.c_str());
  REQUIRE(WIFEXITED(again));
  REQUIRE(WEXITSTATUS(again) == 0);
  CHECK(read_text(log).find("(cached,") != std::string::npos);
}

TEST_CASE("softao sweep --resolutions repeats the screen-space settings per AO resolution",
          "[sweep][cli]") {
  const std::string dir = softao::test::temp_path("sweep_resolutions");
  std::filesystem::remove_all(dir);
  const std::string log = dir + ".log";
  const std::string base = std::string("'") + SOFTAO_CLI_PATH +
                           "' sweep builtin:cornell --camera front --size 64x48 --threads 2"
                           " --repeat 1 --reference-samples 64 --out-dir '" +
                           dir + "'";
  auto run = [&](const std::string& extra) {
    const std::string command = base + " " + extra + " >'" + log + "' 2>'" + log + ".err'";
    const int status = std::system(command.c_str());
    REQUIRE(WIFEXITED(status));
    return WEXITSTATUS(status);
  };
  REQUIRE(run("--modes unsharp,raytrace --resolutions full,half") == 0);
  const std::vector<std::string> lines = split(read_text(dir + "/sweep.csv"), '\n');
  // header + unsharp x {full, half} x 3 blurs + raytrace x 4 x 3 blurs (full only)
  REQUIRE(lines.size() == 1 + 6 + 12);
  const std::vector<std::string> header = split(lines[0], ',');
  REQUIRE(header.back() == "resolution");
  std::map<std::string, int> unsharp_rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = split(lines[i], ',');
    REQUIRE(f.size() == header.size());
    if (f[0] == "unsharp") ++unsharp_rows[f.back()];
    if (f[0] == "raytrace") CHECK(f.back() == "full");
  }
  CHECK(unsharp_rows["full"] == 3);
  CHECK(unsharp_rows["half"] == 3);

  CHECK(run("--resolutions full,eighth") != 0);
  CHECK(read_text(log + ".err").find("--resolutions: 'eighth'") != std::string::npos);
  CHECK(run("--ao-resolution half") != 0);
  CHECK(read_text(log + ".err").find("--ao-resolution") != std::string::npos);
}
#endif
