// SPDX-License-Identifier: GPL-2.0-or-later
// The parts of the extension module sift._sift, one per library (module.cpp joins them).
#pragma once

#include <pybind11/pybind11.h>

namespace sift::python {

void bind_fft(pybind11::module_& m);
void bind_hht(pybind11::module_& m);
void bind_io(pybind11::module_& m);
void bind_sim(pybind11::module_& m);

}  // namespace sift::python
