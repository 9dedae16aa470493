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
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CLI {
class App;
class Option;
class ParseError;
}  // namespace CLI

namespace sift::cli {

// Every numeric option is checked as it is parsed, before any command runs, with one-line
// messages that name the option, echo the value and say what to give instead:
//   --seed: -1 is negative; give a whole number >= 0
//   --frame: 'abc' is not a number
//   --width: 5 is out of range; give a whole number in [64, 8192]
// Numbers are decimal; whole-number options also take exponents that give a whole number
// (--ensemble 1e4); NaN and infinities are refused everywhere. The value is stored as the
// number it means, so the provenance header reads "10000" for "1e4".

/// A check on an option's value (applied to each element of a list option).
struct Check {
  enum class Kind { positive, non_negative, integer_range, real_range, member };
  Kind kind = Kind::positive;
  double lo = 0.0;
  double hi = 0.0;
  std::vector<std::string> names;  ///< Kind::member: the allowed values
  bool lo_open = false;            ///< Kind::real_range: lo itself is refused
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
/// 0 < value <= hi.
[[nodiscard]] inline Check PositiveUpTo(double hi) {
  return {.kind = Check::Kind::real_range, .lo = 0.0, .hi = hi, .names = {}, .lo_open = true};
}
/// One of the listed words.
[[nodiscard]] inline Check IsMember(std::vector<std::string> names) {
  return {.kind = Check::Kind::member, .names = std::move(names)};
}

namespace detail {
struct DeclaredRange;  // args.cpp
}  // namespace detail

/// One option of a command; the setters return the option so that calls chain.
class Option {
 public:
  /// `range`: for a numeric option, where check() notes a declared range, so that a value too
  /// large for the type is refused naming that range rather than the type's.
  explicit Option(CLI::Option* opt, std::shared_ptr<detail::DeclaredRange> range = {}) noexcept
      : opt_(opt), range_(std::move(range)) {}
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
  std::shared_ptr<detail::DeclaredRange> range_;
};

/// Whether a command tree runs its commands. CLI11 runs a command's action as a callback at the
/// end of the parse; a tree built with Actions::skip only parses (the option-parser fuzzer).
enum class Actions { run, skip };

/// A command (or the program itself, or `bench`): its options, sub-commands and what it runs.
class Command {
 public:
  /// Sub-commands inherit `actions`.
  explicit Command(CLI::App* app, Actions actions = Actions::run) noexcept
      : app_(app), actions_(actions) {}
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
  /// A size in bytes (parse_byte_size: 512M, 4G, 8GiB or plain bytes); `set` is called with it
  /// as soon as the command line has been read, before any command's action runs.
  Option* add_byte_size(const std::string& name, std::function<void(std::uint64_t)> set,
                        const std::string& help);

  /// Exactly `n` of the sub-commands must be given.
  void require_subcommand(int n);
  /// Options this command does not know are looked up in its parent's (sift stft ... --quiet).
  void fallthrough();

  /// What the command runs once its options are parsed. Under Actions::skip it is kept (with
  /// what it captures, often the options' targets) but never called.
  void callback(std::function<void()> run);

  /// Every option's name and value as given (or its default), in declaration order, for the
  /// provenance header of the outputs: a flag reads "true"/"false", an unset option "(unset)".
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> parameters() const;

 private:
  Option* keep(CLI::Option* opt, std::shared_ptr<detail::DeclaredRange> range = {});
  template <class T>
  Option* keep_numeric(CLI::Option* opt);
  CLI::App* app_;
  Actions actions_;
  std::vector<std::function<void()>> skipped_;  ///< Actions::skip: kept alive, never called
  std::deque<Option> options_;
  std::deque<Command> subcommands_;
};

/// A size in bytes: a number (a fraction allowed) with an optional unit K, M, G or T, each
/// optionally followed by B or iB, in any case; every unit is binary (1M = 1 MiB = 1048576
/// bytes; 4G = 4GB = 4GiB). Throws std::invalid_argument with a one-line message ("'4X' is not
/// a size; ...") when the text is not a size above 0 or exceeds 2^63 bytes.
[[nodiscard]] std::uint64_t parse_byte_size(const std::string& text);

/// What a command line that did not parse means to its user: --help/--version print their
/// text and exit 0; anything else is one line "sift: COMMAND: problem; what to do" (the
/// sub-commands CLI11 had reached, then the problem) and exit code 2.
struct ParseOutcome {
  int exit_code = 0;
  std::string text;        ///< without a final newline
  bool to_stdout = false;  ///< help and version go to stdout, errors to stderr
};
[[nodiscard]] ParseOutcome explain(const CLI::App& app, const CLI::ParseError& e);
/// Prints explain(app, e) and returns its exit code (main's catch of CLI::ParseError).
int report_parse_error(const CLI::App& app, const CLI::ParseError& e);

/// A top-level parser that owns its CLI11 App, for code that builds the command tree without
/// including CLI11 (the option-parser fuzzer). main.cpp builds its own App.
class Parser {
 public:
  Parser(const std::string& name, const std::string& description, Actions actions);
  ~Parser();
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;

  [[nodiscard]] Command& root() noexcept { return *root_; }
  /// Parses `args` (argv without the program name), running the chosen command's action
  /// unless the tree skips actions. A parse error, --help or --version comes back as the
  /// outcome (not printed); an action's exception propagates.
  [[nodiscard]] ParseOutcome parse(const std::vector<std::string>& args);

 private:
  std::unique_ptr<CLI::App> app_;
  std::unique_ptr<Command> root_;
};

}  // namespace sift::cli
