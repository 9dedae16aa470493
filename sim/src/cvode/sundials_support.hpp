// SPDX-License-Identifier: GPL-2.0-or-later
// What the two SUNDIALS adapters share: integrator.cpp (CVODE's BDF) and erk_integrator.cpp
// (ARKODE's explicit Runge-Kutta, ERKStep) keep their context, vectors, counters and C
// callbacks here (AdapterCore), so that both treat an exception, an error message, a restart
// and Sift's fast vector kernels alike. Nothing here calls CVODE or ARKODE themselves.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>

#include <cstddef>
#include <exception>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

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

/// The state of an adapter that does not depend on the integrator, and the C callbacks, whose
/// user data is a pointer to this. The callbacks never let an exception through: they store it
/// and return -1 (unrecoverable), and the adapter's step rethrows it (stepped()).
struct AdapterCore {
  OdeSystem& sys;
  std::size_t n;
  std::size_t roots;
  std::exception_ptr error;
  std::string message;
  Status status = Status::success;
  ContextPtr ctx;
  VectorPtr y, dky;  ///< the state, and the dense output's result
  std::vector<int> found;
  SolverStats past;  ///< counters of earlier runs (a re-initialisation resets the integrator's)
  double t = 0.0;
  double tstop = std::numeric_limits<double>::quiet_NaN();  ///< the stop time the integrator holds
  bool initialised = false;

  /// Makes the context (errors to err_cb) and the vectors, with Sift's vector kernels when
  /// `fast` and the build has them (SIFT_CVODE_WORKAROUNDS; vector_ops.hpp).
  AdapterCore(OdeSystem& s, std::size_t size, std::size_t nroots, bool fast);
  AdapterCore(const AdapterCore&) = delete;
  AdapterCore& operator=(const AdapterCore&) = delete;
  virtual ~AdapterCore() = default;

  /// The integrator's own counters since its last (re)initialisation.
  [[nodiscard]] virtual SolverStats current() const = 0;
  [[nodiscard]] void* user_data() noexcept { return this; }
  [[nodiscard]] std::span<double> view(N_Vector v) const { return {N_VGetArrayPointer(v), n}; }

  /// Before the integrator restarts from y0: copies it into y and banks the counters.
  void load(std::span<const double> y0);
  /// After it restarted at t0.
  void restarted(double t0);
  /// After a step of the integrator that ended at t with outcome o (the adapter's reading of
  /// its flag): rethrows a callback's exception, records t, forgets a stop time reached.
  StepOutcome stepped(double at, StepOutcome o);
  /// After a failed step: the status and the message "<flag> at t = ... (<handler message>)".
  void failed(Status s, const std::string& flag);
  /// dky into out.
  void copy_dky(std::span<double> out) const;
  /// Counters over all runs.
  [[nodiscard]] SolverStats total() const;

  static int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* data);
  static int root_cb(sunrealtype t, N_Vector y, sunrealtype* g, void* data);
#if SUNDIALS_VERSION_MAJOR >= 7
  static void err_cb(int line, const char* func, const char* file, const char* msg, SUNErrCode code,
                     void* data, SUNContext ctx);
#else
  static void err_cb(int code, const char* module, const char* function, char* msg, void* data);
#endif
};

}  // namespace sift::sim::detail
