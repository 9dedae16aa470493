// SPDX-License-Identifier: GPL-2.0-or-later
// One channel of a signal file read in pieces, for the block-wise analyses of long recordings:
// audio through libsndfile (seeking to each piece), a 1-D or 2-D NPY from its data (no time_s
// column); any other input (CSV, an NPY with a time column) is read whole by read_signal and
// only the chosen channel is kept. The same checks as read_signal apply: the --fs rules when the
// file is opened, finiteness and magnitude on each piece as it is read.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sift/io/signal.hpp"

namespace sift::io {

class ChannelReader {
 public:
  /// Opens `channel` (as select_channel names it) of `path`; Error as read_signal and
  /// select_channel would give.
  ChannelReader(const std::string& path, const ReadOptions& opts, const std::string& channel);

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] double sample_rate() const noexcept { return sample_rate_; }
  [[nodiscard]] std::optional<double> start_time() const noexcept { return start_time_; }
  [[nodiscard]] std::size_t size() const noexcept { return frames_; }
  /// Whether pieces come from the file (false: the channel is held in memory).
  [[nodiscard]] bool streamed() const noexcept { return streamed_; }
  /// Samples [first, first + out.size()) (within size()); Error when the file fails, or holds
  /// a NaN/Inf (unless allowed) or a sample beyond kMaxSampleMagnitude there.
  void read(std::size_t first, std::span<double> out);
  /// The channel held in memory (not streamed() only), moved out: the reader is spent.
  [[nodiscard]] Channel take();

  /// How a streamed format reads a piece (set by the readers).
  using Piece = std::function<void(std::size_t first, std::span<double> out)>;
  struct Opened {
    std::string name;
    double sample_rate = 0.0;
    std::size_t frames = 0;
    Piece read;
  };

 private:
  std::string path_, name_;
  double sample_rate_ = 0.0;
  std::optional<double> start_time_;
  std::size_t frames_ = 0;
  bool streamed_ = false;
  bool allow_nonfinite_ = false;
  Piece read_;
  std::vector<double> held_;  // the channel, when not streamed
};

/// The audio file's channel, read piece by piece (audio_reader.cpp).
[[nodiscard]] ChannelReader::Opened open_audio_channel(const std::string& path,
                                                       const ReadOptions& opts,
                                                       const std::string& channel);

}  // namespace sift::io
