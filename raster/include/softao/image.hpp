// softao — image buffers and views, and PPM/PNG/PFM files.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "softao/status.hpp"

namespace softao {

// A caller- or library-owned 2D array of T with a row stride in elements.
template <typename T>
struct ImageView {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride = 0;  // elements between rows (>= width * channels)
  T* row(int y) const { return data + static_cast<std::size_t>(y) * stride; }
};

// Writers go through a temporary file renamed into place: a failure leaves no partial file.
// Rows are given top row first; PFM is written bottom row first, as the format defines.
Status write_ppm(const std::string& path, const std::uint8_t* rgb, int width, int height);
Status write_png(const std::string& path, const std::uint8_t* pixels, int width, int height,
                 int channels);
Status write_pfm(const std::string& path, const float* pixels, int width, int height, int channels);
// Reads a PFM (Pf or PF, either endianness); returns pixels top row first.
Status read_pfm(const std::string& path, std::vector<float>& pixels, int& width, int& height,
                int& channels);
Status read_pfm_from_memory(const unsigned char* data, std::size_t size, const std::string& name,
                            std::vector<float>& pixels, int& width, int& height, int& channels);

}  // namespace softao
