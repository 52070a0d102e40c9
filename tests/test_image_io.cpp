// PPM / PNG / PFM files: layout, round trips, malformed input, no partial files.
#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "softao/image.hpp"
#include "test_util.hpp"

namespace {

using softao::test::file_exists;
using softao::test::temp_path;

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::vector<unsigned char> to_bytes(const std::string& text) {
  return {text.begin(), text.end()};
}

void append_float(std::vector<unsigned char>& bytes, float value, bool big_endian) {
  std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
  for (int i = 0; i < 4; ++i) {
    const int shift = big_endian ? 24 - 8 * i : 8 * i;
    bytes.push_back(static_cast<unsigned char>((bits >> shift) & 0xFF));
  }
}

softao::Status parse(const std::vector<unsigned char>& bytes, std::vector<float>& pixels, int& w,
                     int& h, int& c) {
  return softao::read_pfm_from_memory(bytes.data(), bytes.size(), "test.pfm", pixels, w, h, c);
}

// Distinct values so any row or channel mix-up shows.
std::vector<float> ramp(int width, int height, int channels) {
  std::vector<float> pixels(static_cast<std::size_t>(width) * height * channels);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = 0.25f * static_cast<float>(i) - 3.0f;
  return pixels;
}

}  // namespace

TEST_CASE("PFM round trip, 1 and 3 channels", "[io]") {
  for (const int channels : {1, 3}) {
    const int width = 5;
    const int height = 3;
    const auto pixels = ramp(width, height, channels);
    const std::string path = temp_path("roundtrip_" + std::to_string(channels) + ".pfm");
    REQUIRE(softao::write_pfm(path, pixels.data(), width, height, channels).ok());
    std::vector<float> back;
    int w = 0, h = 0, c = 0;
    const softao::Status status = softao::read_pfm(path, back, w, h, c);
    INFO(status.message());
    REQUIRE(status.ok());
    CHECK(w == width);
    CHECK(h == height);
    CHECK(c == channels);
    CHECK(back == pixels);
  }
}

TEST_CASE("PFM header and bottom-row-first layout, byte for byte", "[io]") {
  const int width = 2;
  const int height = 3;
  // Top row first: row y holds y*10 + x.
  const std::vector<float> pixels = {0.0f, 1.0f, 10.0f, 11.0f, 20.0f, 21.0f};
  const std::string path = temp_path("layout.pfm");
  REQUIRE(softao::write_pfm(path, pixels.data(), width, height, 1).ok());
  const auto bytes = read_bytes(path);

  std::vector<unsigned char> expected = to_bytes("Pf\n2 3\n-1.0\n");
  for (const float v : {20.0f, 21.0f, 10.0f, 11.0f, 0.0f, 1.0f}) append_float(expected, v, false);
  CHECK(bytes == expected);

  const std::vector<float> rgb = ramp(1, 1, 3);
  REQUIRE(softao::write_pfm(path, rgb.data(), 1, 1, 3).ok());
  const auto rgb_bytes = read_bytes(path);
  REQUIRE(rgb_bytes.size() == std::strlen("PF\n1 1\n-1.0\n") + 12);
  CHECK(std::string(rgb_bytes.begin(), rgb_bytes.begin() + 12) == "PF\n1 1\n-1.0\n");
}

TEST_CASE("PFM big-endian files are read", "[io]") {
  std::vector<unsigned char> bytes = to_bytes("PF\n1 2\n1.0\n");
  // Bottom row (1, 2, 3) then top row (4, 5, 6), big-endian.
  for (const float v : {1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f}) append_float(bytes, v, true);
  std::vector<float> pixels;
  int w = 0, h = 0, c = 0;
  const softao::Status status = parse(bytes, pixels, w, h, c);
  INFO(status.message());
  REQUIRE(status.ok());
  CHECK(w == 1);
  CHECK(h == 2);
  CHECK(c == 3);
  CHECK(pixels == std::vector<float>{4.0f, 5.0f, 6.0f, 1.0f, 2.0f, 3.0f});
}

TEST_CASE("PFM CRLF header and scale magnitude are accepted", "[io]") {
  std::vector<unsigned char> bytes = to_bytes("Pf\r\n1 1\r\n-0.5\r\n");
  append_float(bytes, 7.5f, false);
  std::vector<float> pixels;
  int w = 0, h = 0, c = 0;
  REQUIRE(parse(bytes, pixels, w, h, c).ok());
  CHECK(pixels == std::vector<float>{7.5f});
}

