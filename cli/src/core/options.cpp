// SPDX-License-Identifier: GPL-2.0-or-later
#include "core/options.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>

#include "core/errors.hpp"

namespace sift::cli {

void add_input_options(CLI::App* cmd, InputArgs& args) {
  cmd->add_option("IN", args.path,
                  "Input signal: WAV, FLAC, AIFF, RF64, OGG (libsndfile), CSV (time column + "
                  "values, or one column with --fs) or NPY")
      ->required();
  cmd->add_option("--fs", args.sample_rate,
                  "Sample rate in Hz; required for CSV/NPY without a time axis, checked against "
                  "the file otherwise");
  cmd->add_option("--channel", args.channel,
                  "Channel to analyse: 1-based index or column name (default: the first)");
  cmd->add_flag("--allow-nonfinite", args.allow_nonfinite,
                "Accept NaN/Inf samples instead of refusing the file");
}

Channel load_input(const InputArgs& args) {
  ReadOptions ro;
  ro.sample_rate = args.sample_rate;
  ro.allow_nonfinite = args.allow_nonfinite;
  return select_channel(read_signal(args.path, ro), args.channel);
}

Provenance provenance(const CLI::App* cmd, const Globals& g) {
  Provenance p;
  p.command_line = g.command_line;
  for (const CLI::Option* opt : cmd->get_options()) {
    std::string name = opt->get_single_name();
    if (name.empty() || name == "help") continue;
    std::string value;
    if (opt->count() > 0) {
      const auto& res = opt->results();
      for (std::size_t i = 0; i < res.size(); ++i) value += (i ? " " : "") + res[i];
      if (res.empty()) value = "true";
    } else {
      value = opt->get_default_str();
      if (value.empty()) value = opt->get_type_size() == 0 ? "false" : "(unset)";
    }
    p.parameters.emplace_back(std::move(name), std::move(value));
  }
  return p;
}

Band parse_band(const std::string& text, const std::string& option) {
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
  Band b;
  b.lo = parse_side(sv.substr(0, colon), 0.0);
  b.hi = parse_side(sv.substr(colon + 1), 0.0);
  if (b.hi != 0.0 && b.hi <= b.lo) throw bad("LO must be below HI");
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
