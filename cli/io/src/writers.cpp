// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/writers.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "sift/io/atomic_file.hpp"
#include "sift/io/error.hpp"
#include "sift/io/npy.hpp"
#include "sift/io/paths.hpp"
#include "sift/version.hpp"
#include "sndfile_api.hpp"

namespace sift::io {
namespace {

/// Whether none of p[0..n) is ±Inf, nor NaN unless `nan_ok`. Branch-free so that it vectorises
/// (a 1e6-sample STFT's 15 MB took 13 ms through Eigen's allFinite, 14 % of the command).
bool all_allowed(const double* p, std::size_t n, bool nan_ok) noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kMax = std::numeric_limits<double>::max();
  bool bad = false;
  if (nan_ok) {
    for (std::size_t i = 0; i < n; ++i) bad |= std::abs(p[i]) == kInf;
  } else {
    for (std::size_t i = 0; i < n; ++i) bad |= !(std::abs(p[i]) <= kMax);
  }
  return !bad;
}

void check_table(const TableView& t, const std::string& path) {
  if (t.names.size() != t.columns.size()) {
    throw std::logic_error(fmt::format("{}: table has {} names for {} columns", path,
                                       t.names.size(), t.columns.size()));
  }
  for (std::size_t k = 0; k < t.columns.size(); ++k) {
    const auto& c = t.columns[k];
    if (c.size() != t.rows()) {
      throw std::logic_error(fmt::format("{}: table columns differ in length", path));
    }
    if (all_allowed(c.data(), c.size(), t.nan_is_missing)) continue;
    const auto bad = std::find_if(c.begin(), c.end(), [&](double v) {
      return std::isinf(v) || (std::isnan(v) && !t.nan_is_missing);
    });
    if (bad != c.end()) {
      throw std::runtime_error(fmt::format(
          "{}: the result holds {} (column '{}', row {}): the computation overflowed or "
          "failed; nothing was written",
          path, *bad, t.names[k], bad - c.begin() + 1));
    }
  }
}

nlohmann::json provenance_json(const Provenance& p) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : p.parameters) params[k] = v;
  return {
      {"command", p.command_line}, {"parameters", params}, {"sift_version", SIFT_VERSION_STRING}};
}

void write_bytes(AtomicFile& f, const char* data, std::size_t n) {
  f.stream().write(data, static_cast<std::streamsize>(n));
}

}  // namespace

void check_writable(const std::string& path) { check_output_folder(path); }

bool is_audio_extension(const std::string& ext) {
  return ext == ".wav" || ext == ".flac" || ext == ".aiff" || ext == ".aif" || ext == ".rf64" ||
         ext == ".ogg";
}

void write_csv(const std::string& path, const TableView& t, const Provenance& p) {
  check_table(t, path);
  AtomicFile f(path);
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "# sift {}\n", SIFT_VERSION_STRING);
  if (!p.command_line.empty()) {
    fmt::format_to(std::back_inserter(buf), "# command: {}\n", p.command_line);
  }
  for (const auto& [k, v] : p.parameters) {
    fmt::format_to(std::back_inserter(buf), "# {} = {}\n", k, v);
  }
  for (std::size_t c = 0; c < t.names.size(); ++c) {
    fmt::format_to(std::back_inserter(buf), "{}{}", c ? "," : "", t.names[c]);
  }
  buf.push_back('\n');
  const std::size_t rows = t.rows();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      if (c) buf.push_back(',');
      fmt::format_to(std::back_inserter(buf), "{:.17g}", t.columns[c][r]);
    }
    buf.push_back('\n');
    if (buf.size() > (1u << 20)) {
      write_bytes(f, buf.data(), buf.size());
      buf.clear();
    }
  }
  write_bytes(f, buf.data(), buf.size());
  f.commit();
}

namespace {

void write_npy_to(AtomicFile& f, const double* data, std::size_t rows, std::size_t cols,
                  bool fortran_order) {
  static_assert(std::endian::native == std::endian::little,
                "NPY writer assumes a little-endian host ('<f8')");
  const std::string header = npy_header(rows, cols, fortran_order);
  write_bytes(f, header.data(), header.size());
  write_bytes(f, reinterpret_cast<const char*>(data), rows * cols * sizeof(double));
}

}  // namespace