TEST_CASE("malformed PFM input is rejected with a message naming the file", "[io]") {
  std::vector<float> pixels;
  int w = 0, h = 0, c = 0;
  const auto rejects = [&](const std::string& header, std::size_t payload_floats) {
    std::vector<unsigned char> bytes = to_bytes(header);
    for (std::size_t i = 0; i < payload_floats; ++i) append_float(bytes, 1.0f, false);
    const softao::Status status = parse(bytes, pixels, w, h, c);
    INFO(header);
    CHECK_FALSE(status.ok());
    CHECK(status.message().find("test.pfm") != std::string::npos);
    CHECK(status.message().find('\n') == std::string::npos);
  };
  rejects("", 0);
  rejects("P6\n1 1\n255\n", 1);                      // a PPM
  rejects("PX\n1 1\n-1.0\n", 1);                     // bad magic
  rejects("Pf\n0 1\n-1.0\n", 1);                     // zero width
  rejects("Pf\n-1 1\n-1.0\n", 1);                    // negative width
  rejects("Pf\n1x 1\n-1.0\n", 1);                    // trailing garbage
  rejects("Pf\n1\n", 0);                             // missing height and scale
  rejects("Pf\n1 1\n0.0\n", 1);                      // zero scale
  rejects("Pf\n1 1\nnan\n", 1);                      // NaN scale
  rejects("Pf\n1 1\n-1.0", 0);                       // header not terminated
  rejects("Pf\n2 2\n-1.0\n", 3);                     // truncated data
  rejects("PF\n2 1\n-1.0\n", 5);                     // truncated 3-channel data
  rejects("Pf\n99999999 99999999\n-1.0\n", 1);       // absurd size
  rejects("Pf\n65536 65536\n-1.0\n", 1);             // too many pixels
  rejects("Pf\n1 99999999999999999999\n-1.0\n", 1);  // overflowing number
}

TEST_CASE("read_pfm names a missing file", "[io]") {
  std::vector<float> pixels;
  int w = 0, h = 0, c = 0;
  const std::string path = temp_path("does_not_exist.pfm");
  const softao::Status status = softao::read_pfm(path, pixels, w, h, c);
  CHECK_FALSE(status.ok());
  CHECK(status.message().find(path) != std::string::npos);
}

TEST_CASE("PPM is binary P6, top row first", "[io]") {
  const std::vector<std::uint8_t> rgb = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};  // 2x2
  const std::string path = temp_path("small.ppm");
  REQUIRE(softao::write_ppm(path, rgb.data(), 2, 2).ok());
  const auto bytes = read_bytes(path);
  std::vector<unsigned char> expected = to_bytes("P6\n2 2\n255\n");
  expected.insert(expected.end(), rgb.begin(), rgb.end());
  CHECK(bytes == expected);
}

TEST_CASE("PNG files start with the PNG signature", "[io]") {
  const std::vector<std::uint8_t> gray = {0, 64, 128, 255, 32, 16};
  const std::string path = temp_path("small.png");
  REQUIRE(softao::write_png(path, gray.data(), 3, 2, 1).ok());
  const auto bytes = read_bytes(path);
  REQUIRE(bytes.size() > 8);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  CHECK(std::memcmp(bytes.data(), signature, 8) == 0);
}

TEST_CASE("a failed write leaves no file, partial or temporary", "[io]") {
  const std::filesystem::path folder = temp_path("missing_folder");
  std::filesystem::remove_all(folder);
  const std::vector<float> pixels(4, 0.5f);
  const std::vector<std::uint8_t> bytes(12, 7);
  const std::string pfm = (folder / "a.pfm").string();
  const std::string ppm = (folder / "a.ppm").string();
  const std::string png = (folder / "a.png").string();

  softao::Status status = softao::write_pfm(pfm, pixels.data(), 2, 2, 1);
  CHECK_FALSE(status.ok());
  CHECK(status.message().find(pfm) != std::string::npos);
  CHECK_FALSE(softao::write_ppm(ppm, bytes.data(), 2, 2).ok());
  CHECK_FALSE(softao::write_png(png, bytes.data(), 2, 2, 3).ok());
  CHECK_FALSE(std::filesystem::exists(folder));

  // Bad arguments are refused before anything is created.
  const std::string bad = temp_path("bad_args.pfm");
  std::filesystem::remove(bad);
  CHECK_FALSE(softao::write_pfm(bad, pixels.data(), 0, 2, 1).ok());
  CHECK_FALSE(softao::write_pfm(bad, pixels.data(), 2, 2, 2).ok());
  CHECK_FALSE(softao::write_pfm(bad, nullptr, 2, 2, 1).ok());
  CHECK_FALSE(file_exists(bad));
}

TEST_CASE("a successful write leaves no temporary file next to it", "[io]") {
  const std::filesystem::path folder = temp_path("clean_folder");
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const std::vector<float> pixels(6, 1.0f);
  REQUIRE(softao::write_pfm((folder / "x.pfm").string(), pixels.data(), 2, 1, 3).ok());
  const std::vector<std::uint8_t> rgb(6, 1);
  REQUIRE(softao::write_ppm((folder / "x.ppm").string(), rgb.data(), 2, 1).ok());
  REQUIRE(softao::write_png((folder / "x.png").string(), rgb.data(), 2, 1, 3).ok());
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder)) ++entries;
  CHECK(entries == 3);
}
