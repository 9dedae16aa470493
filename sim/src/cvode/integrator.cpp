// SPDX-License-Identifier: GPL-2.0-or-later
// The only file that calls CVODE. Written against SUNDIALS 6.4.1; differences of 7.x are
// guarded by SUNDIALS_VERSION_MAJOR. The context, vectors and C callbacks are those of
// sundials_support.hpp, shared with the ARKODE adapter. With SIFT_CVODE_WORKAROUNDS the
// vectors, the matrix, the linear solver and the dense output are Sift's (vector_ops.hpp,
// dense_lu.hpp, dense_output.hpp); without it, SUNDIALS' own.
#include "integrator.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "../check.hpp"
#include "sundials_support.hpp"

#if SIFT_CVODE_WORKAROUNDS
#include <optional>

#include "dense_lu.hpp"
#include "dense_output.hpp"
#endif

namespace sift::sim::detail {

namespace {

struct MatrixDeleter {
  void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};

std::string flag_name(long flag) {
  char* raw = CVodeGetReturnFlagName(flag);
  std::string s = raw != nullptr ? raw : "unknown flag";
  std::free(raw);  // CVodeGetReturnFlagName returns malloc'ed memory
  return s;
}

Status status_of(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return Status::too_much_work;
    case CV_TOO_MUCH_ACC:
      return Status::too_much_accuracy;
    case CV_ERR_FAILURE:
      return Status::error_test_failure;
    case CV_CONV_FAILURE:
      return Status::convergence_failure;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
      return Status::rhs_failure;
    default:
      return Status::other_failure;
  }
}

}  // namespace

struct CvodeIntegrator::Impl final : AdapterCore {
  IntegratorOptions opts;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> A;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter> LS;
  std::unique_ptr<void, CvodeDeleter> mem;
#if SIFT_CVODE_WORKAROUNDS
  std::optional<NordsieckOutput> nordsieck;  // dense output y(t) from CVODE's Nordsieck array
#endif

  Impl(OdeSystem& s, std::size_t size, const IntegratorOptions& o)
      : AdapterCore(s, size, o.roots, o.fast_kernels), opts(o) {}

  void check(int flag, const char* what) const {
    if (flag < 0)
      throw std::runtime_error(std::string("sim: ") + what + " failed: " + flag_name(flag));
  }

  void get_dky(double at, int k) const {
    check(CVodeGetDky(mem.get(), at, k, dky.get()), "CVodeGetDky");
  }
#if SIFT_CVODE_WORKAROUNDS
  /// The Nordsieck dense output's questions, answered by CVODE.
  struct Dky final : DkySource {
    const Impl& d;
    explicit Dky(const Impl& i) : d(i) {}
    void get_dky(double at) override { d.get_dky(at, 0); }
    void last_step(double& tn, double& h, int& q) override {
      d.check(CVodeGetCurrentTime(d.mem.get(), &tn), "CVodeGetCurrentTime");
      d.check(CVodeGetLastStep(d.mem.get(), &h), "CVodeGetLastStep");
      d.check(CVodeGetLastOrder(d.mem.get(), &q), "CVodeGetLastOrder");
    }
  };
#endif

  static int jac_cb(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* data,
                    N_Vector /*t1*/, N_Vector /*t2*/, N_Vector /*t3*/) {
    auto* self = static_cast<Impl*>(static_cast<AdapterCore*>(data));
    try {
      self->sys.jacobian(t, self->view(y), {SUNDenseMatrix_Data(J), self->n * self->n});
      return 0;
    } catch (...) {
      self->error = std::current_exception();
      return -1;
    }
  }
  [[nodiscard]] SolverStats current() const override {
    SolverStats s;
    long v = 0;
    void* m = mem.get();
    if (CVodeGetNumSteps(m, &v) == CV_SUCCESS) s.steps = v;
    if (CVodeGetNumRhsEvals(m, &v) == CV_SUCCESS) s.rhs_evals = v;
    if (CVodeGetNumLinRhsEvals(m, &v) == CV_SUCCESS) s.rhs_evals += v;
    if (CVodeGetNumJacEvals(m, &v) == CV_SUCCESS) s.jac_evals = v;
    if (CVodeGetNumErrTestFails(m, &v) == CV_SUCCESS) s.error_test_fails = v;
    if (CVodeGetNumNonlinSolvIters(m, &v) == CV_SUCCESS) s.nonlinear_iters = v;
    if (CVodeGetNumGEvals(m, &v) == CV_SUCCESS) s.root_evals = v;
    return s;
  }
};

