// SPDX-License-Identifier: GPL-2.0-or-later
// What the two SUNDIALS adapters share: integrator.cpp (CVODE's BDF) and erk_integrator.cpp
// (ARKODE's explicit Runge-Kutta, ERKStep) make their context, vectors and C callbacks here,
// so that both treat an exception, an error message and Sift's fast vector kernels alike.
// Nothing here calls CVODE or ARKODE themselves.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>

#include <cstddef>
#include <exception>
#include <memory>
#include <span>
#include <string>
#include <type_traits>

#include "integrator.hpp"

namespace sift::sim::detail {

struct ContextDeleter {
  void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;

/// The problem as the C callbacks see it (their user data is a pointer to this). The callbacks
/// never let an exception through: they store it and return -1 (unrecoverable), and the
/// adapter rethrows it from step() (rethrow_pending()).
struct Callbacks {
  OdeSystem& sys;
  std::size_t n;
  std::size_t roots;
  std::exception_ptr error;
  std::string message;

  Callbacks(OdeSystem& s, std::size_t size, std::size_t nroots) : sys(s), n(size), roots(nroots) {}

  [[nodiscard]] std::span<double> view(N_Vector v) const { return {N_VGetArrayPointer(v), n}; }
  void rethrow_pending();

  static int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* data);
  static int root_cb(sunrealtype t, N_Vector y, sunrealtype* g, void* data);
#if SUNDIALS_VERSION_MAJOR >= 7
  static void err_cb(int line, const char* func, const char* file, const char* msg, SUNErrCode code,
                     void* data, SUNContext ctx);
#else
  static void err_cb(int code, const char* module, const char* function, char* msg, void* data);
#endif
};

/// A SUNDIALS context whose errors go to `cb` (SUNDIALS 7: the context's handler; 6.x sets the
/// handler per integrator, with the same Callbacks::err_cb).
ContextPtr make_context(Callbacks& cb);

/// A serial vector of length n, zeroed; with Sift's vector kernels when `fast` and the build
/// has them (SIFT_CVODE_WORKAROUNDS; vector_ops.hpp), before any integrator clones it.
VectorPtr make_vector(SUNContext ctx, std::size_t n, bool fast);

}  // namespace sift::sim::detail
