// SPDX-License-Identifier: GPL-2.0-or-later
// NumPy at the binding boundary: checked views of the caller's arrays (no copy when they are
// C-contiguous float64, one conversion otherwise) and arrays that own a C++ result without
// copying it (the result moves into a capsule that the array keeps alive).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace sift::python {

namespace py = pybind11;

/// A C-contiguous float64 array: the caller's own buffer when it already is one.
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// `value` as a 1-D signal of at least `min_size` finite samples; ValueError naming `name`
/// otherwise (wrong dimensions, a dtype that is not a real number, too short, NaN or Inf).
[[nodiscard]] Doubles signal_of(const py::handle& value, const char* name,
                                std::size_t min_size = 1);
/// `value` as a 2-D array (rows x columns) of finite numbers, at least one column; a 1-D array
/// is taken as one row.
[[nodiscard]] Doubles matrix_of(const py::handle& value, const char* name);
/// A sample rate, Hz, (0, inf); ValueError otherwise.
[[nodiscard]] double rate_of(double fs, const char* name = "fs");

[[nodiscard]] inline std::span<const double> span_of(const Doubles& a) {
  return {a.data(), static_cast<std::size_t>(a.size())};
}

/// An array over memory `data` inside `*owner` (shape and strides in elements of T); the array
/// keeps `owner` alive through a capsule, so several arrays can share one C++ result, uncopied.
template <class T, class Owner>
[[nodiscard]] py::array view(const std::shared_ptr<Owner>& owner, const T* data,
                             std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides) {
  auto* held = new std::shared_ptr<Owner>(owner);
  py::capsule keep(held, [](void* p) { delete static_cast<std::shared_ptr<Owner>*>(p); });
  for (auto& s : strides) s *= static_cast<py::ssize_t>(sizeof(T));
  return py::array_t<T>(std::move(shape), std::move(strides), data, keep);
}

/// A 1-D array that takes over `v`.
template <class T>
[[nodiscard]] py::array vector_array(std::vector<T>&& v) {
  auto owner = std::make_shared<std::vector<T>>(std::move(v));
  return view<T>(owner, owner->data(), {static_cast<py::ssize_t>(owner->size())}, {1});
}

}  // namespace sift::python
