// SPDX-License-Identifier: GPL-2.0-or-later
// Reading signals: audio files through libsndfile (WAV, FLAC, AIFF, RF64, OGG, ...), CSV text
// and NPY arrays. Every failure throws sift::io::Error with a one-line message that names
// the file and the problem.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sift/io/table.hpp"

namespace sift::io {

/// A multi-channel signal as read from a file: double samples, channel-major.
struct Signal {
  std::string path;                             ///< where it came from
  std::string format;                           ///< e.g. "WAV (PCM_16)", "FLAC (PCM_24)", "CSV"
  double sample_rate = 0.0;                     ///< Hz, > 0
  std::vector<std::string> channel_names;       ///< "ch1", ... for audio; header names for CSV
  std::vector<std::vector<double>> channels;    ///< channels[c][i]: sample i of channel c
  std::map<std::string, std::string> metadata;  ///< title, comment, artist, ... (audio strings)
  std::optional<double> start_time;             ///< time of the first sample (CSV time column)

  [[nodiscard]] std::size_t frames() const noexcept {
    return channels.empty() ? 0 : channels.front().size();
  }
};

struct ReadOptions {
  /// --fs: required for a CSV without a time column; for any other input it must agree with
  /// the rate the file states (to 1e-9 relative), or the read fails.
  std::optional<double> sample_rate;
  /// Keep NaN/Inf samples instead of refusing the file.
  bool allow_nonfinite = false;
};

/// Reads PATH, choosing the reader by extension (.csv/.txt/.tsv -> CSV, .npy -> NPY, anything
/// else -> libsndfile, which also recognises files by content).
[[nodiscard]] Signal read_signal(const std::string& path, const ReadOptions& opts = {});
[[nodiscard]] Signal read_audio(const std::string& path, const ReadOptions& opts = {});
/// Audio from memory through libsndfile's virtual I/O (the fuzzer's entry point).
[[nodiscard]] Signal parse_audio(const std::string& bytes, const std::string& name,
                                 const ReadOptions& opts = {});
[[nodiscard]] Signal read_csv(const std::string& path, const ReadOptions& opts = {});
/// CSV from memory (the fuzzer's entry point); `name` is used in messages.
[[nodiscard]] Signal parse_csv(const std::string& text, const std::string& name,
                               const ReadOptions& opts = {});
/// A table of named columns as stored, with no time-axis rules (for `sift plot` of saved
/// results, whose x column need not be uniform): CSV by the same cell rules as read_csv, NPY
/// with the column names of its side file.
[[nodiscard]] Table read_table(const std::string& path);
[[nodiscard]] Table parse_csv_table(const std::string& text, const std::string& name);
/// read_text_file + parse_csv_table, with the CSV reader's memory estimate.
[[nodiscard]] Table read_csv_table(const std::string& path);
/// The whole file as bytes; Error when it is missing, not a regular file (a folder, a device,
/// a FIFO, a socket), unreadable, empty or larger than io::memory_limit().
[[nodiscard]] std::string read_text_file(const std::string& path);

/// A 1-D or 2-D `<f8` NPY array: 1-D is one channel, 2-D is samples x channels.
[[nodiscard]] Signal read_npy(const std::string& path, const ReadOptions& opts = {});

/// One channel of a signal, ready for analysis.
struct Channel {
  std::string path;
  std::string name;
  double sample_rate = 0.0;
  std::vector<double> samples;
  std::optional<double> start_time;
};

/// Picks a channel by 1-based index ("2") or by name ("accel_J2"); empty means the only
/// channel, or the first when there are several. Throws Error when it does not exist.
[[nodiscard]] Channel select_channel(const Signal& s, const std::string& which);
/// The 0-based index of the channel select_channel picks (only s.path and s.channel_names are
/// read); Error when it does not exist.
[[nodiscard]] std::size_t channel_index(const Signal& s, const std::string& which);

/// Throws Error if any sample is NaN or Inf, giving their count and the first index.
void check_finite(const Signal& s);

/// The largest sample magnitude Sift accepts: squares (1e200) and sums of squares of any
/// realistic length stay far from the double range (1.8e308), so energies, RMS, spectra and
/// the EMD's envelopes cannot overflow to Inf/NaN.
inline constexpr double kMaxSampleMagnitude = 1e100;

/// Throws Error if any finite sample has |x| > kMaxSampleMagnitude: "PATH: samples reach
/// 1e+300 (first at sample N, channel K); Sift accepts |x| <= 1e+100 ...; rescale the data".
/// NaN and Inf are left to check_finite. read_signal applies it to every read, with or without
/// --allow-nonfinite.
void check_magnitude(const Signal& s);

}  // namespace sift::io
