// SPDX-License-Identifier: GPL-2.0-or-later
// Contract checks at the public entry points: every failure throws std::invalid_argument with
// "fft::<function>: <field> = <value> <what is allowed>".
#pragma once

#include <array>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sift::fft::detail {

/// Throws std::invalid_argument("<where>: <field> = <value> <allowed>") unless `ok`.
template <typename T>
void require(bool ok, std::string_view where, std::string_view field, const T& value,
             std::string_view allowed) {
  if (ok) return;
  std::ostringstream os;
  os.precision(10);
  os << where << ": " << field << " = " << value << ' ' << allowed;
  throw std::invalid_argument(os.str());
}

/// Throws unless `size == expected`: "<where>: <field> size = <size> must be <expected>".
inline void require_size(std::size_t size, std::size_t expected, std::string_view where,
                         std::string_view field) {
  if (size == expected) return;
  require(false, where, std::string(field) + ".size()", size,
          "must be " + std::to_string(expected));
}

/// One row of an enum's name table.
template <typename E>
struct Named {
  const char* name;
  E value;
};

/// The first name of `value` in `table` ("unknown" when absent).
template <typename E, std::size_t N>
std::string name_of(const std::array<Named<E>, N>& table, E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "unknown";
}

/// The value named `name`; throws "<where>: name = <name> is not one of <allowed>" otherwise.
template <typename E, std::size_t N>
E value_of(const std::array<Named<E>, N>& table, const std::string& name, std::string_view where,
           std::string_view allowed) {
  for (const auto& e : table)
    if (name == e.name) return e.value;
  require(false, where, "name", name, "is not one of " + std::string(allowed));
  return table[0].value;
}

}  // namespace sift::fft::detail
