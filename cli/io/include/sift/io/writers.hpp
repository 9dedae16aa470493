// SPDX-License-Identifier: GPL-2.0-or-later
// Writing results: CSV (with a '#' provenance header), NPY (format 1.0, '<f8'), WAV/FLAC and
// JSON. Every writer goes through AtomicFile: the data lands in a temporary file beside the
// target and is renamed into place only when complete, so a failure never leaves a half file.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sift/io/table.hpp"

namespace sift::io {

/// What produced an output: written as '#' lines at the top of a CSV and as "provenance" in
/// JSON side files.
struct Provenance {
  std::string command_line;                                     ///< argv as typed
  std::vector<std::pair<std::string, std::string>> parameters;  ///< every option and its value
};

/// Sample encodings for audio output.
enum class AudioEncoding { float32, pcm24 };

/// The table writers refuse (std::runtime_error, naming the column and row) ±Inf, and NaN
/// unless the table says NaN means "no value" (Table::nan_is_missing).
/// CSV: '#'-prefixed provenance lines, a header row of names, then the rows. Numbers are
/// written with 17 significant digits (round-trip exact).
void write_csv(const std::string& path, const TableView& t, const Provenance& p);
/// NPY 1.0 of a rows x cols matrix, little-endian '<f8'; refuses (std::runtime_error) ±Inf,
/// and NaN unless `nan_is_missing`. Eigen matrices are column-major, so
/// they are written with fortran_order True and no copy.
void write_npy(const std::string& path, const Eigen::MatrixXd& m, bool nan_is_missing = false);
/// The same for a row-major matrix (a spectrogram's frames x bins), written with fortran_order
/// False and no copy.
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
void write_npy(const std::string& path, const RowMatrixXd& m, bool nan_is_missing = false);
/// A Table as an NPY matrix (rows x columns) plus `<path>.json` holding the column names,
/// the sample rate (when > 0) and the provenance. `read_npy` reads both back.
/// The columns are written one after the other, straight from where they are (fortran_order
/// True): nothing is copied.
void write_npy_table(const std::string& path, const TableView& t, const Provenance& p,
                     double sample_rate = 0.0);
/// True for the extensions write_audio takes: .wav .flac .aiff/.aif .rf64 .ogg.
[[nodiscard]] bool is_audio_extension(const std::string& ext);

/// Audio by extension: WAV, AIFF, RF64 (float32 or pcm24), FLAC (pcm24 only), OGG Vorbis
/// (lossy; `enc` ignored). The channels are written as given.
/// Samples are written as they are: they must lie in [-1, 1] for PCM (else Error), so
/// callers scale first and record the scale in the metadata comment.
void write_audio(const std::string& path, const std::vector<std::span<const double>>& channels,
                 double sample_rate, AudioEncoding enc, const std::string& comment = {});

/// Pretty-printed JSON.
void write_json(const std::string& path, const nlohmann::json& j);
/// Chooses by extension: .csv, .npy (+ .json side file), audio (time column dropped, float32
/// where the container allows it, else PCM_24; `sample_rate` must be given), .json.
void write_table(const std::string& path, const TableView& t, const Provenance& p,
                 double sample_rate = 0.0);

/// The provenance as JSON: {"command", "parameters": {...}, "sift_version"}.
[[nodiscard]] nlohmann::json to_json(const Provenance& p);

/// Checks that PATH can be written (its folder exists and is writable), before long work
/// starts. Throws Error naming the path.
void check_writable(const std::string& path);

}  // namespace sift::io