CvodeIntegrator::CvodeIntegrator(OdeSystem& sys, std::size_t size, const IntegratorOptions& opts)
    : SundialsIntegrator(std::make_unique<Impl>(sys, size, opts)) {
  auto& d = impl();
  SUNContext ctx = d.ctx.get();
  const auto n = static_cast<sunindextype>(size);
  void* user = d.user_data();  // what the callbacks cast their data to
  d.mem.reset(CVodeCreate(CV_BDF, ctx));
  if (!d.mem) throw std::runtime_error("sim: CVodeCreate failed");
#if SUNDIALS_VERSION_MAJOR < 7
  d.check(CVodeSetErrHandlerFn(d.mem.get(), &AdapterCore::err_cb, user), "CVodeSetErrHandlerFn");
#endif
  d.check(CVodeInit(d.mem.get(), &AdapterCore::rhs_cb, 0.0, d.y.get()), "CVodeInit");
  d.check(CVodeSetUserData(d.mem.get(), user), "CVodeSetUserData");
  d.check(CVodeSStolerances(d.mem.get(), opts.rtol, opts.atol), "CVodeSStolerances");
  d.check(CVodeSetMaxNumSteps(d.mem.get(), opts.max_steps), "CVodeSetMaxNumSteps");
  if (opts.max_step > 0.0) d.check(CVodeSetMaxStep(d.mem.get(), opts.max_step), "CVodeSetMaxStep");
  d.check(CVodeSetStabLimDet(d.mem.get(), opts.stability_limit_detection ? SUNTRUE : SUNFALSE),
          "CVodeSetStabLimDet");
  d.A.reset(SUNDenseMatrix(n, n, ctx));
#if SIFT_CVODE_WORKAROUNDS
  if (d.A && opts.fast_kernels) use_fast_matrix_ops(d.A.get());
  d.LS.reset(opts.fast_kernels ? make_dense_lu(ctx, size)
                               : SUNLinSol_Dense(d.y.get(), d.A.get(), ctx));
#else
  d.LS.reset(SUNLinSol_Dense(d.y.get(), d.A.get(), ctx));
#endif
  if (!d.A || !d.LS) throw std::runtime_error("sim: dense matrix/solver creation failed");
  d.check(CVodeSetLinearSolver(d.mem.get(), d.LS.get(), d.A.get()), "CVodeSetLinearSolver");
  if (opts.lsetup_frequency > 0) {
    d.check(CVodeSetLSetupFrequency(d.mem.get(), opts.lsetup_frequency), "CVodeSetLSetupFrequency");
  }
#if SIFT_CVODE_WORKAROUNDS
  if (opts.fast_kernels && opts.nordsieck_dense_output) d.nordsieck.emplace(d.dky.get(), size);
#endif
  if (opts.analytic_jacobian) d.check(CVodeSetJacFn(d.mem.get(), &Impl::jac_cb), "CVodeSetJacFn");
  if (opts.roots > 0) {
    d.check(CVodeRootInit(d.mem.get(), static_cast<int>(opts.roots), &AdapterCore::root_cb),
            "CVodeRootInit");
    std::vector<int> dir(opts.roots, -1);  // only falls through zero are events
    d.check(CVodeSetRootDirection(d.mem.get(), dir.data()), "CVodeSetRootDirection");
    d.check(CVodeSetNoInactiveRootWarn(d.mem.get()), "CVodeSetNoInactiveRootWarn");
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

CvodeIntegrator::Impl& CvodeIntegrator::impl() const noexcept { return static_cast<Impl&>(*core_); }

void CvodeIntegrator::reset(double t0, std::span<const double> y0) {
  auto& d = impl();
  d.load(y0);
  d.check(CVodeReInit(d.mem.get(), t0, d.y.get()), "CVodeReInit");
  d.restarted(t0);
}

StepOutcome CvodeIntegrator::step(double tstop) {
  auto& d = impl();
  if (tstop != d.tstop) {  // CVODE keeps it until it is reached or reset
    d.check(CVodeSetStopTime(d.mem.get(), tstop), "CVodeSetStopTime");
    d.tstop = tstop;
  }
  sunrealtype t = d.t;
  const int flag = CVode(d.mem.get(), tstop, d.y.get(), &t, CV_ONE_STEP);
#if SIFT_CVODE_WORKAROUNDS
  if (d.nordsieck) d.nordsieck->new_step();
#endif
  const StepOutcome o = d.stepped(t, flag == CV_ROOT_RETURN    ? StepOutcome::root
                                     : flag == CV_TSTOP_RETURN ? StepOutcome::stop
                                     : flag >= 0               ? StepOutcome::step
                                                               : StepOutcome::failure);
  if (o == StepOutcome::root) CVodeGetRootInfo(d.mem.get(), d.found.data());
  if (o == StepOutcome::failure) d.failed(status_of(flag), flag_name(flag));
  return o;
}

void CvodeIntegrator::dense(double t, int k, std::span<double> out) {
  auto& d = impl();
#if SIFT_CVODE_WORKAROUNDS
  if (k == 0 && d.nordsieck) {
    Impl::Dky source(d);
    d.nordsieck->evaluate(t, source, out);
    return;
  }
#endif
  d.get_dky(t, k);
  d.copy_dky(out);
}

long CvodeIntegrator::dense_fallbacks() const noexcept {
#if SIFT_CVODE_WORKAROUNDS
  return impl().nordsieck ? impl().nordsieck->fallbacks() : 0;
#else
  return 0;
#endif
}

long CvodeIntegrator::total_dense_fallbacks() noexcept {
#if SIFT_CVODE_WORKAROUNDS
  return NordsieckOutput::total_fallbacks();
#else
  return 0;
#endif
}

bool CvodeIntegrator::workarounds_built() noexcept { return SIFT_CVODE_WORKAROUNDS != 0; }

double CvodeIntegrator::last_step() const {
  sunrealtype h = 0.0;
  CVodeGetLastStep(impl().mem.get(), &h);
  return h;
}

int CvodeIntegrator::last_order() const {
  int q = 0;
  CVodeGetLastOrder(impl().mem.get(), &q);
  return q;
}

}  // namespace sift::sim::detail
