// SPDX-License-Identifier: GPL-2.0-or-later
// Audio through libsndfile: WAV, FLAC, AIFF, RF64, OGG/Vorbis and whatever else the installed
// libsndfile reads. Integer PCM is scaled to [-1, 1) (libsndfile's normalisation); float data
// is returned as stored. Files are read in blocks of 64 Ki frames.
#include <fmt/core.h>
#include <sndfile.h>

#include <cmath>
#include <memory>
#include <string_view>
#include <utility>

#include "core/errors.hpp"
#include "io/paths.hpp"
#include "io/signal.hpp"

namespace sift::cli {
namespace {

struct SndfileCloser {
  void operator()(SNDFILE* f) const noexcept { sf_close(f); }
};
using SndfilePtr = std::unique_ptr<SNDFILE, SndfileCloser>;

std::string format_name(int format) {
  SF_FORMAT_INFO major{};
  major.format = format & SF_FORMAT_TYPEMASK;
  SF_FORMAT_INFO sub{};
  sub.format = format & SF_FORMAT_SUBMASK;
  std::string name = "audio";
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &major, sizeof major) == 0 && major.name) {
    name = major.name;
  }
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &sub, sizeof sub) == 0 && sub.name) {
    name += fmt::format(", {}", sub.name);
  }
  return name;
}

void check_truncation(SNDFILE* file, const std::string& path, std::size_t frames_read) {
  std::string log(1 << 14, '\0');
  sf_command(file, SFC_GET_LOG_INFO, log.data(), static_cast<int>(log.size()));
  std::string_view rest(log.c_str());
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    const std::string_view line = rest.substr(0, eol);
    rest = eol == std::string_view::npos ? std::string_view{} : rest.substr(eol + 1);
    const bool container =
        line.rfind("RIFF", 0) == 0 || line.rfind("FORM", 0) == 0 || line.rfind("RF64", 0) == 0;
    if (!container && line.find("(should be") != std::string_view::npos) {
      throw InputError(
          fmt::format("{}: truncated: the audio data is shorter than the header "
                      "says ({} frames present; libsndfile: '{}')",
                      path, frames_read, std::string(line)));
    }
  }
}

}  // namespace

Signal read_audio(const std::string& path, const ReadOptions& opts) {
  check_readable(path);
  SF_INFO info{};
  SndfilePtr file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) {
    throw InputError(fmt::format("{}: not a readable audio file ({})", path, sf_strerror(nullptr)));
  }
  if (info.channels <= 0 || info.samplerate <= 0) {
    throw InputError(
        fmt::format("{}: header gives {} channels at {} Hz", path, info.channels, info.samplerate));
  }
  if (info.frames <= 0) throw InputError(fmt::format("{}: no audio frames", path));
  if (opts.sample_rate && std::abs(*opts.sample_rate - info.samplerate) > 1e-9 * info.samplerate) {
    throw InputError(fmt::format("{}: --fs {} Hz disagrees with the file's {} Hz; drop --fs", path,
                                 *opts.sample_rate, info.samplerate));
  }

  const auto channels = static_cast<std::size_t>(info.channels);
  const auto frames = static_cast<std::size_t>(info.frames);
  Signal s;
  s.path = path;
  s.format = format_name(info.format);
  s.sample_rate = static_cast<double>(info.samplerate);
  s.channels.assign(channels, {});
  for (auto& c : s.channels) c.reserve(frames);
  for (std::size_t c = 0; c < channels; ++c) s.channel_names.push_back(fmt::format("ch{}", c + 1));

  constexpr std::size_t kBlock = 1 << 16;
  std::vector<double> block(kBlock * channels);
  std::size_t total = 0;
  while (true) {
    const sf_count_t got =
        sf_readf_double(file.get(), block.data(), static_cast<sf_count_t>(kBlock));
    if (got <= 0) break;
    const auto n = static_cast<std::size_t>(got);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < channels; ++c) s.channels[c].push_back(block[i * channels + c]);
    }
    total += n;
  }
  if (sf_error(file.get()) != SF_ERR_NO_ERROR) {
    throw InputError(
        fmt::format("{}: read failed after {} frames: {}", path, total, sf_strerror(file.get())));
  }
  if (total < frames) {
    throw InputError(
        fmt::format("{}: truncated: the header promises {} frames, only {} are "
                    "present",
                    path, frames, total));
  }
  // A data chunk that runs past the end of the file: libsndfile shortens `frames` to what is
  // there and notes "data : N (should be M)" in its log. Container sizes (RIFF/FORM/RF64) are
  // often wrong in harmless ways and are not held against the file; audio chunks are.
  check_truncation(file.get(), path, total);
  static constexpr std::pair<int, const char*> kStrings[] = {
      {SF_STR_TITLE, "title"},       {SF_STR_COMMENT, "comment"}, {SF_STR_ARTIST, "artist"},
      {SF_STR_SOFTWARE, "software"}, {SF_STR_DATE, "date"},       {SF_STR_COPYRIGHT, "copyright"},
      {SF_STR_ALBUM, "album"},       {SF_STR_LICENSE, "license"}, {SF_STR_GENRE, "genre"}};
  for (const auto& [id, key] : kStrings) {
    if (const char* v = sf_get_string(file.get(), id); v != nullptr && *v != '\0') {
      s.metadata[key] = v;
    }
  }
  return s;
}

}  // namespace sift::cli
