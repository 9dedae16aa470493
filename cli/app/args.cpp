// SPDX-License-Identifier: GPL-2.0-or-later
// The one file (with main.cpp) that compiles CLI11.
#include "app/args.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "sift/io/quote.hpp"

namespace sift::cli {

namespace detail {
/// The range an option's check() declared (a Range or PositiveUpTo), shared with its type check.
struct DeclaredRange {
  std::optional<Check> check;
};
}  // namespace detail

namespace {

// ---- numbers ---------------------------------------------------------------------------------
// CLI11 converts with strtoull/strtold: "-1" becomes 2^64 - 1 for an unsigned option, "010" is
// octal, "0x10" hexadecimal, "nan" and "inf" pass. Every numeric option is therefore checked
// (and rewritten to the number it means) by a transform that runs before CLI11 converts.

/// Echo of a value that is not a number (quoted, escaped, at most 40 bytes).
std::string quote(std::string_view s) { return io::quoted(s, 40); }

/// The text of a value that is a number (or a name), as messages show it.
std::string shown(std::string_view s) { return io::printable(s.substr(0, 40)); }

/// `s` without one leading '+', or empty when a second sign follows (from_chars would take it).
std::string_view unsigned_text(std::string_view s) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) return {};
  }
  return s;
}

enum class Parsed { ok, not_a_number, not_finite, unrepresentable };

/// A decimal number, all of `s` (a leading sign allowed, no spaces, no hexadecimal).
Parsed parse_real(std::string_view s, double& v) {
  s = unsigned_text(s);
  if (s.empty()) return Parsed::not_a_number;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ptr != s.data() + s.size()) return Parsed::not_a_number;
  if (ec == std::errc::result_out_of_range) return Parsed::unrepresentable;  // 1e400, 1e-400
  if (ec != std::errc()) return Parsed::not_a_number;
  return std::isfinite(v) ? Parsed::ok : Parsed::not_finite;
}

std::string real_problem(Parsed p, std::string_view s) {
  switch (p) {
    case Parsed::not_finite:
      return fmt::format("{} is not a finite number", quote(s));
    case Parsed::unrepresentable:
      return fmt::format("{} is beyond the range of a double", quote(s));
    default:
      return fmt::format("{} is not a number", quote(s));
  }
}

/// A finite real number; the text is kept as given.
std::string check_real(const std::string& s) {
  double v = 0.0;
  const Parsed p = parse_real(s, v);
  return p == Parsed::ok ? std::string() : real_problem(p, s);
}

/// Bounds as messages and --help show them: the shortest text that reads back as the number
/// (16384, 0.5, 1e+300), never the 309 digits of DBL_MAX that CLI11's Range prints.
std::string bound(double v, bool integer) {
  if (integer && std::abs(v) < 9.007199254740992e15) {
    return fmt::format("{}", static_cast<long long>(v));
  }
  return fmt::format("{}", v);
}

/// "[1, 100000]", "(0, 1000]".
std::string interval(const Check& c) {
  const bool integer = c.kind == Check::Kind::integer_range;
  return fmt::format("{}{}, {}]", c.lo_open ? "(" : "[", bound(c.lo, integer),
                     bound(c.hi, integer));
}

std::string out_of_range(std::string_view s, const Check& c) {
  return fmt::format("{} is out of range; give {} in {}", shown(s),
                     c.kind == Check::Kind::integer_range ? "a whole number" : "a number",
                     interval(c));
}

/// A whole number that fits T, rewritten as plain decimal digits ("1e4" -> "10000",
/// "010" -> "10"). Unsigned types refuse any leading '-'. A value beyond T is refused with the
/// option's declared range when it has one.
template <class T>
std::string check_integer(std::string& s, const detail::DeclaredRange& declared) {
  using Wide = std::conditional_t<std::is_unsigned_v<T>, std::uint64_t, std::int64_t>;
  constexpr T lo = std::numeric_limits<T>::min();
  constexpr T hi = std::numeric_limits<T>::max();
  const std::string_view t = unsigned_text(s);
  const auto range = [&] {
    if (declared.check) return out_of_range(s, *declared.check);
    return fmt::format("{} is out of range; ", shown(s)) +
           (std::is_unsigned_v<T> ? fmt::format("give a whole number >= 0, at most {}", hi)
                                  : fmt::format("give a whole number in [{}, {}]", lo, hi));
  };
  double real = 0.0;
  const Parsed p = parse_real(s, real);
  if constexpr (std::is_unsigned_v<T>) {
    if (!t.empty() && t.front() == '-' && p != Parsed::not_a_number) {
      return fmt::format("{} is negative; give a whole number >= 0", shown(s));
    }
  }
  if (p != Parsed::ok) return real_problem(p, s);
  Wide exact = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), exact);
  if (ptr == t.data() + t.size() && ec == std::errc()) {
    if (exact < static_cast<Wide>(lo) || exact > static_cast<Wide>(hi)) return range();
    s = fmt::format("{}", exact);
    return {};
  }
  // Not plain digits (an exponent, a fraction, or too many digits for 64 bits).
  if (real != std::floor(real)) return fmt::format("{} is not a whole number", shown(s));
  if (real < static_cast<double>(lo) || real >= static_cast<double>(hi) + 1.0) return range();
  s = fmt::format("{}", static_cast<T>(real));
  return {};
}

