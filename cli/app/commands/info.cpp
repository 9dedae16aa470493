// SPDX-License-Identifier: GPL-2.0-or-later
// `sift info FILE`: what a signal file holds — sample rate, channels, frames, duration, format,
// metadata, and per channel min, max, RMS and the count of NaN/Inf samples.
#include <fmt/core.h>

#include <cmath>
#include <limits>
#include <memory>

#include "app/command.hpp"
#include "pipeline/inputs.hpp"
#include "sift/io/signal.hpp"
#include "sift/io/writers.hpp"

namespace {

using sift::io::Signal;

struct ChannelStats {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double rms = 0.0;
  double mean = 0.0;
  std::size_t nan = 0;
  std::size_t inf = 0;
};

ChannelStats stats_of(const std::vector<double>& x) {
  ChannelStats s;
  double sum = 0.0, sum2 = 0.0;
  std::size_t finite = 0;
  for (double v : x) {
    if (std::isnan(v)) {
      ++s.nan;
    } else if (std::isinf(v)) {
      ++s.inf;
    } else {
      s.min = std::min(s.min, v);
      s.max = std::max(s.max, v);
      sum += v;
      sum2 += v * v;
      ++finite;
    }
  }
  if (finite > 0) {
    s.mean = sum / static_cast<double>(finite);
    s.rms = std::sqrt(sum2 / static_cast<double>(finite));
  }
  return s;
}

struct Args {
  std::string path;
  std::optional<double> fs;
  bool json = false;
};

void run(const Args& a) {
  sift::io::ReadOptions ro;
  ro.sample_rate = a.fs;
  ro.allow_nonfinite = true;  // info reports them rather than refusing
  const sift::io::Signal s = sift::io::read_signal(a.path, ro);
  const double duration = static_cast<double>(s.frames()) / s.sample_rate;
  if (a.json) {
    nlohmann::json j = {{"path", s.path},
                        {"format", s.format},
                        {"sample_rate", s.sample_rate},
                        {"channels", s.channels.size()},
                        {"frames", s.frames()},
                        {"duration_s", duration},
                        {"metadata", s.metadata}};
    if (s.start_time) j["start_time_s"] = *s.start_time;
    for (std::size_t c = 0; c < s.channels.size(); ++c) {
      const auto st = stats_of(s.channels[c]);
      j["channel_stats"].push_back({{"name", s.channel_names[c]},
                                    {"min", st.min},
                                    {"max", st.max},
                                    {"mean", st.mean},
                                    {"rms", st.rms},
                                    {"nan", st.nan},
                                    {"inf", st.inf}});
    }
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("file         {}\n", s.path);
  fmt::print("format       {}\n", s.format);
  fmt::print("sample rate  {:g} Hz\n", s.sample_rate);
  fmt::print("channels     {}\n", s.channels.size());
  fmt::print("frames       {}\n", s.frames());
  fmt::print("duration     {:.6g} s\n", duration);
  if (s.start_time) fmt::print("start time   {:g} s\n", *s.start_time);
  for (const auto& [k, v] : s.metadata) fmt::print("{:<12} {}\n", k, v);
  fmt::print("\n{:<16} {:>13} {:>13} {:>13} {:>13} {:>6} {:>6}\n", "channel", "min", "max", "mean",
             "rms", "NaN", "Inf");
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    const auto st = stats_of(s.channels[c]);
    fmt::print("{:<16} {:>13.6g} {:>13.6g} {:>13.6g} {:>13.6g} {:>6} {:>6}\n", s.channel_names[c],
               st.min, st.max, st.mean, st.rms, st.nan, st.inf);
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals&) {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("info",
                                 "Describe a signal file: rate, channels, length, "
                                 "format, per-channel min/max/RMS and NaN/Inf counts");
  cmd->add_option("FILE", args->path, "WAV, FLAC, AIFF, RF64, OGG, CSV or NPY file")->required();
  cmd->add_option("--fs", args->fs, "Sample rate in Hz, for CSV/NPY files without a time axis")
      ->check(sift::cli::PositiveUpTo(1e12));
  cmd->add_flag("--json", args->json, "Print the description as JSON");
  cmd->callback([args] { run(*args); });
}

const sift::cli::Registrar reg{"info", 10, &setup};

}  // namespace
