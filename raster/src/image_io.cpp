// softao — PPM (P6), PNG (via stb_image_write) and PFM files.
//
// Every writer goes through a temporary file in the destination folder that is renamed into
// place once complete, so a failure never leaves a partial file under the requested name.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>
#include <system_error>

#include <unistd.h>

#include "softao/image.hpp"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace softao {
namespace {

// Readers refuse images beyond these, so a hostile header cannot trigger a huge allocation.
constexpr long long kMaxReadSide = 1 << 16;
constexpr long long kMaxReadPixels = 1LL << 28;

std::string quoted(const std::string& path) {
  return "'" + path + "'";
}

Status check_image_args(const std::string& path, const void* pixels, int width, int height,
                        int channels, int max_channels) {
  if (path.empty()) return Status::error("image file name is empty");
  if (pixels == nullptr) return Status::error(quoted(path) + ": no pixel data");
  if (width <= 0 || height <= 0) {
    return Status::error(quoted(path) + ": bad image size " + std::to_string(width) + "x" +
                         std::to_string(height));
  }
  if (channels < 1 || channels > max_channels) {
    return Status::error(quoted(path) + ": unsupported channel count " + std::to_string(channels));
  }
  return {};
}

// A sibling of `path` that no other writer (thread or process) uses at the same time.
std::string temporary_sibling(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp" + std::to_string(static_cast<long>(::getpid())) + "-" +
         std::to_string(counter.fetch_add(1));
}

Status move_into_place(const std::string& temp, const std::string& path) {
  std::error_code error;
  std::filesystem::rename(temp, path, error);
  if (error) {
    std::filesystem::remove(temp, error);
    return Status::error("cannot write " + quoted(path) + ": " + error.message());
  }
  return {};
}

// Writes header + payload through a temporary file.
Status write_binary_file(const std::string& path, const std::string& header,
                         const unsigned char* payload, std::size_t payload_size) {
  const std::string temp = temporary_sibling(path);
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) {
    return Status::error("cannot write " + quoted(path) + ": " + std::strerror(errno));
  }
  bool ok = std::fwrite(header.data(), 1, header.size(), file) == header.size();
  ok = ok && (payload_size == 0 || std::fwrite(payload, 1, payload_size, file) == payload_size);
  const int saved_errno = errno;
  ok = (std::fclose(file) == 0) && ok;
  if (!ok) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    return Status::error("cannot write " + quoted(path) + ": " +
                         std::strerror(saved_errno != 0 ? saved_errno : EIO));
  }
  return move_into_place(temp, path);
}

std::uint32_t byte_swap(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xFF00u) | ((v << 8) & 0xFF0000u) | (v << 24);
}

// --- PFM header parsing -------------------------------------------------------------------

bool is_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

class HeaderReader {
 public:
  HeaderReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}

  void skip_space() {
    while (pos_ < size_ && is_space(data_[pos_])) ++pos_;
  }
  // The next whitespace-free token (empty at the end of the data).
  std::string_view token() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < size_ && !is_space(data_[pos_]) && pos_ - start < 64) ++pos_;
    return {reinterpret_cast<const char*>(data_) + start, pos_ - start};
  }
  // Consumes exactly one whitespace character (the one ending the header).
  bool single_space() {
    if (pos_ >= size_ || !is_space(data_[pos_])) return false;
    // A CR LF pair counts as one line end.
    if (data_[pos_] == '\r' && pos_ + 1 < size_ && data_[pos_ + 1] == '\n') ++pos_;
    ++pos_;
    return true;
  }
  std::size_t position() const { return pos_; }

 private:
  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

bool parse_dimension(std::string_view text, long long& out) {
  if (text.empty() || text.size() > 12) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size() && out > 0;
}

bool parse_scale(std::string_view text, double& out) {
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size() && std::isfinite(out) &&
         out != 0.0;
}

}  // namespace

Status write_ppm(const std::string& path, const std::uint8_t* rgb, int width, int height) {
  if (Status s = check_image_args(path, rgb, width, height, 3, 3); !s) return s;
  const std::string header =
      "P6\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  const std::size_t bytes = static_cast<std::size_t>(width) * height * 3;
  return write_binary_file(path, header, rgb, bytes);
}

Status write_png(const std::string& path, const std::uint8_t* pixels, int width, int height,
                 int channels) {
  if (Status s = check_image_args(path, pixels, width, height, channels, 4); !s) return s;
  const std::string temp = temporary_sibling(path);
  const int ok = stbi_write_png(temp.c_str(), width, height, channels, pixels, width * channels);
  if (ok == 0) {
    const int saved_errno = errno;
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    return Status::error("cannot write " + quoted(path) + ": " +
                         std::strerror(saved_errno != 0 ? saved_errno : EIO));
  }
  return move_into_place(temp, path);
}

