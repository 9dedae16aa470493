// SPDX-License-Identifier: GPL-2.0-or-later
// Keyword options from Python onto the CLI's argument structs: each struct keeps its own
// defaults (the ones `sift` uses), and only the keywords the caller gave override them.
#pragma once

#include <fmt/core.h>
#include <pybind11/pybind11.h>

#include <functional>
#include <map>
#include <stdexcept>
#include <string>

namespace sift::python {

namespace py = pybind11;

/// Setters by keyword for a struct A.
template <class A>
using Setters = std::map<std::string, std::function<void(A&, const py::handle&)>>;

/// A setter that casts the Python value to the field's type (TypeError -> ValueError naming
/// the keyword).
template <class A, class T>
[[nodiscard]] std::function<void(A&, const py::handle&)> field(T A::*member) {
  return [member](A& a, const py::handle& v) { a.*member = py::cast<T>(v); };
}

/// A setter for a number that must lie in [lo, hi] (the range the CLI's option checks), named
/// as the CLI's option in the message.
template <class A, class T, class F>
[[nodiscard]] std::function<void(A&, const py::handle&)> ranged(const char* option, T lo, T hi,
                                                                F assign) {
  return [=](A& a, const py::handle& v) {
    const auto x = py::cast<T>(v);
    if (!(x >= lo && x <= hi)) {
      throw std::invalid_argument(fmt::format("{} {}: not in [{}, {}]", option, x, lo, hi));
    }
    assign(a, x);
  };
}

/// Applies the non-None entries of `kwargs` to `a`; ValueError for an unknown keyword or a
/// value of the wrong type.
template <class A>
void apply(A& a, const py::dict& kwargs, const Setters<A>& setters, const char* where) {
  for (const auto& [key, value] : kwargs) {
    if (value.is_none()) continue;
    const auto name = py::cast<std::string>(key);
    const auto it = setters.find(name);
    if (it == setters.end()) {
      throw std::invalid_argument(fmt::format("{}: unknown option '{}'", where, name));
    }
    try {
      it->second(a, value);
    } catch (const py::cast_error&) {
      throw std::invalid_argument(
          fmt::format("{}: {} = {} has the wrong type", where, name, std::string(py::repr(value))));
    }
  }
}

}  // namespace sift::python
