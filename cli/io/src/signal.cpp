// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/signal.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sift/io/error.hpp"
#include "sift/io/npy.hpp"
#include "sift/io/paths.hpp"

namespace sift::io {
namespace {}  // namespace

Signal read_npy(const std::string& path, const ReadOptions& opts) {
  check_readable(path);
  const NpyArray a = parse_npy(read_text_file(path), path);
  Signal s;
  s.path = path;
  s.format = "NPY";
  const std::size_t rows = a.shape[0];
  const std::size_t cols = a.shape.size() == 2 ? a.shape[1] : 1;
  if (rows == 0 || cols == 0) throw Error(fmt::format("{}: array is empty", path));
  // A side file written by `sift` (<path>.json) may name the columns and give the rate.
  std::vector<std::string> names;
  std::optional<double> side_rate;
  const std::string side = path + ".json";
  if (std::ifstream in(side); in) {
    try {
      const auto j = nlohmann::json::parse(in);
      if (j.contains("columns") && j["columns"].is_array()) {
        names = j["columns"].get<std::vector<std::string>>();
      }
      if (j.contains("sample_rate") && j["sample_rate"].is_number()) {
        side_rate = j["sample_rate"].get<double>();
      }
    } catch (const nlohmann::json::exception& e) {
      throw Error(fmt::format("{}: side file is not valid JSON: {}", side, e.what()));
    }
  }
  std::size_t first = 0;
  if (names.size() == cols && !names.empty() && names.front() == "time_s") first = 1;
  if (opts.sample_rate) {
    s.sample_rate = *opts.sample_rate;
  } else if (side_rate) {
    s.sample_rate = *side_rate;
  } else if (first == 1 && rows >= 2) {
    s.sample_rate = 1.0 / (a.at(1, 0) - a.at(0, 0));
  } else {
    throw Error(fmt::format("{}: NPY carries no sample rate; give it with --fs HZ", path));
  }
  for (std::size_t c = first; c < cols; ++c) {
    std::vector<double> col(rows);
    for (std::size_t r = 0; r < rows; ++r) col[r] = a.at(r, c);
    s.channels.push_back(std::move(col));
    s.channel_names.push_back(names.size() == cols ? names[c] : fmt::format("col{}", c + 1));
  }
  if (first == 1) s.start_time = a.at(0, 0);
  if (s.channels.empty()) throw Error(fmt::format("{}: only a time column", path));
  return s;
}

Table read_table(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".npy") {
    const NpyArray a = parse_npy(read_text_file(path), path);
    const std::size_t rows = a.shape[0];
    const std::size_t cols = a.shape.size() == 2 ? a.shape[1] : 1;
    std::vector<std::string> names;
    if (std::ifstream in(path + ".json"); in) {
      const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
      if (j.is_object() && j.contains("columns") && j["columns"].is_array() &&
          j["columns"].size() == cols) {
        for (const auto& n : j["columns"])
          names.push_back(n.is_string() ? n.get<std::string>() : "");
      }
    }
    Table t;
    for (std::size_t c = 0; c < cols; ++c) {
      t.names.push_back(names.empty() ? fmt::format("col{}", c + 1) : names[c]);
      std::vector<double> col(rows);
      for (std::size_t r = 0; r < rows; ++r) col[r] = a.at(r, c);
      t.columns.push_back(std::move(col));
    }
    return t;
  }
  return parse_csv_table(read_text_file(path), path);
}

Signal read_signal(const std::string& path, const ReadOptions& opts) {
  if (opts.sample_rate && !(*opts.sample_rate > 0.0 && std::isfinite(*opts.sample_rate))) {
    throw Error(
        fmt::format("{}: --fs {} is not a sample rate; it must be a positive "
                    "number of Hz",
                    path, *opts.sample_rate));
  }
  const std::string ext = extension_of(path);
  Signal s;
  if (ext == ".csv" || ext == ".txt" || ext == ".tsv") {
    s = read_csv(path, opts);
  } else if (ext == ".npy") {
    s = read_npy(path, opts);
  } else {
    s = read_audio(path, opts);
  }
  if (!(s.sample_rate > 0.0) || !std::isfinite(s.sample_rate)) {
    throw Error(fmt::format("{}: sample rate {} Hz is not positive", path, s.sample_rate));
  }
  if (!opts.allow_nonfinite) check_finite(s);
  return s;
}

void check_finite(const Signal& s) {
  std::size_t bad = 0;
  std::size_t first_index = 0;
  std::string first_channel;
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    for (std::size_t i = 0; i < s.channels[c].size(); ++i) {
      if (!std::isfinite(s.channels[c][i])) {
        if (bad == 0) {
          first_index = i;
          first_channel = s.channel_names[c];
        }
        ++bad;
      }
    }
  }
  if (bad > 0) {
    throw Error(fmt::format(
        "{}: {} NaN/Inf sample{} (first: channel {}, sample {}); clean the data or pass "
        "--allow-nonfinite",
        s.path, bad, bad == 1 ? "" : "s", first_channel, first_index));
  }
}

Channel select_channel(const Signal& s, const std::string& which) {
  std::size_t index = 0;
  if (!which.empty()) {
    std::size_t k = 0;
    const auto [ptr, ec] = std::from_chars(which.data(), which.data() + which.size(), k);
    if (ec == std::errc() && ptr == which.data() + which.size()) {
      if (k < 1 || k > s.channels.size()) {
        throw Error(
            fmt::format("{}: --channel {} out of range: the file has {} channel{} "
                        "(1..{})",
                        s.path, which, s.channels.size(), s.channels.size() == 1 ? "" : "s",
                        s.channels.size()));
      }
      index = k - 1;
    } else {
      std::string names;
      index = s.channels.size();
      for (std::size_t c = 0; c < s.channel_names.size(); ++c) {
        if (s.channel_names[c] == which) index = c;
        names += (c ? ", " : "") + s.channel_names[c];
      }
      if (index == s.channels.size()) {
        throw Error(
            fmt::format("{}: no channel named '{}'; the channels are: {}", s.path, which, names));
      }
    }
  }
  Channel ch;
  ch.path = s.path;
  ch.name = s.channel_names[index];
  ch.sample_rate = s.sample_rate;
  ch.samples = s.channels[index];
  ch.start_time = s.start_time;
  return ch;
}

}  // namespace sift::io