Status write_pfm(const std::string& path, const float* pixels, int width, int height,
                 int channels) {
  if (Status s = check_image_args(path, pixels, width, height, channels, 3); !s) return s;
  if (channels == 2) return Status::error(quoted(path) + ": PFM holds 1 or 3 channels, not 2");
  const std::string header = std::string(channels == 1 ? "Pf" : "PF") + "\n" +
                             std::to_string(width) + " " + std::to_string(height) + "\n-1.0\n";
  const std::size_t row_floats = static_cast<std::size_t>(width) * channels;
  std::vector<unsigned char> payload(row_floats * height * sizeof(float));
  // Scale -1.0 declares little-endian floats; rows go bottom row first.
  for (int y = 0; y < height; ++y) {
    const float* source = pixels + static_cast<std::size_t>(height - 1 - y) * row_floats;
    unsigned char* target = payload.data() + static_cast<std::size_t>(y) * row_floats * 4;
    for (std::size_t i = 0; i < row_floats; ++i) {
      std::uint32_t bits = std::bit_cast<std::uint32_t>(source[i]);
      if constexpr (std::endian::native == std::endian::big) bits = byte_swap(bits);
      std::memcpy(target + i * 4, &bits, 4);
    }
  }
  return write_binary_file(path, header, payload.data(), payload.size());
}

Status read_pfm_from_memory(const unsigned char* data, std::size_t size, const std::string& name,
                            std::vector<float>& pixels, int& width, int& height, int& channels) {
  const std::string who = quoted(name);
  if (data == nullptr || size == 0) return Status::error(who + ": empty file, not a PFM");
  HeaderReader reader(data, size);
  const std::string_view magic = reader.token();
  int channel_count = 0;
  if (magic == "Pf") {
    channel_count = 1;
  } else if (magic == "PF") {
    channel_count = 3;
  } else {
    return Status::error(who + ": not a PFM file (expected 'Pf' or 'PF' header)");
  }
  long long w = 0;
  long long h = 0;
  const std::string_view width_text = reader.token();
  const std::string_view height_text = reader.token();
  if (!parse_dimension(width_text, w) || !parse_dimension(height_text, h)) {
    return Status::error(who + ": bad PFM size '" + std::string(width_text) + " " +
                         std::string(height_text) + "'");
  }
  if (w > kMaxReadSide || h > kMaxReadSide || w * h > kMaxReadPixels) {
    return Status::error(who + ": PFM size " + std::to_string(w) + "x" + std::to_string(h) +
                         " is too large");
  }
  double scale = 0.0;
  const std::string_view scale_text = reader.token();
  if (!parse_scale(scale_text, scale)) {
    return Status::error(who + ": bad PFM scale '" + std::string(scale_text) + "'");
  }
  if (!reader.single_space()) return Status::error(who + ": PFM header does not end in a newline");

  const std::size_t count = static_cast<std::size_t>(w * h * channel_count);
  const std::size_t needed = count * sizeof(float);
  const std::size_t available = size - reader.position();
  if (available < needed) {
    return Status::error(who + ": truncated PFM data (" + std::to_string(available) + " of " +
                         std::to_string(needed) + " bytes)");
  }
  const bool file_little_endian = scale < 0.0;
  const bool swap = file_little_endian != (std::endian::native == std::endian::little);
  const std::size_t row_floats = static_cast<std::size_t>(w) * channel_count;
  const unsigned char* body = data + reader.position();
  pixels.resize(count);
  for (long long y = 0; y < h; ++y) {
    // File rows are bottom first; ours are top first.
    const unsigned char* source = body + static_cast<std::size_t>(h - 1 - y) * row_floats * 4;
    float* target = pixels.data() + static_cast<std::size_t>(y) * row_floats;
    for (std::size_t i = 0; i < row_floats; ++i) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, source + i * 4, 4);
      if (swap) bits = byte_swap(bits);
      target[i] = std::bit_cast<float>(bits);
    }
  }
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  channels = channel_count;
  return {};
}

Status read_pfm(const std::string& path, std::vector<float>& pixels, int& width, int& height,
                int& channels) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return Status::error("cannot read " + quoted(path) + ": it is a folder");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::error("cannot open " + quoted(path) + ": " + std::strerror(errno));
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(file)),
                                   std::istreambuf_iterator<char>());
  if (file.bad()) return Status::error("cannot read " + quoted(path));
  return read_pfm_from_memory(bytes.data(), bytes.size(), path, pixels, width, height, channels);
}

}  // namespace softao
