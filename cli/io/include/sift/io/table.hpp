// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace sift::io {

/// Named columns of equal length (column-major): the common shape of a time series result.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  [[nodiscard]] std::size_t rows() const noexcept {
    return columns.empty() ? 0 : columns.front().size();
  }
};

}  // namespace sift::io
