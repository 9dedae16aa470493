// SPDX-License-Identifier: GPL-2.0-or-later
#include "arrays.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>

namespace sift::python {
namespace {

// Real numbers only: float, integer and boolean dtypes convert; complex, object, strings and
// dates do not (a complex signal would lose its imaginary part without a word).
py::array numeric(const py::handle& value, const char* name) {
  py::array a = py::array::ensure(value);
  if (!a) {
    throw std::invalid_argument(fmt::format("{}: not an array of numbers ({})", name,
                                            std::string(py::str(value.get_type()))));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b') {
    throw std::invalid_argument(fmt::format("{}: dtype {} is not a real number type; give float64",
                                            name, std::string(py::str(a.dtype()))));
  }
  return a;
}

void check_finite(const Doubles& a, const char* name) {
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(p[i])) {
      throw std::invalid_argument(
          fmt::format("{}: {} at sample {}; remove or interpolate non-finite samples first", name,
                      std::isnan(p[i]) ? "NaN" : "Inf", i));
    }
  }
}

}  // namespace

Doubles signal_of(const py::handle& value, const char* name, std::size_t min_size) {
  py::array a = numeric(value, name);
  if (a.ndim() != 1) {
    throw std::invalid_argument(fmt::format(
        "{}: {}-D array where a 1-D signal is meant; pass one channel", name, a.ndim()));
  }
  if (static_cast<std::size_t>(a.size()) < min_size) {
    throw std::invalid_argument(
        fmt::format("{}: {} samples; at least {} needed", name, a.size(), min_size));
  }
  Doubles d = Doubles::ensure(a);
  check_finite(d, name);
  return d;
}

Doubles matrix_of(const py::handle& value, const char* name) {
  py::array a = numeric(value, name);
  if (a.ndim() == 1) a = a.attr("reshape")(1, -1);
  if (a.ndim() != 2) {
    throw std::invalid_argument(
        fmt::format("{}: {}-D array where rows x samples is meant", name, a.ndim()));
  }
  if (a.shape(1) == 0) throw std::invalid_argument(fmt::format("{}: no samples", name));
  Doubles d = Doubles::ensure(a);
  check_finite(d, name);
  return d;
}

double rate_of(double fs, const char* name) {
  if (!(fs > 0.0) || !std::isfinite(fs)) {
    throw std::invalid_argument(fmt::format("{} = {}: a sample rate in Hz, (0, inf)", name, fs));
  }
  return fs;
}

}  // namespace sift::python
