// SPDX-License-Identifier: GPL-2.0-or-later
// Option groups shared by the commands, so that every command reads its input and writes its
// output the same way.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/errors.hpp"
#include "pipeline/globals.hpp"
#include "pipeline/parse_name.hpp"
#include "sift/fft/types.hpp"
#include "sift/io/signal.hpp"
#include "sift/io/writers.hpp"

namespace sift::cli {

/// IN plus --fs, --channel, --allow-nonfinite.
struct InputArgs {
  std::string path;
  std::optional<double> sample_rate;
  std::string channel;
  bool allow_nonfinite = false;
};

/// Reads and selects the channel; throws InputError with a clear message.
[[nodiscard]] io::Channel load_input(const InputArgs& args);

/// Parses "LO:HI" (either side may be empty: ":500", "20:") into a band in Hz: an empty LO is
/// 0, an empty HI (or 0) no upper limit (fmax = inf). Throws InputError naming the option when
/// malformed or LO >= HI.
[[nodiscard]] fft::Band parse_band(const std::string& text, const std::string& option);

/// InputError naming `option` (given as `text`) when no frequency of `freqs` (a spectrum's bins,
/// ascending) lies inside `band`.
void check_band_bins(const fft::Band& band, std::span<const double> freqs,
                     const std::string& option, const std::string& text);

/// One item of a comma-separated list of numbers: its text and value.
struct ListedNumber {
  std::string_view text;
  double value = 0.0;
};
/// The items of "a,b,c" that are finite numbers accepted by `ok`; `bad(item)` builds the
/// InputError thrown for the first item that is empty, not a number or refused.
[[nodiscard]] std::vector<ListedNumber> parse_number_list(
    std::string_view list, const std::function<bool(double)>& ok,
    const std::function<InputError(std::string_view item)>& bad);

}  // namespace sift::cli