/// The transform every option bound to a number of type T gets first (list options check
/// each element).
template <class T>
CLI::Validator number_check(std::shared_ptr<const detail::DeclaredRange> declared) {
  if constexpr (std::is_floating_point_v<T>) {
    return {[](std::string& s) { return check_real(s); }, ""};
  } else {
    return {
        [declared = std::move(declared)](std::string& s) { return check_integer<T>(s, *declared); },
        ""};
  }
}

CLI::Validator make_validator(const Check& c) {
  switch (c.kind) {
    case Check::Kind::positive:
      return {[](std::string& s) {
                double v = 0.0;
                if (parse_real(s, v) != Parsed::ok || v > 0.0) return std::string();
                return fmt::format("{} is not above 0; give a number > 0", shown(s));
              },
              "> 0"};
    case Check::Kind::non_negative:
      return {[](std::string& s) {
                double v = 0.0;
                if (parse_real(s, v) != Parsed::ok || v >= 0.0) return std::string();
                return fmt::format("{} is negative; give a number >= 0", shown(s));
              },
              ">= 0"};
    case Check::Kind::integer_range:
    case Check::Kind::real_range:
      return {[c](std::string& s) {
                double v = 0.0;
                if (parse_real(s, v) != Parsed::ok) return std::string();  // the type check's
                const bool above_lo = c.lo_open ? v > c.lo : v >= c.lo;
                if (above_lo && v <= c.hi) return std::string();
                return out_of_range(s, c);
              },
              "in " + interval(c)};
    case Check::Kind::member: {
      const std::string list = fmt::format("{}", fmt::join(c.names, ", "));
      return {[names = c.names, list](std::string& s) {
                if (std::find(names.begin(), names.end(), s) != names.end()) return std::string();
                return fmt::format("{} is not one of {}", quote(s), list);
              },
              fmt::format("{{{}}}", fmt::join(c.names, ","))};
    }
  }
  return {};
}

// ---- parse errors ----------------------------------------------------------------------------

/// The apps CLI11 had reached, the program first.
std::vector<const CLI::App*> reached(const CLI::App& app) {
  std::vector<const CLI::App*> out{&app};
  for (;;) {
    const std::vector<CLI::App*> subs = out.back()->get_subcommands();
    if (subs.empty()) break;
    out.push_back(subs.back());
  }
  return out;
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.substr(0, prefix.size()) == prefix;
}

