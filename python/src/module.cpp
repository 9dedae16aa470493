// SPDX-License-Identifier: GPL-2.0-or-later
// sift._sift, the extension module under the Python package sift (python/sift/__init__.py
// holds the documented API). Errors: bad input -> ValueError with the CLI's one-line message
// (sift::io::Error and the CLI's InputError, which derives from it, and std::invalid_argument
// from the libraries); a computation that failed -> RuntimeError (pybind11 maps every other
// std::exception there).
#include <pybind11/pybind11.h>

#include <stdexcept>

#include "bindings.hpp"
#include "pipeline/errors.hpp"
#include "sift/io/error.hpp"
#include "sift/version.hpp"

PYBIND11_MODULE(_sift, m) {
  m.doc() = "Sift's C++ kernels (use the package sift, which documents them)";
  m.attr("__version__") = SIFT_VERSION_STRING;
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sift::io::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const sift::cli::ComputeError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  sift::python::bind_fft(m);
  sift::python::bind_hht(m);
  sift::python::bind_io(m);
  sift::python::bind_sim(m);
}
