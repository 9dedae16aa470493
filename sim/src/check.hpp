// SPDX-License-Identifier: GPL-2.0-or-later
// Contract checks at the public entry points, in the message shape every Sift module uses:
// std::invalid_argument("<module>::<function>: <field> = <value> <what is allowed>"), the value
// at full precision; and the name tables behind each enum's to_string() / parse_<enum>().
// fft/src/check.hpp and hht/src/check.hpp are one file but for the namespace line (the
// ContractHelpersAgree test compares them); sim keeps a copy of the same shape.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace sift::sim::detail {

/// `value` as a message shows it. Numbers at full precision, as the shortest text that reads
/// back to the same value (std::to_chars: 0.1, -1e-09, 1e+300, 256; NaN as "nan" whatever its
/// sign, infinities as "inf" / "-inf"); integers as integers; bool as true / false; text as is.
template <class T>
[[nodiscard]] std::string format_value(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_arithmetic_v<T>) {
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isnan(value)) return "nan";
    }
    std::array<char, 64> buf{};
    const auto end = std::to_chars(buf.data(), buf.data() + buf.size(), value).ptr;
    return {buf.data(), end};
  } else {
    static_assert(std::is_convertible_v<const T&, std::string_view>,
                  "format_value: pass a number, a bool or text (to_string() for an enum)");
    return std::string(std::string_view(value));
  }
}

/// Throws std::invalid_argument("<where>: <field> = <value> <allowed>"). `where` names the
/// module and the function or options type ("fft::stft", "hht::EmdOptions").
template <class T>
[[noreturn]] void fail(std::string_view where, std::string_view field, const T& value,
                       std::string_view allowed) {
  std::string msg(where);
  msg.append(": ").append(field).append(" = ").append(format_value(value));
  msg.append(" ").append(allowed);
  throw std::invalid_argument(msg);
}

/// fail(where, field, value, allowed) unless `ok`.
template <class T>
void require(bool ok, std::string_view where, std::string_view field, const T& value,
             std::string_view allowed) {
  if (!ok) fail(where, field, value, allowed);
}

/// Throws unless `size == expected`: "<where>: <field>.size() = <size> must be <expected>".
inline void require_size(std::size_t size, std::size_t expected, std::string_view where,
                         std::string_view field) {
  if (size == expected) return;
  fail(where, std::string(field) + ".size()", size, "must be " + format_value(expected));
}

/// One row of an enum's name table. A value's first row gives its name; later rows for the
/// same value are aliases that parse but are never printed.
template <class E>
struct Named {
  std::string_view name;
  E value;
};

/// The name of `value` in `table` ("unknown" when absent).
template <class E, std::size_t N>
[[nodiscard]] std::string name_of(const std::array<Named<E>, N>& table, E value) {
  for (const auto& e : table) {
    if (e.value == value) return std::string(e.name);
  }
  return "unknown";
}

/// The names of `table` without its aliases, in order: "a, b, c".
template <class E, std::size_t N>
[[nodiscard]] std::string names_of(const std::array<Named<E>, N>& table) {
  std::string out;
  for (const auto& e : table) {
    if (name_of(table, e.value) != e.name) continue;  // an alias
    if (!out.empty()) out += ", ";
    out += e.name;
  }
  return out;
}

/// The value named `name` (a name or an alias); throws
/// "<where>: name = <name> is not one of <names_of(table)>" otherwise.
template <class E, std::size_t N>
[[nodiscard]] E value_of(const std::array<Named<E>, N>& table, std::string_view name,
                         std::string_view where) {
  for (const auto& e : table) {
    if (name == e.name) return e.value;
  }
  fail(where, "name", name, "is not one of " + names_of(table));
}

}  // namespace sift::sim::detail
