// SPDX-License-Identifier: GPL-2.0-or-later
// The state, counters and C callbacks both SUNDIALS adapters use (sundials_support.hpp), and
// the accessors of SundialsIntegrator (integrator.hpp) that read them.
#include "sundials_support.hpp"

#include <algorithm>
#include <stdexcept>

#include "../check.hpp"

#if SIFT_CVODE_WORKAROUNDS
#include "vector_ops.hpp"
#endif

namespace sift::sim::detail {

namespace {

void add(SolverStats& to, const SolverStats& s) {
  to.steps += s.steps;
  to.rhs_evals += s.rhs_evals;
  to.jac_evals += s.jac_evals;
  to.error_test_fails += s.error_test_fails;
  to.nonlinear_iters += s.nonlinear_iters;
  to.root_evals += s.root_evals;
}

}  // namespace

AdapterCore::AdapterCore(OdeSystem& s, std::size_t size, std::size_t nroots,
                         [[maybe_unused]] bool fast)
    : sys(s), n(size), roots(nroots), found(nroots, 0) {
  SUNContext c = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
  if (SUNContext_Create(SUN_COMM_NULL, &c) != 0)
    throw std::runtime_error("sim: SUNContext_Create failed");
  ctx.reset(c);
  SUNContext_ClearErrHandlers(c);
  SUNContext_PushErrHandler(c, &AdapterCore::err_cb, user_data());
#else
  if (SUNContext_Create(nullptr, &c) != 0)
    throw std::runtime_error("sim: SUNContext_Create failed");
  ctx.reset(c);
#endif
  y.reset(N_VNew_Serial(static_cast<sunindextype>(size), c));
  if (!y) throw std::runtime_error("sim: N_VNew_Serial failed");
#if SIFT_CVODE_WORKAROUNDS
  if (fast) use_fast_vector_ops(y.get());  // before dky and the integrator clone it
#endif
  N_VConst(0.0, y.get());
  dky.reset(N_VClone(y.get()));
  if (!dky) throw std::runtime_error("sim: N_VClone failed");
}

void AdapterCore::load(std::span<const double> y0) {
  if (y0.size() != n) throw std::invalid_argument("sim: state size mismatch");
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y.get()));
  if (initialised) add(past, current());
}

void AdapterCore::restarted(double t0) {
  tstop = std::numeric_limits<double>::quiet_NaN();  // set it again after a restart
  t = t0;
  initialised = true;
}

StepOutcome AdapterCore::stepped(double at, StepOutcome o) {
  if (error) {
    std::exception_ptr e = error;
    error = nullptr;
    std::rethrow_exception(e);
  }
  t = at;
  if (o == StepOutcome::stop) tstop = std::numeric_limits<double>::quiet_NaN();  // cleared
  return o;
}

void AdapterCore::failed(Status s, const std::string& flag) {
  status = s;
  message = flag + " at t = " + format_value(t) + (message.empty() ? "" : " (" + message + ")");
}

void AdapterCore::copy_dky(std::span<double> out) const {
  const double* p = N_VGetArrayPointer(dky.get());
  std::copy(p, p + n, out.begin());
}

SolverStats AdapterCore::total() const {
  SolverStats s = past;
  if (initialised) add(s, current());
  return s;
}

int AdapterCore::rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* self = static_cast<AdapterCore*>(data);
  try {
    self->sys.rhs(t, self->view(y), self->view(ydot));
    return 0;
  } catch (...) {
    self->error = std::current_exception();
    return -1;
  }
}

int AdapterCore::root_cb(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
  auto* self = static_cast<AdapterCore*>(data);
  try {
    self->sys.roots(t, self->view(y), {g, self->roots});
    return 0;
  } catch (...) {
    self->error = std::current_exception();
    return -1;
  }
}

#if SUNDIALS_VERSION_MAJOR >= 7
void AdapterCore::err_cb(int /*line*/, const char* func, const char* /*file*/, const char* msg,
                         SUNErrCode /*code*/, void* data, SUNContext /*ctx*/) {
  auto* self = static_cast<AdapterCore*>(data);
  self->message = std::string(func != nullptr ? func : "") + ": " + (msg != nullptr ? msg : "");
}
#else
void AdapterCore::err_cb(int /*code*/, const char* module, const char* function, char* msg,
                         void* data) {
  auto* self = static_cast<AdapterCore*>(data);
  self->message = std::string(module != nullptr ? module : "") +
                  "::" + (function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
}
#endif

SundialsIntegrator::SundialsIntegrator(std::unique_ptr<AdapterCore> core)
    : core_(std::move(core)) {}

SundialsIntegrator::~SundialsIntegrator() = default;

double SundialsIntegrator::time() const noexcept { return core_->t; }

std::span<const double> SundialsIntegrator::state() const noexcept {
  return {N_VGetArrayPointer(core_->y.get()), core_->n};
}

std::span<const int> SundialsIntegrator::roots_found() const noexcept { return core_->found; }

SolverStats SundialsIntegrator::stats() const { return core_->total(); }

Status SundialsIntegrator::status() const noexcept { return core_->status; }

const std::string& SundialsIntegrator::message() const noexcept { return core_->message; }

}  // namespace sift::sim::detail