namespace {

template <typename Matrix>
void write_npy_matrix(const std::string& path, const Matrix& m, bool nan_is_missing,
                      bool fortran_order) {
  if (!all_allowed(m.data(), static_cast<std::size_t>(m.size()), nan_is_missing)) {
    throw std::runtime_error(fmt::format(
        "{}: the result holds non-finite numbers: the computation overflowed or failed; "
        "nothing was written",
        path));
  }
  AtomicFile f(path);
  write_npy_to(f, m.data(), static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols()),
               fortran_order);
  f.commit();
}

}  // namespace

void write_npy(const std::string& path, const Eigen::MatrixXd& m, bool nan_is_missing) {
  write_npy_matrix(path, m, nan_is_missing, /*fortran_order=*/true);
}

void write_npy(const std::string& path, const RowMatrixXd& m, bool nan_is_missing) {
  write_npy_matrix(path, m, nan_is_missing, /*fortran_order=*/false);
}

void write_npy_table(const std::string& path, const TableView& t, const Provenance& p,
                     double sample_rate) {
  check_table(t, path);
  const std::size_t rows = t.rows();
  const std::size_t cols = t.columns.size();
  nlohmann::json side = {
      {"columns", t.names}, {"shape", {rows, cols}}, {"provenance", provenance_json(p)}};
  if (sample_rate > 0.0) side["sample_rate"] = sample_rate;
  // Both files are written to temporaries first and renamed only when both are complete.
  AtomicFile npy(path);
  AtomicFile json(path + ".json");
  // Column-major data (fortran_order True): each column is contiguous in the file, so each is
  // written from where it lies.
  const std::string header = npy_header(rows, cols, true);
  write_bytes(npy, header.data(), header.size());
  for (const auto& c : t.columns) {
    write_bytes(npy, reinterpret_cast<const char*>(c.data()), c.size() * sizeof(double));
  }
  const std::string text = side.dump(2) + "\n";
  write_bytes(json, text.data(), text.size());
  json.commit();
  npy.commit();
}

