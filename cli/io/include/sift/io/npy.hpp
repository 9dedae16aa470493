// SPDX-License-Identifier: GPL-2.0-or-later
// NumPy's .npy format, versions 1.0 and 2.0 read, 1.0 written:
//   "\x93NUMPY" major minor, a little-endian header length (2 bytes in 1.0, 4 in 2.0), then an
//   ASCII dict {'descr': '<f8', 'fortran_order': False, 'shape': (r, c), } padded with spaces
//   and a final '\n' so that the data starts on a 64-byte boundary, then the raw data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sift::io {

struct NpyArray {
  std::vector<std::size_t> shape;  ///< 1 or 2 dimensions
  bool fortran_order = false;
  std::vector<double> data;  ///< in the file's order
  /// Element (r, c) of a 2-D array (or element r of a 1-D one with c = 0).
  [[nodiscard]] double at(std::size_t r, std::size_t c) const noexcept {
    if (shape.size() == 1) return data[r];
    return fortran_order ? data[c * shape[0] + r] : data[r * shape[1] + c];
  }
};

/// What an NPY header says: the array's shape and order, its dtype and where its data begin.
struct NpyLayout {
  std::vector<std::size_t> shape;  ///< 1 or 2 dimensions
  bool fortran_order = false;
  char kind = 'f';              ///< 'f' (float) or 'i' (signed integer)
  int width = 8;                ///< bytes per element: 4 or 8 ('f'), 2, 4 or 8 ('i')
  std::size_t data_offset = 0;  ///< bytes from the start of the file
  [[nodiscard]] std::size_t count() const noexcept;  ///< elements
};
/// Parses the header at the start of `head` (the first bytes of a file of `file_bytes` bytes,
/// at least through the header) with parse_npy's rules, and checks that the file holds the
/// data; Error otherwise.
[[nodiscard]] NpyLayout parse_npy_layout(std::string_view head, std::uint64_t file_bytes,
                                         const std::string& name);
/// The element stored at `p` in the layout's dtype, as a double.
[[nodiscard]] double npy_value(const NpyLayout& layout, const char* p) noexcept;

/// Parses an NPY image; `name` appears in error messages. Accepts '<f8', '<f4', '<i2', '<i4'
/// and '<i8' (converted to double), 1-D or 2-D. Throws Error on anything else.
[[nodiscard]] NpyArray parse_npy(const std::string& bytes, const std::string& name);

/// The header block (magic through the padded dict) of a version 1.0 '<f8' array.
[[nodiscard]] std::string npy_header(std::size_t rows, std::size_t cols, bool fortran_order,
                                     bool one_dimensional = false);

}  // namespace sift::io
