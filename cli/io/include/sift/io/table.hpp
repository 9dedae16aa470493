// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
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

/// Named columns of equal length that live elsewhere (a decomposition's IMFs, a Table): what the
/// writers take, so that a result is written from where it was computed, never copied into a
/// Table first. A Table converts to its view.
struct TableView {
  std::vector<std::string> names;
  std::vector<std::span<const double>> columns;
  bool nan_is_missing = false;  ///< as Table::nan_is_missing

  TableView() = default;
  TableView(std::vector<std::string> n, std::vector<std::span<const double>> c,
            bool nan_missing = false)
      : names(std::move(n)), columns(std::move(c)), nan_is_missing(nan_missing) {}
  TableView(const Table& t)  // NOLINT(google-explicit-constructor): a Table is a TableView
      : names(t.names),
        columns(t.columns.begin(), t.columns.end()),
        nan_is_missing(t.nan_is_missing) {}
  [[nodiscard]] std::size_t rows() const noexcept {
    return columns.empty() ? 0 : columns.front().size();
  }
};

}  // namespace sift::io
