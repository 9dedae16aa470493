// SPDX-License-Identifier: GPL-2.0-or-later
// The only file that calls ARKODE (ERKStep). Written against SUNDIALS 6.4.1 (ARKODE 5.4.1);
// differences of 7.x are guarded by SUNDIALS_VERSION_MAJOR. Context, vectors and callbacks are
// those of sundials_support.hpp, as for CVODE.
#include "erk_integrator.hpp"

#include <arkode/arkode.h>
#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../check.hpp"
#include "sundials_support.hpp"

namespace sift::sim::detail {

namespace {

struct ErkDeleter {
  void operator()(void* mem) const noexcept { ERKStepFree(&mem); }
};

std::string flag_name(long flag) {
  char* raw = ERKStepGetReturnFlagName(flag);
  std::string s = raw != nullptr ? raw : "unknown flag";
  std::free(raw);  // ERKStepGetReturnFlagName returns malloc'ed memory
  return s;
}

Status status_of(int flag) {
  switch (flag) {
    case ARK_TOO_MUCH_WORK:
      return Status::too_much_work;
    case ARK_TOO_MUCH_ACC:
      return Status::too_much_accuracy;
    case ARK_ERR_FAILURE:
      return Status::error_test_failure;
    case ARK_RHSFUNC_FAIL:
    case ARK_FIRST_RHSFUNC_ERR:
    case ARK_REPTD_RHSFUNC_ERR:
    case ARK_UNREC_RHSFUNC_ERR:
      return Status::rhs_failure;
    default:
      return Status::other_failure;
  }
}

ARKODE_ERKTableID table_id(ErkTable t) {
  switch (t) {
    case ErkTable::dormand_prince_5:
      return ARKODE_DORMAND_PRINCE_7_4_5;
    case ErkTable::cash_karp_5:
      return ARKODE_CASH_KARP_6_4_5;
    case ErkTable::verner_6:
      return ARKODE_VERNER_8_5_6;
    case ErkTable::fehlberg_8:
      return ARKODE_FEHLBERG_13_7_8;
    case ErkTable::ark436_4:
      return ARKODE_ARK436L2SA_ERK_6_3_4;
  }
  return ARKODE_ARK436L2SA_ERK_6_3_4;
}

}  // namespace

struct ErkIntegrator::Impl : Callbacks {
  IntegratorOptions opts;
  ContextPtr ctx;
  VectorPtr y, dky;
  std::unique_ptr<void, ErkDeleter> mem;
  Status status = Status::success;
  std::vector<int> found;
  SolverStats past;  // counters of earlier runs (ERKStepReInit resets ARKODE's own)
  double t = 0.0;
  double tstop = std::numeric_limits<double>::quiet_NaN();  // the stop time ARKODE holds
  bool initialised = false;

  Impl(OdeSystem& s, std::size_t size, const IntegratorOptions& o)
      : Callbacks(s, size, o.roots), opts(o) {}

  void check(int flag, const char* what) const {
    if (flag < 0)
      throw std::runtime_error(std::string("sim: ") + what + " failed: " + flag_name(flag));
  }

