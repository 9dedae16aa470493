// SPDX-License-Identifier: GPL-2.0-or-later
// Reads the NPY files of tests/data in tests: little-endian float64, C order, 1-D or 2-D.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sift::test {

struct NpyArray {
  std::size_t rows = 0;
  std::size_t cols = 1;
  std::vector<double> data;  ///< row-major
  [[nodiscard]] double at(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
};

inline NpyArray read_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  char magic[8];
  in.read(magic, 8);
  if (std::memcmp(magic, "\x93NUMPY", 6) != 0) throw std::runtime_error(path + ": not NPY");
  std::size_t header_len = 0;
  if (magic[6] == 1) {
    unsigned char b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    header_len = static_cast<std::size_t>(b[0]) | (static_cast<std::size_t>(b[1]) << 8);
  } else {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    header_len = static_cast<std::size_t>(b[0]) | (static_cast<std::size_t>(b[1]) << 8) |
                 (static_cast<std::size_t>(b[2]) << 16) | (static_cast<std::size_t>(b[3]) << 24);
  }
  std::string header(header_len, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header_len));
  if (header.find("'<f8'") == std::string::npos) {
    throw std::runtime_error(path + ": want little-endian float64");
  }
  const bool fortran = header.find("'fortran_order': True") != std::string::npos;
  const auto open = header.find('(', header.find("'shape'"));
  const auto close = header.find(')', open);
  const std::string shape = header.substr(open + 1, close - open - 1);
  NpyArray a;
  const auto comma = shape.find(',');
  a.rows = std::stoul(shape.substr(0, comma));
  const std::string rest = comma == std::string::npos ? "" : shape.substr(comma + 1);
  if (rest.find_first_of("0123456789") != std::string::npos) a.cols = std::stoul(rest);
  a.data.resize(a.rows * a.cols);
  in.read(reinterpret_cast<char*>(a.data.data()),
          static_cast<std::streamsize>(a.data.size() * sizeof(double)));
  if (!in) throw std::runtime_error(path + ": truncated");
  if (fortran && a.cols > 1) {  // column-major on disk: transpose into row-major
    std::vector<double> t(a.data.size());
    for (std::size_t c = 0; c < a.cols; ++c) {
      for (std::size_t r = 0; r < a.rows; ++r) t[r * a.cols + c] = a.data[c * a.rows + r];
    }
    a.data = std::move(t);
  }
  return a;
}

}  // namespace sift::test
