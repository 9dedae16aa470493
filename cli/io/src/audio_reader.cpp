// SPDX-License-Identifier: GPL-2.0-or-later
// Audio through libsndfile: WAV, FLAC, AIFF, RF64, OGG/Vorbis and whatever else the installed
// libsndfile reads. Integer PCM is scaled to [-1, 1) (libsndfile's normalisation); float data
// is returned as stored. Files are read in blocks of at most 256 Ki samples (2 MB).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include "sift/io/channel_reader.hpp"
#include "sift/io/error.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/paths.hpp"
#include "sift/io/quote.hpp"
#include "sift/io/signal.hpp"
#include "sndfile_api.hpp"

namespace sift::io {
namespace {

struct SndfileCloser {
  void operator()(SNDFILE* f) const noexcept { detail::sndfile().close(f); }
};
using SndfilePtr = std::unique_ptr<SNDFILE, SndfileCloser>;

std::string format_name(int format) {
  SF_FORMAT_INFO major{};
  major.format = format & SF_FORMAT_TYPEMASK;
  SF_FORMAT_INFO sub{};
  sub.format = format & SF_FORMAT_SUBMASK;
  std::string name = "audio";
  if (detail::sndfile().command(nullptr, SFC_GET_FORMAT_INFO, &major, sizeof major) == 0 &&
      major.name) {
    name = major.name;
  }
  if (detail::sndfile().command(nullptr, SFC_GET_FORMAT_INFO, &sub, sizeof sub) == 0 && sub.name) {
    name += fmt::format(", {}", sub.name);
  }
  return name;
}

void check_truncation(SNDFILE* file, const std::string& path, std::size_t frames_read) {
  std::string log(1 << 14, '\0');
  detail::sndfile().command(file, SFC_GET_LOG_INFO, log.data(), static_cast<int>(log.size()));
  std::string_view rest(log.c_str());
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    const std::string_view line = rest.substr(0, eol);
    rest = eol == std::string_view::npos ? std::string_view{} : rest.substr(eol + 1);
    const bool container =
        line.rfind("RIFF", 0) == 0 || line.rfind("FORM", 0) == 0 || line.rfind("RF64", 0) == 0;
    if (!container && line.find("(should be") != std::string_view::npos) {
      throw Error(
          fmt::format("{}: truncated: the audio data is shorter than the header "
                      "says ({} frames present; libsndfile: {})",
                      printable(path), frames_read, io::quoted(line)));
    }
  }
}

}  // namespace