/// The problem, without the "sift: COMMAND: " prefix, for a parse error that is not a request
/// for help or the version. `command` is "sift stft" (for the --help hint), `last` the app the
/// parse had reached.
std::string problem(const CLI::ParseError& e, const CLI::App& app, const CLI::App& last,
                    const std::string& command) {
  const std::string what = e.what();
  const std::string help = fmt::format("run '{} --help'", command);
  const std::vector<std::string> left = app.remaining(true);
  if (dynamic_cast<const CLI::ValidationError*>(&e) != nullptr) return what;
  if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
    if (what == "A subcommand is required" || starts_with(what, "Requires at least")) {
      for (const std::string& word : left) {
        if (!starts_with(word, "-")) {
          return fmt::format("{}: unknown command; {} for the list", shown(word), help);
        }
      }
      if (!left.empty()) {
        return fmt::format("{}: unknown option; {} for the options", shown(left.front()), help);
      }
      std::vector<std::string> names;
      for (const CLI::App* sub : last.get_subcommands({})) {
        if (!sub->get_name().empty()) names.push_back(sub->get_name());  // not option groups
      }
      if (names.size() <= 8) {
        return fmt::format("give one of its commands: {}; {}", fmt::join(names, ", "), help);
      }
      return fmt::format("give a command; {} for the list", help);
    }
    return fmt::format("{}; {}", what, help);
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr && !left.empty()) {
    const std::string& first = left.front();
    const std::string more =
        left.size() > 1 ? fmt::format(" (and {} more)", left.size() - 1) : std::string();
    if (starts_with(first, "-")) {
      return fmt::format("{}: unknown option{}; {} for the options", shown(first), more, help);
    }
    return fmt::format("unexpected argument {}{}; {} for the arguments", quote(first), more, help);
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) {
    // "--frame: 1 required UINT missing": the option came without its value; "--output: At Most
    // 1 required but received 2": it came twice.
    const auto colon = what.find(": ");
    if (colon != std::string::npos && what.ends_with(" missing")) {
      return fmt::format("{}: give it a value; {}", what.substr(0, colon), help);
    }
    if (colon != std::string::npos && what.find(": At Most 1 required", colon) == colon) {
      return fmt::format("{}: given more than once; give it once", what.substr(0, colon));
    }
    return fmt::format("{}; {}", what, help);
  }
  if (dynamic_cast<const CLI::ExcludesError*>(&e) != nullptr) {
    const auto at = what.find(" excludes ");
    if (at != std::string::npos) {
      return fmt::format("{} and {} exclude each other; give one of them", what.substr(0, at),
                         what.substr(at + 10));
    }
  }
  if (dynamic_cast<const CLI::ConversionError*>(&e) != nullptr) {
    // Flags given a value (--db=maybe) and anything the number checks did not catch.
    constexpr std::string_view kPrefix = "Could not convert: ";
    if (starts_with(what, kPrefix)) {
      const std::string rest = what.substr(kPrefix.size());
      const auto eq = rest.find(" = ");
      if (eq != std::string::npos) {
        return fmt::format("{}: {} is not a valid value; {}", rest.substr(0, eq),
                           quote(rest.substr(eq + 3)), help);
      }
    }
    if (what.ends_with(": Should be true/false or a number")) {
      return fmt::format("{}: a flag takes no value (or =true, =false); {}",
                         what.substr(0, what.find(": ")), help);
    }
  }
  return fmt::format("{}; {}", what, help);
}

}  // namespace

Option* Option::check(const Check& c) {
  opt_->check(make_validator(c));
  const bool range = c.kind == Check::Kind::integer_range || c.kind == Check::Kind::real_range;
  if (range && range_) range_->check = c;
  return this;
}

Option* Option::required(bool value) {
  opt_->required(value);
  return this;
}

Option* Option::delimiter(char sep) {
  opt_->delimiter(sep);
  return this;
}

Option* Option::capture_default_str() {
  opt_->capture_default_str();
  return this;
}

Option* Option::excludes(const std::string& other) {
  opt_->excludes(other);
  return this;
}

Command* Command::add_subcommand(const std::string& name, const std::string& description) {
  return &subcommands_.emplace_back(app_->add_subcommand(name, description), actions_);
}

Option* Command::keep(CLI::Option* opt, std::shared_ptr<detail::DeclaredRange> range) {
  return &options_.emplace_back(opt, std::move(range));
}

template <class T>
Option* Command::keep_numeric(CLI::Option* opt) {
  auto range = std::make_shared<detail::DeclaredRange>();
  opt->transform(number_check<T>(range));
  return keep(opt, std::move(range));
}

