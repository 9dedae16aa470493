// SPDX-License-Identifier: GPL-2.0-or-later
// Small types shared by fft and hht: the row-major matrix of every time-frequency map and a band
// of frequencies.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string_view>

namespace sift::fft {

/// Row-major matrix: row r is contiguous (one STFT frame or Hilbert-spectrum time step: the
/// natural CSV row). Time-frequency maps are frames (time) x bins (frequency).
template <typename T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A band of frequencies [fmin, fmax], Hz, both edges included. The default is every
/// frequency; fmax = inf means no upper limit.
struct Band {
  double fmin = 0.0;                                      ///< [0, inf)
  double fmax = std::numeric_limits<double>::infinity();  ///< (fmin, inf]
  /// Throws std::invalid_argument("<where>: band.fmin = <value> not in [0, inf)") or
  /// ("<where>: band.fmax = <value> not in (fmin = <fmin>, inf]").
  void validate(std::string_view where) const;
};

}  // namespace sift::fft
