// SPDX-License-Identifier: GPL-2.0-or-later
#include "app/bench_util.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>

#include "sift/io/writers.hpp"

namespace sift::cli {

double best_time(const std::function<void()>& f, double min_time) {
  using clock = std::chrono::steady_clock;
  double best = 1e300, spent = 0.0;
  for (int reps = 0; (reps < 3 || spent < min_time) && reps < 100000; ++reps) {
    const auto t0 = clock::now();
    f();
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    best = std::min(best, s);
    spent += s;
  }
  return best;
}

void add_bench_output_options(Command* cmd, BenchOutputArgs& a) {
  cmd->add_option("--min-time", a.min_time, "Seconds of repetitions per measurement")
      ->check(PositiveUpTo(3600.0))
      ->capture_default_str();
  cmd->add_option("--json", a.json, "Write the records as JSON to FILE ('-' = stdout)");
}

std::FILE* bench_table_stream(const std::string& json) noexcept {
  return json == "-" ? stderr : stdout;
}

void write_bench_records(const BenchOutputArgs& a, const nlohmann::json& records) {
  if (a.json == "-") {
    fmt::print("{}\n", records.dump(2));
  } else if (!a.json.empty()) {
    io::write_json(a.json, records);
  }
}

}  // namespace sift::cli