void write_audio(const std::string& path, const std::vector<std::span<const double>>& channels,
                 double sample_rate, AudioEncoding enc, const std::string& comment) {
  const std::string ext = extension_of(path);
  const int sub = enc == AudioEncoding::float32 ? SF_FORMAT_FLOAT : SF_FORMAT_PCM_24;
  int format = 0;
  if (ext == ".wav") {
    format = SF_FORMAT_WAV | sub;
  } else if (ext == ".aiff" || ext == ".aif") {
    format = SF_FORMAT_AIFF | sub;
  } else if (ext == ".rf64") {
    format = SF_FORMAT_RF64 | sub;
  } else if (ext == ".flac") {
    if (enc == AudioEncoding::float32) {
      throw Error(fmt::format("{}: FLAC stores integers only; use PCM_24 or a .wav", path));
    }
    format = SF_FORMAT_FLAC | SF_FORMAT_PCM_24;
  } else if (ext == ".ogg") {
    format = SF_FORMAT_OGG | SF_FORMAT_VORBIS;  // lossy: for listening, not for analysis
  } else {
    throw Error(
        fmt::format("{}: audio output must end in .wav, .flac, .aiff, .rf64 or .ogg", path));
  }
  if (channels.empty() || channels.front().empty()) {
    throw Error(fmt::format("{}: nothing to write", path));
  }
  if (!(sample_rate >= 1.0) || sample_rate > 2.0e9) {
    throw Error(
        fmt::format("{}: sample rate {} Hz cannot be stored in an audio file", path, sample_rate));
  }
  const std::size_t frames = channels.front().size();
  const bool bounded = enc == AudioEncoding::pcm24 || ext == ".ogg";
  for (const auto& c : channels) {
    if (c.size() != frames) throw std::logic_error("write_audio: channels differ in length");
    for (double v : c) {
      if (!std::isfinite(v) || (bounded && std::abs(v) > 1.0)) {
        throw Error(fmt::format(
            "{}: sample {} does not fit {} (must be finite{}); scale the data or write .npy/.csv",
            path, v, bounded ? "an integer format" : "float32",
            bounded ? " and within [-1, 1]" : ""));
      }
    }
  }
  AtomicFile f(path);
  SF_INFO info{};
  info.samplerate = static_cast<int>(std::lround(sample_rate));
  info.channels = static_cast<int>(channels.size());
  info.format = format;
  if (std::abs(info.samplerate - sample_rate) > 1e-9 * sample_rate) {
    throw Error(
        fmt::format("{}: audio files store whole-Hz sample rates; {} Hz is not one "
                    "(write .npy or .csv instead)",
                    path, sample_rate));
  }
  {
    struct Closer {
      void operator()(SNDFILE* s) const noexcept { detail::sndfile().close(s); }
    };
    std::unique_ptr<SNDFILE, Closer> out(
        detail::sndfile().open(f.temp_path().c_str(), SFM_WRITE, &info));
    if (!out) {
      throw Error(
          fmt::format("{}: cannot write audio: {}", path, detail::sndfile().strerror(nullptr)));
    }
    detail::sndfile().command(out.get(), SFC_SET_CLIPPING, nullptr, SF_TRUE);
    if (!comment.empty()) detail::sndfile().set_string(out.get(), SF_STR_COMMENT, comment.c_str());
    detail::sndfile().set_string(out.get(), SF_STR_SOFTWARE, "sift " SIFT_VERSION_STRING);
    constexpr std::size_t kBlock = 1 << 15;
    const std::size_t nch = channels.size();
    std::vector<double> block(kBlock * nch);
    for (std::size_t start = 0; start < frames; start += kBlock) {
      const std::size_t n = std::min(kBlock, frames - start);
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t c = 0; c < nch; ++c) block[i * nch + c] = channels[c][start + i];
      }
      if (detail::sndfile().writef_double(out.get(), block.data(), static_cast<sf_count_t>(n)) !=
          static_cast<sf_count_t>(n)) {
        throw Error(
            fmt::format("{}: write failed: {}", path, detail::sndfile().strerror(out.get())));
      }
    }
  }  // closed (and flushed) before the rename
  f.commit();
}

void write_json(const std::string& path, const nlohmann::json& j) {
  AtomicFile f(path);
  const std::string text = j.dump(2) + "\n";
  write_bytes(f, text.data(), text.size());
  f.commit();
}

void write_table(const std::string& path, const TableView& t, const Provenance& p,
                 double sample_rate) {
  const std::string ext = extension_of(path);
  if (ext == ".csv") {
    write_csv(path, t, p);
  } else if (ext == ".npy") {
    write_npy_table(path, t, p, sample_rate);
  } else if (is_audio_extension(ext)) {
    std::vector<std::span<const double>> channels;
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      if (t.names[c] != "time_s") channels.push_back(t.columns[c]);
    }
    std::string names;
    for (const auto& n : t.names) {
      if (n != "time_s") names += (names.empty() ? "" : ",") + n;
    }
    // Float where the container allows it (exact for the analysis); FLAC/OGG need integers.
    const bool integer_only = ext == ".flac" || ext == ".ogg";
    write_audio(path, channels, sample_rate,
                integer_only ? AudioEncoding::pcm24 : AudioEncoding::float32,
                "channels: " + names + "; " + p.command_line);
  } else if (ext == ".json") {
    nlohmann::json j = {{"columns", t.names}, {"provenance", provenance_json(p)}};
    nlohmann::json data = nlohmann::json::object();
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      data[t.names[c]] = std::vector<double>(t.columns[c].begin(), t.columns[c].end());
    }
    j["data"] = std::move(data);
    write_json(path, j);
  } else {
    throw Error(fmt::format("{}: unknown output type '{}'; use .csv, .npy, .wav, .flac or .json",
                            path, ext));
  }
}

nlohmann::json to_json(const Provenance& p) { return provenance_json(p); }

}  // namespace sift::io
