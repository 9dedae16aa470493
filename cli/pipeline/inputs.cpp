// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/inputs.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "pipeline/errors.hpp"
#include "sift/io/quote.hpp"

namespace sift::cli {

io::Channel load_input(const InputArgs& args) {
  io::ReadOptions ro;
  ro.sample_rate = args.sample_rate;
  ro.allow_nonfinite = args.allow_nonfinite;
  return io::select_channel(io::read_signal(args.path, ro), args.channel);
}

void check_band_bins(const fft::Band& band, std::span<const double> freqs,
                     const std::string& option, const std::string& text) {
  for (const double f : freqs) {
    if (f >= band.fmin && f <= band.fmax) return;
  }
  const double top = freqs.empty() ? 0.0 : freqs.back();
  const double step = freqs.size() > 1 ? freqs[1] - freqs[0] : 0.0;
  throw InputError(
      fmt::format("{} {}: no frequency bin in that band (bins are {:.6g} Hz apart, "
                  "0 to {:.6g} Hz, the Nyquist frequency)",
                  option, io::quoted(text), step, top));
}

fft::Band parse_band(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  auto bad = [&](const std::string& why) {
    return InputError(
        fmt::format("{} '{}': {}; write LO:HI in Hz, e.g. 20:500 (either side may "
                    "be empty)",
                    option, text, why));
  };
  if (colon == std::string::npos) throw bad("no ':'");
  auto parse_side = [&](std::string_view s, double fallback) {
    if (s.empty()) return fallback;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v) || v < 0.0) {
      throw bad(fmt::format("'{}' is not a frequency", s));
    }
    return v;
  };
  const std::string_view sv(text);
  fft::Band b;
  b.fmin = parse_side(sv.substr(0, colon), 0.0);
  const double hi = parse_side(sv.substr(colon + 1), 0.0);
  if (hi != 0.0 && hi <= b.fmin) throw bad("LO must be below HI");
  if (hi != 0.0) b.fmax = hi;
  return b;
}

std::vector<ListedNumber> parse_number_list(
    std::string_view list, const std::function<bool(double)>& ok,
    const std::function<InputError(std::string_view item)>& bad) {
  std::vector<ListedNumber> out;
  while (true) {
    const auto comma = list.find(',');
    const std::string_view item = list.substr(0, comma);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size() ||
        !std::isfinite(v) || !ok(v)) {
      throw bad(item);
    }
    out.push_back({item, v});
    if (comma == std::string_view::npos) return out;
    list.remove_prefix(comma + 1);
  }
}

}  // namespace sift::cli
