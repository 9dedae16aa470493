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
  /// NaN marks "no value here" (a ridge track where no ridge exists, an order outside the
  /// run's speed range). Otherwise the writers refuse NaN, and they always refuse ±Inf: a
  /// result that overflowed is an error (exit 1), never a file.
  bool nan_is_missing = false;
  [[nodiscard]] std::size_t rows() const noexcept {
    return columns.empty() ? 0 : columns.front().size();
  }
};

}  // namespace sift::io