namespace {

/// Bytes per stored sample of the uncompressed formats (whose sample count the file size
/// bounds), 0 for compressed or unknown ones (FLAC, whose subtype PCM_24 names the decoded
/// width, Vorbis, ADPCM, ...).
std::size_t stored_sample_bytes(int format) {
  switch (format & SF_FORMAT_TYPEMASK) {
    case SF_FORMAT_WAV:
    case SF_FORMAT_WAVEX:
    case SF_FORMAT_AIFF:
    case SF_FORMAT_AU:
    case SF_FORMAT_RAW:
    case SF_FORMAT_W64:
    case SF_FORMAT_RF64:
    case SF_FORMAT_CAF:
    case SF_FORMAT_IRCAM:
    case SF_FORMAT_NIST:
      break;
    default:
      return 0;
  }
  switch (format & SF_FORMAT_SUBMASK) {
    case SF_FORMAT_PCM_S8:
    case SF_FORMAT_PCM_U8:
    case SF_FORMAT_ULAW:
    case SF_FORMAT_ALAW:
      return 1;
    case SF_FORMAT_PCM_16:
      return 2;
    case SF_FORMAT_PCM_24:
      return 3;
    case SF_FORMAT_PCM_32:
    case SF_FORMAT_FLOAT:
      return 4;
    case SF_FORMAT_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

/// The header's channels, rate and frames against what Sift handles, --fs and (for uncompressed
/// samples) the file's size; Error otherwise.
void check_header(const SF_INFO& info, const std::string& where, std::uint64_t file_bytes,
                  const ReadOptions& opts) {
  if (info.channels <= 0 || info.samplerate <= 0) {
    throw Error(fmt::format("{}: header gives {} channels at {} Hz", where, info.channels,
                            info.samplerate));
  }
  if (info.frames <= 0) throw Error(fmt::format("{}: no audio frames", where));
  if (opts.sample_rate && std::abs(*opts.sample_rate - info.samplerate) > 1e-9 * info.samplerate) {
    throw Error(fmt::format("{}: --fs {} Hz disagrees with the file's {} Hz; drop --fs", where,
                            *opts.sample_rate, info.samplerate));
  }
  const auto channels = static_cast<std::size_t>(info.channels);
  const auto frames = static_cast<std::size_t>(info.frames);
  if (channels > 4096) {
    throw Error(fmt::format("{}: {} channels is more than Sift handles", where, channels));
  }
  // What the header claims against what the file can hold, before any allocation.
  // Uncompressed samples take a known number of bytes each; compressed ones (FLAC, Vorbis) have
  // no useful bound.
  const double samples = static_cast<double>(frames) * static_cast<double>(channels);
  const std::size_t stored = stored_sample_bytes(info.format);
  if (stored > 0 && samples * static_cast<double>(stored) > static_cast<double>(file_bytes)) {
    throw Error(fmt::format(
        "{}: the header claims {} frames of {} channel{} ({:.0f} bytes of samples), more than "
        "the file's {} bytes hold; the file is truncated or its header is corrupt",
        where, frames, channels, channels == 1 ? "" : "s", samples * static_cast<double>(stored),
        file_bytes));
  }
}

/// Everything after sf_open: shared by the file and the in-memory readers. `file_bytes` is
/// the size of the file (or image), the bound on what it can hold.
Signal read_opened(SNDFILE* file, const SF_INFO& info, const std::string& path,
                   std::uint64_t file_bytes, const ReadOptions& opts) {
  const std::string where = printable(path);
  check_header(info, where, file_bytes, opts);
  const auto channels = static_cast<std::size_t>(info.channels);
  const auto frames = static_cast<std::size_t>(info.frames);
  // Only the memory limit bounds compressed samples (check_header), so memory is reserved only
  // as fast as samples are actually decoded.
  const double samples = static_cast<double>(frames) * static_cast<double>(channels);
  const std::size_t stored = stored_sample_bytes(info.format);
  check_memory(8.0 * samples, where, "the samples are decoded as 8-byte numbers");
  Signal s;
  s.path = path;
  s.format = format_name(info.format);
  s.sample_rate = static_cast<double>(info.samplerate);
  s.channels.assign(channels, {});
  for (std::size_t c = 0; c < channels; ++c) s.channel_names.push_back(fmt::format("ch{}", c + 1));

  // Read in blocks of at most kBlockSamples samples (2 MB of doubles, whatever the channel
  // count). Reserve what the header claims when the file size has bounded it; otherwise only
  // what one byte per sample of the file could hold, and let the vectors grow as data comes.
  constexpr std::size_t kBlockSamples = std::size_t{1} << 18;
  const std::size_t block_frames = std::max<std::size_t>(1, kBlockSamples / channels);
  const std::size_t reserve =
      stored > 0 ? frames
                 : std::min<std::size_t>(
                       frames, std::max<std::size_t>(
                                   block_frames, static_cast<std::size_t>(file_bytes) / channels));
  for (auto& c : s.channels) c.reserve(reserve);
  std::vector<double> block(block_frames * channels);
  std::size_t total = 0;
  while (true) {
    const sf_count_t got =
        detail::sndfile().readf_double(file, block.data(), static_cast<sf_count_t>(block_frames));
    if (got <= 0) break;
    const auto n = static_cast<std::size_t>(got);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < channels; ++c) s.channels[c].push_back(block[i * channels + c]);
    }
    total += n;
  }
  if (detail::sndfile().error(file) != SF_ERR_NO_ERROR) {
    throw Error(fmt::format("{}: read failed after {} frames: {}", where, total,
                            printable(detail::sndfile().strerror(file))));
  }
  if (total < frames) {
    throw Error(
        fmt::format("{}: truncated: the header promises {} frames, only {} are "
                    "present",
                    where, frames, total));
  }
  // A data chunk that runs past the end of the file: libsndfile shortens `frames` to what is
  // there and notes "data : N (should be M)" in its log. Container sizes (RIFF/FORM/RF64) are
  // often wrong in harmless ways and are not held against the file; audio chunks are.
  check_truncation(file, path, total);
  static constexpr std::pair<int, const char*> kStrings[] = {
      {SF_STR_TITLE, "title"},       {SF_STR_COMMENT, "comment"}, {SF_STR_ARTIST, "artist"},
      {SF_STR_SOFTWARE, "software"}, {SF_STR_DATE, "date"},       {SF_STR_COPYRIGHT, "copyright"},
      {SF_STR_ALBUM, "album"},       {SF_STR_LICENSE, "license"}, {SF_STR_GENRE, "genre"}};
  for (const auto& [id, key] : kStrings) {
    // Kept printable (io::printable): metadata is printed (sift info) and written to JSON.
    if (const char* v = detail::sndfile().get_string(file, id); v != nullptr && *v != '\0') {
      s.metadata[key] = printable(v);
    }
  }
  return s;
}

/// libsndfile virtual I/O over a byte string.
struct MemoryFile {
  const std::string* bytes;
  sf_count_t pos = 0;
};

sf_count_t mem_length(void* user) {
  return static_cast<sf_count_t>(static_cast<MemoryFile*>(user)->bytes->size());
}
sf_count_t mem_seek(sf_count_t offset, int whence, void* user) {
  auto* m = static_cast<MemoryFile*>(user);
  const auto size = static_cast<sf_count_t>(m->bytes->size());
  sf_count_t target = offset;
  if (whence == SEEK_CUR) target = m->pos + offset;
  if (whence == SEEK_END) target = size + offset;
  if (target < 0 || target > size) return -1;
  m->pos = target;
  return m->pos;
}
sf_count_t mem_read(void* ptr, sf_count_t count, void* user) {
  auto* m = static_cast<MemoryFile*>(user);
  const auto size = static_cast<sf_count_t>(m->bytes->size());
  const sf_count_t n = std::max<sf_count_t>(0, std::min(count, size - m->pos));
  std::memcpy(ptr, m->bytes->data() + m->pos, static_cast<std::size_t>(n));
  m->pos += n;
  return n;
}
sf_count_t mem_write(const void*, sf_count_t, void*) { return 0; }
sf_count_t mem_tell(void* user) { return static_cast<MemoryFile*>(user)->pos; }

/// Walks the chunks of a RIFF/WAVE image before libsndfile sees it. Debian's libsndfile 1.2.0
/// hangs on a WAVE whose LIST chunk holds sub-chunks claiming more bytes than the LIST has
/// (found by fuzz_audio; tests/fuzz/corpus/audio/regression-list-chunk-hang.wav), so such
/// files, and chunks other than `data` that run past the end, are refused here. A `data`
/// chunk that runs past the end is left to the truncation check after reading. Other formats
/// pass through unchanged. `read_at(offset, buffer, n)` returns false past the end.
template <typename ReadAt>
void check_riff_chunks(ReadAt&& read_at, std::uint64_t size, const std::string& name) {
  unsigned char h[12];
  if (size < 12 || !read_at(0, h, 12)) return;
  if (std::memcmp(h, "RIFF", 4) != 0 || std::memcmp(h + 8, "WAVE", 4) != 0) return;
  auto le32 = [](const unsigned char* p) {
    return static_cast<std::uint64_t>(p[0]) | (static_cast<std::uint64_t>(p[1]) << 8) |
           (static_cast<std::uint64_t>(p[2]) << 16) | (static_cast<std::uint64_t>(p[3]) << 24);
  };
  auto bad = [&](const std::string& why) {
    return Error(fmt::format("{}: malformed WAV: {}", printable(name), why));
  };
  std::uint64_t pos = 12;
  for (int chunks = 0; pos + 8 <= size; ++chunks) {
    if (chunks > 100000) throw bad("more than 100000 chunks");
    unsigned char c[8];
    if (!read_at(pos, c, 8)) return;
    const std::string id(reinterpret_cast<const char*>(c), 4);
    const std::uint64_t len = le32(c + 4);
    const std::uint64_t body = pos + 8;
    if (id == "data") return;  // audio follows; its length is checked after reading
    if (len > size - body) {
      throw bad(
          fmt::format("chunk {} claims {} bytes, {} remain", io::quoted(id), len, size - body));
    }
    if (id == "LIST" && len >= 4) {
      const std::uint64_t end = body + len;
      for (std::uint64_t sub = body + 4; sub + 8 <= end;) {
        unsigned char sh[8];
        if (!read_at(sub, sh, 8)) return;
        const std::uint64_t sublen = le32(sh + 4);
        if (sublen > end - (sub + 8)) {
          throw bad(fmt::format("LIST sub-chunk claims {} bytes, {} remain in the LIST", sublen,
                                end - (sub + 8)));
        }
        sub += 8 + sublen + (sublen & 1);
      }
    }
    pos = body + len + (len & 1);
  }
}

/// An audio file opened by libsndfile once its RIFF chunks have been checked.
struct OpenedFile {
  SndfilePtr file;
  SF_INFO info{};
  std::uint64_t size = 0;
};
OpenedFile open_file(const std::string& path) {
  OpenedFile o;
  o.size = check_readable(path);
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open", printable(path)));
    check_riff_chunks(
        [&](std::uint64_t off, unsigned char* buf, std::size_t n) {
          in.clear();
          in.seekg(static_cast<std::streamoff>(off));
          in.read(reinterpret_cast<char*>(buf), static_cast<std::streamsize>(n));
          return in.gcount() == static_cast<std::streamsize>(n);
        },
        o.size, path);
  }
  o.file.reset(detail::sndfile().open(path.c_str(), SFM_READ, &o.info));
  if (!o.file) {
    throw Error(fmt::format("{}: not a readable audio file ({})", printable(path),
                            printable(detail::sndfile().strerror(nullptr))));
  }
  return o;
}

}  // namespace

