// SPDX-License-Identifier: GPL-2.0-or-later
// The command line as the commands see it: a small facade over CLI11 with the calls Sift's
// commands make (add_subcommand, add_option, add_flag, check, required, callback). CLI11 is a
// header-only library whose App machinery every including file compiles again (9 s per file at
// -O3, 35 s under the sanitizers); behind this facade it is compiled once, in args.cpp, and the
// commands include only this header.
#pragma once

#include <concepts>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace sift::cli {

/// A check on an option's value (applied to each element of a list option).
struct Check {
  enum class Kind { positive, non_negative, integer_range, real_range, member };
  Kind kind = Kind::positive;
  double lo = 0.0;
  double hi = 0.0;
  std::vector<std::string> names;  ///< Kind::member: the allowed values
};
/// Value > 0.
inline const Check PositiveNumber{.kind = Check::Kind::positive, .names = {}};
/// Value >= 0.
inline const Check NonNegativeNumber{.kind = Check::Kind::non_negative, .names = {}};
/// lo <= value <= hi (shown as an integer range in --help).
template <std::integral T>
[[nodiscard]] Check Range(T lo, T hi) {
  return {.kind = Check::Kind::integer_range,
          .lo = static_cast<double>(lo),
          .hi = static_cast<double>(hi),
          .names = {}};
}
/// lo <= value <= hi.
[[nodiscard]] inline Check Range(double lo, double hi) {
  return {.kind = Check::Kind::real_range, .lo = lo, .hi = hi, .names = {}};
}
/// One of the listed words.
[[nodiscard]] inline Check IsMember(std::vector<std::string> names) {
  return {.kind = Check::Kind::member, .names = std::move(names)};
}

/// One option of a command; the setters return the option so that calls chain.
class Option {
 public:
  explicit Option(CLI::Option* opt) noexcept : opt_(opt) {}
  Option* check(const Check& c);
  Option* required(bool value = true);
  /// Splits each value at `sep` (--sizes 1e4,1e5).
  Option* delimiter(char sep);
  /// Shows the target's initial value in --help.
  Option* capture_default_str();
  /// Refuses this option together with `other` (its long name, "--x").
  Option* excludes(const std::string& other);

 private:
  CLI::Option* opt_;
};

/// A command (or the program itself, or `bench`): its options, sub-commands and what it runs.
class Command {
 public:
  explicit Command(CLI::App* app) noexcept : app_(app) {}
  Command(const Command&) = delete;
  Command& operator=(const Command&) = delete;

  Command* add_subcommand(const std::string& name, const std::string& description);

  // An option bound to `target`: "--name", "-n,--name" or a positional "NAME".
  Option* add_option(const std::string& name, std::string& target, const std::string& help);
  Option* add_option(const std::string& name, double& target, const std::string& help);
  Option* add_option(const std::string& name, int& target, const std::string& help);
  Option* add_option(const std::string& name, unsigned& target, const std::string& help);
  Option* add_option(const std::string& name, unsigned long& target, const std::string& help);
  Option* add_option(const std::string& name, std::optional<std::string>& target,
                     const std::string& help);
  Option* add_option(const std::string& name, std::optional<double>& target,
                     const std::string& help);
  Option* add_option(const std::string& name, std::optional<unsigned>& target,
                     const std::string& help);
  Option* add_option(const std::string& name, std::optional<unsigned long>& target,
                     const std::string& help);
  Option* add_option(const std::string& name, std::optional<long long>& target,
                     const std::string& help);
  Option* add_option(const std::string& name, std::vector<std::string>& target,
                     const std::string& help);
  Option* add_option(const std::string& name, std::vector<double>& target, const std::string& help);
  Option* add_option(const std::string& name, std::vector<int>& target, const std::string& help);
  Option* add_option(const std::string& name, std::vector<unsigned long>& target,
                     const std::string& help);
  /// A flag: present = true.
  Option* add_flag(const std::string& name, bool& target, const std::string& help);

  /// Exactly `n` of the sub-commands must be given.
  void require_subcommand(int n);

  /// What the command runs once its options are parsed.
  void callback(std::function<void()> run);

  /// Every option's name and value as given (or its default), in declaration order, for the
  /// provenance header of the outputs: a flag reads "true"/"false", an unset option "(unset)".
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> parameters() const;

 private:
  Option* keep(CLI::Option* opt);
  CLI::App* app_;
  std::deque<Option> options_;
  std::deque<Command> subcommands_;
};

}  // namespace sift::cli
