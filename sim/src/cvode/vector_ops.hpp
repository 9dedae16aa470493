// SPDX-License-Identifier: GPL-2.0-or-later
// Workaround 1 of 3 for Debian's SUNDIALS (built at -O0; SIFT_CVODE_WORKAROUNDS): the serial
// N_Vector's operations compiled with Sift.
//
// Why: on this small system (2n = 14) SUNDIALS' serial vector operations and its dense LU took
// about 70 % of the run time when SUNDIALS is built without optimisation (docs/performance.md).
// CVODE reaches vectors only through their ops table, so the table of a serial vector is pointed
// at the same operations compiled here; the data layout stays SUNDIALS' own (the serial
// vector's content), so nothing else changes. A SUNDIALS built with optimisation does not need
// this: configure with -DSIFT_CVODE_WORKAROUNDS=OFF.
#pragma once

#include <nvector/nvector_serial.h>

namespace sift::sim::detail {

/// The serial vector's data and length, read from its content (no call into SUNDIALS).
inline double* serial_data(N_Vector v) noexcept {
  return static_cast<N_VectorContent_Serial>(v->content)->data;
}
inline sunindextype serial_length(N_Vector v) noexcept {
  return static_cast<N_VectorContent_Serial>(v->content)->length;
}

/// Even lengths 2..kFixedMax (state vectors are [x; ω]) get kernels with the length fixed at
/// compile time; other lengths the general ones.
constexpr int kFixedMax = 24;

/// Points a serial vector's operations at the kernels of vector_ops.cpp (clones copy the
/// table, so do this before CVODE clones the vector).
void use_fast_vector_ops(N_Vector v);

/// The general-length linear combination z = Σ c[j]·X[j] that use_fast_vector_ops installs
/// for lengths without a fixed-size kernel (z may be X[0]).
int general_linear_combination(int nv, sunrealtype* c, N_Vector* X, N_Vector z);

}  // namespace sift::sim::detail