Option* Command::add_option(const std::string& name, std::string& target, const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, double& target, const std::string& help) {
  return keep_numeric<double>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, int& target, const std::string& help) {
  return keep_numeric<int>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, unsigned& target, const std::string& help) {
  return keep_numeric<unsigned>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, unsigned long& target,
                            const std::string& help) {
  return keep_numeric<unsigned long>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<std::string>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<double>& target,
                            const std::string& help) {
  return keep_numeric<double>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<unsigned>& target,
                            const std::string& help) {
  return keep_numeric<unsigned>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<unsigned long>& target,
                            const std::string& help) {
  return keep_numeric<unsigned long>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::optional<long long>& target,
                            const std::string& help) {
  return keep_numeric<long long>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::vector<std::string>& target,
                            const std::string& help) {
  return keep(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::vector<double>& target,
                            const std::string& help) {
  return keep_numeric<double>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::vector<int>& target,
                            const std::string& help) {
  return keep_numeric<int>(app_->add_option(name, target, help));
}
Option* Command::add_option(const std::string& name, std::vector<unsigned long>& target,
                            const std::string& help) {
  return keep_numeric<unsigned long>(app_->add_option(name, target, help));
}

Option* Command::add_flag(const std::string& name, bool& target, const std::string& help) {
  return keep(app_->add_flag(name, target, help));
}

Option* Command::add_byte_size(const std::string& name, std::function<void(std::uint64_t)> set,
                               const std::string& help) {
  CLI::Option* opt = app_->add_option_function<std::uint64_t>(name, std::move(set), help);
  opt->transform(CLI::Validator(
      [](std::string& s) {
        try {
          s = fmt::format("{}", parse_byte_size(s));
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      ""));
  opt->type_name("SIZE");
  return keep(opt);
}

void Command::require_subcommand(int n) { app_->require_subcommand(n); }

void Command::fallthrough() { app_->fallthrough(); }

void Command::callback(std::function<void()> run) {
  if (actions_ == Actions::skip) {
    // Never run, but kept: the commands' option targets live in what the action captures.
    skipped_.push_back(std::move(run));
    return;
  }
  app_->callback(std::move(run));
}

std::vector<std::pair<std::string, std::string>> Command::parameters() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const CLI::Option* opt : app_->get_options()) {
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
    out.emplace_back(std::move(name), std::move(value));
  }
  return out;
}

std::uint64_t parse_byte_size(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument(fmt::format(
        "{} {}; give bytes or a number with K, M, G or T (binary: 1M = 1048576 bytes), e.g. "
        "512M or 8G",
        quote(text), why));
  };
  std::size_t digits = 0;
  while (digits < text.size() &&
         ((text[digits] >= '0' && text[digits] <= '9') || text[digits] == '.')) {
    ++digits;
  }
  const std::string_view number(text.data(), digits);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
  if (number.empty() || ec != std::errc() || ptr != number.data() + number.size()) {
    throw bad("is not a size");
  }
  std::string unit(text.substr(digits));
  std::transform(unit.begin(), unit.end(), unit.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (unit.size() > 1 && (unit.ends_with("ib") || unit.ends_with("b"))) {
    unit.resize(unit.size() - (unit.ends_with("ib") ? 2 : 1));
  } else if (unit.size() == 2 && unit.ends_with("i")) {
    unit.resize(1);
  }
  double scale = 0.0;
  if (unit.empty() || unit == "b") {
    scale = 1.0;
  } else if (unit == "k") {
    scale = 0x1p10;
  } else if (unit == "m") {
    scale = 0x1p20;
  } else if (unit == "g") {
    scale = 0x1p30;
  } else if (unit == "t") {
    scale = 0x1p40;
  } else {
    throw bad("has an unknown unit");
  }
  const double bytes = std::round(v * scale);
  if (!(bytes >= 1.0)) throw bad("is not above 0 bytes");
  if (!(bytes <= 0x1p63)) throw bad("is more than 2^63 bytes");
  return static_cast<std::uint64_t>(bytes);
}

ParseOutcome explain(const CLI::App& app, const CLI::ParseError& e) {
  if (dynamic_cast<const CLI::CallForHelp*>(&e) != nullptr) {
    return {.exit_code = 0, .text = app.help(), .to_stdout = true};
  }
  if (dynamic_cast<const CLI::CallForAllHelp*>(&e) != nullptr) {
    return {.exit_code = 0, .text = app.help("", CLI::AppFormatMode::All), .to_stdout = true};
  }
  if (dynamic_cast<const CLI::CallForVersion*>(&e) != nullptr) {
    return {.exit_code = 0, .text = e.what(), .to_stdout = true};
  }
  const std::vector<const CLI::App*> chain = reached(app);
  std::string path;  // "stft", "simulate sweep"
  for (std::size_t i = 1; i < chain.size(); ++i) path += (i > 1 ? " " : "") + chain[i]->get_name();
  const std::string command = path.empty() ? app.get_name() : app.get_name() + " " + path;
  const std::string text = problem(e, app, *chain.back(), command);
  // Usage errors exit with 2 (pipeline/errors.hpp kExitUsage), never CLI11's own 100-127.
  return {.exit_code = 2,
          .text = io::printable(
              fmt::format("{}: {}{}", app.get_name(), path.empty() ? "" : path + ": ", text)),
          .to_stdout = false};
}

int report_parse_error(const CLI::App& app, const CLI::ParseError& e) {
  const ParseOutcome o = explain(app, e);
  std::string text = o.text;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  fmt::print(o.to_stdout ? stdout : stderr, "{}\n", text);
  return o.exit_code;
}

Parser::Parser(const std::string& name, const std::string& description, Actions actions)
    : app_(std::make_unique<CLI::App>(description, name)),
      root_(std::make_unique<Command>(app_.get(), actions)) {
  app_->option_defaults()->always_capture_default();
}

Parser::~Parser() = default;

ParseOutcome Parser::parse(const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them backwards
  try {
    app_->parse(reversed);
  } catch (const CLI::ParseError& e) {
    return explain(*app_, e);
  }
  return {};
}

}  // namespace sift::cli