Signal read_audio(const std::string& path, const ReadOptions& opts) {
  OpenedFile o = open_file(path);
  return read_opened(o.file.get(), o.info, path, o.size, opts);
}

Signal parse_audio(const std::string& bytes, const std::string& name, const ReadOptions& opts) {
  check_riff_chunks(
      [&](std::uint64_t off, unsigned char* buf, std::size_t n) {
        if (off > bytes.size() || n > bytes.size() - off) return false;
        std::memcpy(buf, bytes.data() + off, n);
        return true;
      },
      bytes.size(), name);
  SF_VIRTUAL_IO io{&mem_length, &mem_seek, &mem_read, &mem_write, &mem_tell};
  MemoryFile mem{&bytes};
  SF_INFO info{};
  SndfilePtr file(detail::sndfile().open_virtual(&io, SFM_READ, &info, &mem));
  if (!file) {
    throw Error(fmt::format("{}: not a readable audio file ({})", printable(name),
                            printable(detail::sndfile().strerror(nullptr))));
  }
  return read_opened(file.get(), info, name, bytes.size(), opts);
}

}  // namespace sift::io

namespace sift::io {

ChannelReader::Opened open_audio_channel(const std::string& path, const ReadOptions& opts,
                                         const std::string& channel) {
  const std::string where = printable(path);
  auto opened = std::make_shared<OpenedFile>(open_file(path));
  const SF_INFO& info = opened->info;
  check_header(info, where, opened->size, opts);
  const auto channels = static_cast<std::size_t>(info.channels);
  const auto frames = static_cast<std::size_t>(info.frames);
  Signal names;
  names.path = path;
  for (std::size_t c = 0; c < channels; ++c) {
    names.channel_names.push_back(fmt::format("ch{}", c + 1));
  }
  const std::size_t index = channel_index(names, channel);
  ChannelReader::Opened o;
  o.name = names.channel_names[index];
  o.sample_rate = static_cast<double>(info.samplerate);
  o.frames = frames;
  o.read = [opened, channels, index, where](std::size_t first, std::span<double> out) {
    SNDFILE* f = opened->file.get();
    if (detail::sndfile().seek(f, static_cast<sf_count_t>(first), SEEK_SET) < 0) {
      throw Error(fmt::format("{}: cannot seek to frame {}: {}", where, first,
                              printable(detail::sndfile().strerror(f))));
    }
    constexpr std::size_t kPiece = std::size_t{1} << 16;
    std::vector<double> buf(std::min(out.size(), kPiece) * channels);
    for (std::size_t done = 0; done < out.size();) {
      const std::size_t want = std::min(kPiece, out.size() - done);
      const sf_count_t got =
          detail::sndfile().readf_double(f, buf.data(), static_cast<sf_count_t>(want));
      if (got != static_cast<sf_count_t>(want)) {
        throw Error(
            fmt::format("{}: truncated: frame {} could not be read ({})", where,
                        first + done + static_cast<std::size_t>(std::max<sf_count_t>(got, 0)),
                        printable(detail::sndfile().strerror(f))));
      }
      for (std::size_t i = 0; i < want; ++i) out[done + i] = buf[i * channels + index];
      done += want;
    }
  };
  return o;
}

}  // namespace sift::io
