// SPDX-License-Identifier: GPL-2.0-or-later
// What every `sift bench` sub-command shares: the fastest-of-repeats timer, the --min-time and
// --json options, and writing the records.
#pragma once

#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "app/args.hpp"

namespace sift::cli {

/// The fastest of repeated runs of f: at least 3 runs and at least `min_time` seconds in all
/// (at most 100 000 runs), in seconds.
[[nodiscard]] double best_time(const std::function<void()>& f, double min_time);

/// --min-time SECONDS and --json FILE ('-' = stdout).
struct BenchOutputArgs {
  double min_time = 0.5;
  std::string json;
};
void add_bench_output_options(Command* cmd, BenchOutputArgs& a);
/// Writes the records where --json asks (nothing when it is empty).
void write_bench_records(const BenchOutputArgs& a, const nlohmann::json& records);
/// Where the text table goes: stdout, or stderr when --json - puts the records on stdout (so
/// that stdout is one JSON document).
[[nodiscard]] std::FILE* bench_table_stream(const std::string& json) noexcept;

}  // namespace sift::cli
