// SPDX-License-Identifier: GPL-2.0-or-later
// NumPy's .npy format, versions 1.0 and 2.0 read, 1.0 written:
//   "\x93NUMPY" major minor, a little-endian header length (2 bytes in 1.0, 4 in 2.0), then an
//   ASCII dict {'descr': '<f8', 'fortran_order': False, 'shape': (r, c), } padded with spaces
//   and a final '\n' so that the data starts on a 64-byte boundary, then the raw data.
#pragma once

#include <cstddef>
#include <string>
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

/// Parses an NPY image; `name` appears in error messages. Accepts '<f8', '<f4', '<i2', '<i4'
/// and '<i8' (converted to double), 1-D or 2-D. Throws Error on anything else.
[[nodiscard]] NpyArray parse_npy(const std::string& bytes, const std::string& name);

/// The header block (magic through the padded dict) of a version 1.0 '<f8' array.
[[nodiscard]] std::string npy_header(std::size_t rows, std::size_t cols, bool fortran_order,
                                     bool one_dimensional = false);

}  // namespace sift::io
