// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/npy.hpp"

#include <fmt/core.h>

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

#include "sift/io/error.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/quote.hpp"

namespace sift::io {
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

NpyLayout parse_npy_layout(std::string_view bytes, std::uint64_t file_bytes,
                           const std::string& name) {
  auto fail = [&](const std::string& why) {
    return Error(fmt::format("{}: not a usable NPY file: {}", printable(name), why));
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
  const std::string header(bytes.substr(offset, header_len));
  offset += header_len;

  // The header is a Python dict literal; only three keys matter. A small scanner rather than
  // std::regex: regex is slow, recursion-deep on hostile input, and trips GCC 12 warnings.
  auto value_of = [&](const std::string& key) -> std::string_view {
    const std::string quoted = "'" + key + "'";
    const auto k = header.find(quoted);
    if (k == std::string::npos) throw fail(fmt::format("no '{}' in the header", key));
    auto v = header.find(':', k + quoted.size());
    if (v == std::string::npos) throw fail(fmt::format("no value for '{}'", key));
    ++v;
    while (v < header.size() && (header[v] == ' ' || header[v] == '\t')) ++v;
    return std::string_view(header).substr(v);
  };
  std::string_view descr = value_of("descr");
  if (descr.size() < 2 || descr.front() != '\'') throw fail("'descr' is not a string");
  descr = descr.substr(1, descr.find('\'', 1) == std::string_view::npos ? std::string_view::npos
                                                                        : descr.find('\'', 1) - 1);
  if (descr.size() < 3 || descr.size() > 4) {
    throw fail(fmt::format("dtype {} is not supported", io::quoted(descr)));
  }
  const char endian = descr[0];
  const char kind = descr[1];
  int width = 0;
  {
    const auto [ptr, ec] = std::from_chars(descr.data() + 2, descr.data() + descr.size(), width);
    if (ec != std::errc() || ptr != descr.data() + descr.size()) {
      throw fail(fmt::format("dtype {} is not supported", io::quoted(descr)));
    }
  }
  if (endian == '>' && width > 1) throw fail("big-endian data is not supported");
  if (endian != '<' && endian != '|' && endian != '=' && endian != '>') {
    throw fail(fmt::format("dtype {} is not supported", io::quoted(descr)));
  }
  const bool supported = (kind == 'f' && (width == 4 || width == 8)) ||
                         (kind == 'i' && (width == 2 || width == 4 || width == 8));
  if (!supported) throw fail(fmt::format("dtype {} is not supported", io::quoted(descr)));
  NpyLayout a;
  a.kind = kind;
  a.width = width;
  const std::string_view order = value_of("fortran_order");
  if (order.substr(0, 4) == "True") {
    a.fortran_order = true;
  } else if (order.substr(0, 5) != "False") {
    throw fail("'fortran_order' is neither True nor False");
  }
  const std::string_view shape = value_of("shape");
  const auto close = shape.find(')');
  if (shape.empty() || shape.front() != '(' || close == std::string_view::npos) {
    throw fail("'shape' is not a tuple");
  }
  const std::string dims(shape.substr(1, close - 1));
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
      if (ec != std::errc() || ptr != e)
        throw fail(fmt::format("bad shape {}", io::quoted("(" + dims + ")")));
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
  if (file_bytes < offset || file_bytes - offset < count * w) {
    throw fail(fmt::format("truncated: shape needs {} bytes of data, {} present", count * w,
                           file_bytes < offset ? 0 : file_bytes - offset));
  }
  a.data_offset = offset;
  return a;
}

double npy_value(const NpyLayout& a, const char* p) noexcept {
  if (a.kind == 'f') {
    return a.width == 8 ? load_le<double>(p) : static_cast<double>(load_le<float>(p));
  }
  if (a.width == 2) return load_le<std::int16_t>(p);
  if (a.width == 4) return load_le<std::int32_t>(p);
  return static_cast<double>(load_le<std::int64_t>(p));
}

std::size_t NpyLayout::count() const noexcept {
  std::size_t c = 1;
  for (std::size_t d : shape) c *= d;
  return c;
}

NpyArray parse_npy(const std::string& bytes, const std::string& name) {
  const NpyLayout l = parse_npy_layout(bytes, bytes.size(), name);
  const std::size_t count = l.count();
  // The image, the decoded array and the caller's one copy of it (channels or columns).
  check_memory(static_cast<double>(bytes.size()) + 16.0 * static_cast<double>(count),
               printable(name), "the array is decoded as 8-byte numbers");
  NpyArray a;
  a.shape = l.shape;
  a.fortran_order = l.fortran_order;
  a.data.resize(count);
  const char* p = bytes.data() + l.data_offset;
  const auto w = static_cast<std::size_t>(l.width);
  for (std::size_t i = 0; i < count; ++i, p += w) a.data[i] = npy_value(l, p);
  return a;
}

}  // namespace sift::io