  [[nodiscard]] SolverStats current() const {
    SolverStats s;
    long v = 0;
    void* m = mem.get();
    if (ERKStepGetNumSteps(m, &v) == ARK_SUCCESS) s.steps = v;
    if (ERKStepGetNumRhsEvals(m, &v) == ARK_SUCCESS) s.rhs_evals = v;
    if (ERKStepGetNumErrTestFails(m, &v) == ARK_SUCCESS) s.error_test_fails = v;
    if (ERKStepGetNumGEvals(m, &v) == ARK_SUCCESS) s.root_evals = v;
    return s;
  }
};

namespace {
void add(SolverStats& to, const SolverStats& s) {
  to.steps += s.steps;
  to.rhs_evals += s.rhs_evals;
  to.error_test_fails += s.error_test_fails;
  to.root_evals += s.root_evals;
}
}  // namespace

ErkIntegrator::ErkIntegrator(OdeSystem& sys, std::size_t size, const IntegratorOptions& opts)
    : impl_(std::make_unique<Impl>(sys, size, opts)) {
  auto& d = *impl_;
  d.ctx = make_context(d);
  d.y = make_vector(d.ctx.get(), size, opts.fast_kernels);
  d.dky.reset(N_VClone(d.y.get()));
  if (!d.dky) throw std::runtime_error("sim: N_VClone failed");
  void* user = static_cast<Callbacks*>(&d);
  d.mem.reset(ERKStepCreate(&Callbacks::rhs_cb, 0.0, d.y.get(), d.ctx.get()));
  if (!d.mem) throw std::runtime_error("sim: ERKStepCreate failed");
  void* m = d.mem.get();
#if SUNDIALS_VERSION_MAJOR < 7
  d.check(ERKStepSetErrHandlerFn(m, &Callbacks::err_cb, user), "ERKStepSetErrHandlerFn");
#endif
  d.check(ERKStepSetUserData(m, user), "ERKStepSetUserData");
  d.check(ERKStepSetTableNum(m, table_id(opts.erk_table)), "ERKStepSetTableNum");
  d.check(ERKStepSStolerances(m, opts.rtol, opts.atol), "ERKStepSStolerances");
  d.check(ERKStepSetMaxNumSteps(m, opts.max_steps), "ERKStepSetMaxNumSteps");
  if (opts.max_step > 0.0) d.check(ERKStepSetMaxStep(m, opts.max_step), "ERKStepSetMaxStep");
  if (opts.roots > 0) {
    d.check(ERKStepRootInit(m, static_cast<int>(opts.roots), &Callbacks::root_cb),
            "ERKStepRootInit");
    std::vector<int> dir(opts.roots, -1);  // only falls through zero are events
    d.check(ERKStepSetRootDirection(m, dir.data()), "ERKStepSetRootDirection");
    d.check(ERKStepSetNoInactiveRootWarn(m), "ERKStepSetNoInactiveRootWarn");
    d.found.assign(opts.roots, 0);
  }
}

ErkIntegrator::~ErkIntegrator() = default;

void ErkIntegrator::reset(double t0, std::span<const double> y0) {
  auto& d = *impl_;
  if (y0.size() != d.n) throw std::invalid_argument("sim: state size mismatch");
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(d.y.get()));
  if (d.initialised) add(d.past, d.current());
  d.check(ERKStepReInit(d.mem.get(), &Callbacks::rhs_cb, t0, d.y.get()), "ERKStepReInit");
  d.tstop = std::numeric_limits<double>::quiet_NaN();  // set it again after a restart
  d.t = t0;
  d.initialised = true;
}

StepOutcome ErkIntegrator::step(double tstop) {
  auto& d = *impl_;
  if (tstop != d.tstop) {  // ARKODE keeps it until it is reached or reset
    d.check(ERKStepSetStopTime(d.mem.get(), tstop), "ERKStepSetStopTime");
    d.tstop = tstop;
  }
  sunrealtype t = d.t;
  const int flag = ERKStepEvolve(d.mem.get(), tstop, d.y.get(), &t, ARK_ONE_STEP);
  d.rethrow_pending();
  d.t = t;
  if (flag == ARK_ROOT_RETURN) {
    ERKStepGetRootInfo(d.mem.get(), d.found.data());
    return StepOutcome::root;
  }
  if (flag == ARK_TSTOP_RETURN) {
    d.tstop = std::numeric_limits<double>::quiet_NaN();  // ARKODE has cleared it
    return StepOutcome::stop;
  }
  if (flag >= 0) return StepOutcome::step;
  d.status = status_of(flag);
  d.message = flag_name(flag) + " at t = " + format_value(t) +
              (d.message.empty() ? "" : " (" + d.message + ")");
  return StepOutcome::failure;
}

double ErkIntegrator::time() const noexcept { return impl_->t; }

std::span<const double> ErkIntegrator::state() const noexcept {
  return {N_VGetArrayPointer(impl_->y.get()), impl_->n};
}

void ErkIntegrator::dense(double t, int k, std::span<double> out) {
  auto& d = *impl_;
  d.check(ERKStepGetDky(d.mem.get(), t, k, d.dky.get()), "ERKStepGetDky");
  const double* p = N_VGetArrayPointer(d.dky.get());
  std::copy(p, p + d.n, out.begin());
}

std::span<const int> ErkIntegrator::roots_found() const noexcept { return impl_->found; }

SolverStats ErkIntegrator::stats() const {
  SolverStats s = impl_->past;
  if (impl_->initialised) add(s, impl_->current());
  return s;
}

double ErkIntegrator::last_step() const {
  sunrealtype h = 0.0;
  ERKStepGetLastStep(impl_->mem.get(), &h);
  return h;
}

Status ErkIntegrator::status() const noexcept { return impl_->status; }

const std::string& ErkIntegrator::message() const noexcept { return impl_->message; }

}  // namespace sift::sim::detail
