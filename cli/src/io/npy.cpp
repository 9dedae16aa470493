// SPDX-License-Identifier: GPL-2.0-or-later
#include "io/npy.hpp"

#include <fmt/core.h>

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <regex>

#include "core/errors.hpp"

namespace sift::cli {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicLen = 6;

template <typename T>
T load_le(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  if constexpr (std::endian::native == std::endian::big) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    for (std::size_t i = 0; i < sizeof v / 2; ++i) std::swap(b[i], b[sizeof v - 1 - i]);
  }
  return v;
}

}  // namespace

std::string npy_header(std::size_t rows, std::size_t cols, bool fortran_order,
                       bool one_dimensional) {
  std::string dict = fmt::format(
      "{{'descr': '<f8', 'fortran_order': {}, 'shape': {}, }}", fortran_order ? "True" : "False",
      one_dimensional ? fmt::format("({},)", rows) : fmt::format("({}, {})", rows, cols));
  // magic(6) + version(2) + length(2) + dict + padding + '\n' must be a multiple of 64.
  const std::size_t unpadded = kMagicLen + 2 + 2 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::string out(kMagic, kMagicLen);
  out.push_back('\x01');
  out.push_back('\x00');
  const auto len = static_cast<std::uint16_t>(dict.size());
  out.push_back(static_cast<char>(len & 0xFF));
  out.push_back(static_cast<char>(len >> 8));
  return out + dict;
}

NpyArray parse_npy(const std::string& bytes, const std::string& name) {
  auto fail = [&](const std::string& why) {
    return InputError(fmt::format("{}: not a usable NPY file: {}", name, why));
  };
  if (bytes.size() < kMagicLen + 4 || bytes.compare(0, kMagicLen, kMagic, kMagicLen) != 0) {
    throw fail("missing the \\x93NUMPY magic");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0;
  std::size_t offset = 0;
  if (major == 1) {
    header_len = load_le<std::uint16_t>(bytes.data() + 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw fail("header cut short");
    header_len = load_le<std::uint32_t>(bytes.data() + 8);
    offset = 12;
  } else {
    throw fail(fmt::format("format version {} is not supported", major));
  }
  if (header_len > bytes.size() - offset) throw fail("header cut short");
  const std::string header = bytes.substr(offset, header_len);
  offset += header_len;

  static const std::regex descr_re(R"('descr'\s*:\s*'([<>|=])([fiu])(\d{1,2})')");
  static const std::regex order_re(R"('fortran_order'\s*:\s*(True|False))");
  static const std::regex shape_re(R"('shape'\s*:\s*\(\s*([0-9,\s]*)\))");
  std::smatch m;
  if (!std::regex_search(header, m, descr_re)) throw fail("no 'descr' in the header");
  const char endian = m[1].str()[0];
  const char kind = m[2].str()[0];
  const int width = std::stoi(m[3].str());
  if (endian == '>' && width > 1) throw fail("big-endian data is not supported");
  const bool supported = (kind == 'f' && (width == 4 || width == 8)) ||
                         (kind == 'i' && (width == 2 || width == 4 || width == 8));
  if (!supported) throw fail(fmt::format("dtype '{}{}' is not supported", kind, width));
  NpyArray a;
  if (!std::regex_search(header, m, order_re)) throw fail("no 'fortran_order' in the header");
  a.fortran_order = m[1].str() == "True";
  if (!std::regex_search(header, m, shape_re)) throw fail("no 'shape' in the header");
  const std::string dims = m[1].str();
  std::size_t count = 1;
  for (std::size_t pos = 0; pos < dims.size();) {
    const std::size_t next = dims.find(',', pos);
    const std::string tok =
        dims.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
    const auto first = tok.find_first_not_of(" \t");
    if (first != std::string::npos) {
      const auto last = tok.find_last_not_of(" \t");
      std::size_t d = 0;
      const char* b = tok.data() + first;
      const char* e = tok.data() + last + 1;
      const auto [ptr, ec] = std::from_chars(b, e, d);
      if (ec != std::errc() || ptr != e) throw fail(fmt::format("bad shape '({})'", dims));
      // Every dimension, and their product in bytes, must stay far below size_t's range.
      if (d > (std::size_t{1} << 40) || (count != 0 && d > (std::size_t{1} << 40) / count)) {
        throw fail("shape too large");
      }
      a.shape.push_back(d);
      count *= d;
    }
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  if (a.shape.empty() || a.shape.size() > 2) {
    throw fail(fmt::format("{} dimensions; expected 1 or 2", a.shape.size()));
  }
  const auto w = static_cast<std::size_t>(width);
  if (bytes.size() - offset < count * w) {
    throw fail(fmt::format("truncated: shape needs {} bytes of data, {} present", count * w,
                           bytes.size() - offset));
  }
  a.data.resize(count);
  const char* p = bytes.data() + offset;
  for (std::size_t i = 0; i < count; ++i, p += w) {
    if (kind == 'f') {
      a.data[i] = width == 8 ? load_le<double>(p) : static_cast<double>(load_le<float>(p));
    } else if (width == 2) {
      a.data[i] = load_le<std::int16_t>(p);
    } else if (width == 4) {
      a.data[i] = load_le<std::int32_t>(p);
    } else {
      a.data[i] = static_cast<double>(load_le<std::int64_t>(p));
    }
  }
  return a;
}

}  // namespace sift::cli
