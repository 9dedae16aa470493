// SPDX-License-Identifier: GPL-2.0-or-later
// The only file that calls ARKODE (ERKStep). Written against SUNDIALS 6.4.1 (ARKODE 5.4.1);
// differences of 7.x are guarded by SUNDIALS_VERSION_MAJOR. Context, vectors and callbacks are
// those of sundials_support.hpp, as for CVODE.
#include "erk_integrator.hpp"

#include <arkode/arkode.h>
#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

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

struct ErkIntegrator::Impl final : AdapterCore {
  std::unique_ptr<void, ErkDeleter> mem;

  Impl(OdeSystem& s, std::size_t size, const IntegratorOptions& o)
      : AdapterCore(s, size, o.roots, o.fast_kernels) {}

  void check(int flag, const char* what) const {
    if (flag < 0)
      throw std::runtime_error(std::string("sim: ") + what + " failed: " + flag_name(flag));
  }

  [[nodiscard]] SolverStats current() const override {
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

ErkIntegrator::ErkIntegrator(OdeSystem& sys, std::size_t size, const IntegratorOptions& opts)
    : SundialsIntegrator(std::make_unique<Impl>(sys, size, opts)) {
  auto& d = impl();
  void* user = d.user_data();  // what the callbacks cast their data to
  d.mem.reset(ERKStepCreate(&AdapterCore::rhs_cb, 0.0, d.y.get(), d.ctx.get()));
  if (!d.mem) throw std::runtime_error("sim: ERKStepCreate failed");
  void* m = d.mem.get();
#if SUNDIALS_VERSION_MAJOR < 7
  d.check(ERKStepSetErrHandlerFn(m, &AdapterCore::err_cb, user), "ERKStepSetErrHandlerFn");
#endif
  d.check(ERKStepSetUserData(m, user), "ERKStepSetUserData");
  d.check(ERKStepSetTableNum(m, table_id(opts.erk_table)), "ERKStepSetTableNum");
  d.check(ERKStepSStolerances(m, opts.rtol, opts.atol), "ERKStepSStolerances");
  d.check(ERKStepSetMaxNumSteps(m, opts.max_steps), "ERKStepSetMaxNumSteps");
  if (opts.max_step > 0.0) d.check(ERKStepSetMaxStep(m, opts.max_step), "ERKStepSetMaxStep");
  if (opts.roots > 0) {
    d.check(ERKStepRootInit(m, static_cast<int>(opts.roots), &AdapterCore::root_cb),
            "ERKStepRootInit");
    std::vector<int> dir(opts.roots, -1);  // only falls through zero are events
    d.check(ERKStepSetRootDirection(m, dir.data()), "ERKStepSetRootDirection");
    d.check(ERKStepSetNoInactiveRootWarn(m), "ERKStepSetNoInactiveRootWarn");
  }
}

ErkIntegrator::~ErkIntegrator() = default;

ErkIntegrator::Impl& ErkIntegrator::impl() const noexcept { return static_cast<Impl&>(*core_); }

void ErkIntegrator::reset(double t0, std::span<const double> y0) {
  auto& d = impl();
  d.load(y0);
  d.check(ERKStepReInit(d.mem.get(), &AdapterCore::rhs_cb, t0, d.y.get()), "ERKStepReInit");
  d.restarted(t0);
}

StepOutcome ErkIntegrator::step(double tstop) {
  auto& d = impl();
  if (tstop != d.tstop) {  // ARKODE keeps it until it is reached or reset
    d.check(ERKStepSetStopTime(d.mem.get(), tstop), "ERKStepSetStopTime");
    d.tstop = tstop;
  }
  sunrealtype t = d.t;
  const int flag = ERKStepEvolve(d.mem.get(), tstop, d.y.get(), &t, ARK_ONE_STEP);
  const StepOutcome o = d.stepped(t, flag == ARK_ROOT_RETURN    ? StepOutcome::root
                                     : flag == ARK_TSTOP_RETURN ? StepOutcome::stop
                                     : flag >= 0                ? StepOutcome::step
                                                                : StepOutcome::failure);
  if (o == StepOutcome::root) ERKStepGetRootInfo(d.mem.get(), d.found.data());
  if (o == StepOutcome::failure) d.failed(status_of(flag), flag_name(flag));
  return o;
}

void ErkIntegrator::dense(double t, int k, std::span<double> out) {
  auto& d = impl();
  d.check(ERKStepGetDky(d.mem.get(), t, k, d.dky.get()), "ERKStepGetDky");
  d.copy_dky(out);
}

double ErkIntegrator::last_step() const {
  sunrealtype h = 0.0;
  ERKStepGetLastStep(impl().mem.get(), &h);
  return h;
}

}  // namespace sift::sim::detail
