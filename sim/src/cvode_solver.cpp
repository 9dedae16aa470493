// SPDX-License-Identifier: GPL-2.0-or-later
// The only file that includes SUNDIALS. Written against SUNDIALS 6.4.1; differences of 7.x
// are guarded by SUNDIALS_VERSION_MAJOR. C callbacks never let an exception through: they
// store it and return -1 (unrecoverable), and step() rethrows it.
#include "cvode_solver.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace sift::sim::detail {

namespace {

struct ContextDeleter {
  void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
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

// --- Optimised kernels ---------------------------------------------------------------------
// Debian's SUNDIALS 6.4.1 is built without optimisation (-O0: every local lives on the stack),
// and on this small system (2n = 14) its serial vector operations and its dense LU took about
// 70 % of the run time. CVODE only ever reaches vectors, matrices and linear solvers through
// their ops tables, so the serial vector's ops and the dense matrix's are pointed at the same
// operations compiled here, and the linear solver is a dense LU with partial pivoting (the
// algorithm of SUNLinSol_Dense: same pivots, same elimination order) in this file. The data
// layout is SUNDIALS' own (the serial vector's and the dense matrix's content), so nothing else
// changes.

inline double* data(N_Vector v) noexcept {
  return static_cast<N_VectorContent_Serial>(v->content)->data;
}
inline sunindextype length(N_Vector v) noexcept {
  return static_cast<N_VectorContent_Serial>(v->content)->length;
}
inline SUNMatrixContent_Dense dense(SUNMatrix A) noexcept {
  return static_cast<SUNMatrixContent_Dense>(A->content);
}

/// Loop length: N when fixed at compile time (N > 0), else the vector's own.
template <int N>
inline sunindextype size(N_Vector v) noexcept {
  if constexpr (N > 0) {
    return N;
  } else {
    return length(v);
  }
}

constexpr int kFixedMax = 24;

template <int N>
using Vec = Eigen::Map<Eigen::Matrix<double, (N > 0 ? N : Eigen::Dynamic), 1>>;
template <int N>
using CVec = Eigen::Map<const Eigen::Matrix<double, (N > 0 ? N : Eigen::Dynamic), 1>>;

// Eigen maps with the length fixed at compile time give explicit SIMD code (the compiler's
// auto-vectoriser gives up on these short loops for fear of aliasing). All the operations are
// element-wise, so an output that is also an input (CVODE does that) is fine.
template <int N>
Vec<N> vec(N_Vector v) noexcept {
  return Vec<N>(data(v), size<N>(v));
}
template <int N>
CVec<N> cvec(N_Vector v) noexcept {
  return CVec<N>(data(v), size<N>(v));
}

template <int N>
void fast_linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  if (a == 1.0 && b == 1.0) {  // CVODE's prediction: 15 of these per step at order 5
    vec<N>(z) = cvec<N>(x) + cvec<N>(y);
    return;
  }
  vec<N>(z) = a * cvec<N>(x) + b * cvec<N>(y);
}
template <int N>
void fast_const(sunrealtype c, N_Vector z) {
  vec<N>(z).setConstant(c);
}
template <int N>
void fast_prod(N_Vector x, N_Vector y, N_Vector z) {
  vec<N>(z) = cvec<N>(x).cwiseProduct(cvec<N>(y));
}
template <int N>
void fast_div(N_Vector x, N_Vector y, N_Vector z) {
  vec<N>(z) = cvec<N>(x).cwiseQuotient(cvec<N>(y));
}
template <int N>
void fast_scale(sunrealtype c, N_Vector x, N_Vector z) {
  vec<N>(z) = c * cvec<N>(x);
}
template <int N>
void fast_abs(N_Vector x, N_Vector z) {
  vec<N>(z) = cvec<N>(x).cwiseAbs();
}
template <int N>
void fast_inv(N_Vector x, N_Vector z) {
  vec<N>(z) = cvec<N>(x).cwiseInverse();
}
template <int N>
void fast_add_const(N_Vector x, sunrealtype b, N_Vector z) {
  vec<N>(z) = cvec<N>(x).array() + b;
}
template <int N>
sunrealtype fast_dot(N_Vector x, N_Vector y) {
  return cvec<N>(x).dot(cvec<N>(y));
}
template <int N>
sunrealtype fast_max_norm(N_Vector x) {
  return cvec<N>(x).cwiseAbs().maxCoeff();
}
template <int N>
sunrealtype fast_wsqr_sum(N_Vector x, N_Vector w) {
  return cvec<N>(x).cwiseProduct(cvec<N>(w)).squaredNorm();
}
template <int N>
sunrealtype fast_wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(fast_wsqr_sum<N>(x, w) / static_cast<double>(size<N>(x)));
}
template <int N>
sunrealtype fast_wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const double* xp = data(x);
  const double* wp = data(w);
  const double* ip = data(id);
  const sunindextype n = size<N>(x);
  double s = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    if (ip[i] > 0.0) {
      const double p = xp[i] * wp[i];
      s += p * p;
    }
  }
  return s;
}
template <int N>
sunrealtype fast_wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(fast_wsqr_sum_mask<N>(x, w, id) / static_cast<double>(size<N>(x)));
}
template <int N>
sunrealtype fast_min(N_Vector x) {
  return cvec<N>(x).minCoeff();
}
template <int N>
void fast_compare(sunrealtype c, N_Vector x, N_Vector z) {
  const double* xp = data(x);
  double* zp = data(z);
  const sunindextype n = size<N>(x);
  for (sunindextype i = 0; i < n; ++i) zp[i] = std::abs(xp[i]) >= c ? 1.0 : 0.0;
}
template <int N>
sunbooleantype fast_inv_test(N_Vector x, N_Vector z) {
  const double* xp = data(x);
  double* zp = data(z);
  const sunindextype n = size<N>(x);
  bool ok = true;
  for (sunindextype i = 0; i < n; ++i) {
    if (xp[i] == 0.0) {
      ok = false;
    } else {
      zp[i] = 1.0 / xp[i];
    }
  }
  return ok ? SUNTRUE : SUNFALSE;
}
template <int N>
int fast_linear_combination(int nv, sunrealtype* c, N_Vector* X, N_Vector z) {
  auto zv = vec<N>(z);
  if (nv == 1) {
    zv = c[0] * cvec<N>(X[0]);
    return 0;
  }
  // z may be X[0] (CVODE does that): its first assignment reads X[0] element by element.
  zv = c[0] * cvec<N>(X[0]) + c[1] * cvec<N>(X[1]);
  for (int j = 2; j < nv; ++j) zv += c[j] * cvec<N>(X[j]);
  return 0;
}
template <int N>
int fast_scale_add_multi(int nv, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const auto xv = cvec<N>(x);
  for (int j = 0; j < nv; ++j) vec<N>(Z[j]) = a[j] * xv + cvec<N>(Y[j]);
  return 0;
}
template <int N>
int fast_dot_multi(int nv, N_Vector x, N_Vector* Y, sunrealtype* d) {
  for (int j = 0; j < nv; ++j) d[j] = fast_dot<N>(x, Y[j]);
  return 0;
}
template <int N>
int fast_linear_sum_array(int nv, sunrealtype a, N_Vector* X, sunrealtype b, N_Vector* Y,
                          N_Vector* Z) {
  for (int j = 0; j < nv; ++j) fast_linear_sum<N>(a, X[j], b, Y[j], Z[j]);
  return 0;
}
template <int N>
int fast_scale_array(int nv, sunrealtype* c, N_Vector* X, N_Vector* Z) {
  for (int j = 0; j < nv; ++j) fast_scale<N>(c[j], X[j], Z[j]);
  return 0;
}
template <int N>
int fast_const_array(int nv, sunrealtype c, N_Vector* Z) {
  for (int j = 0; j < nv; ++j) fast_const<N>(c, Z[j]);
  return 0;
}
template <int N>
int fast_wrms_norm_array(int nv, N_Vector* X, N_Vector* W, sunrealtype* m) {
  for (int j = 0; j < nv; ++j) m[j] = fast_wrms_norm<N>(X[j], W[j]);
  return 0;
}

template <int N>
void install_vector_ops(N_Vector_Ops o) {
  o->nvlinearsum = fast_linear_sum<N>;
  o->nvconst = fast_const<N>;
  o->nvprod = fast_prod<N>;
  o->nvdiv = fast_div<N>;
  o->nvscale = fast_scale<N>;
  o->nvabs = fast_abs<N>;
  o->nvinv = fast_inv<N>;
  o->nvaddconst = fast_add_const<N>;
  o->nvdotprod = fast_dot<N>;
  o->nvmaxnorm = fast_max_norm<N>;
  o->nvwrmsnorm = fast_wrms_norm<N>;
  o->nvwrmsnormmask = fast_wrms_norm_mask<N>;
  o->nvmin = fast_min<N>;
  o->nvcompare = fast_compare<N>;
  o->nvinvtest = fast_inv_test<N>;
  o->nvlinearcombination = fast_linear_combination<N>;
  o->nvscaleaddmulti = fast_scale_add_multi<N>;
  o->nvdotprodmulti = fast_dot_multi<N>;
  o->nvlinearsumvectorarray = fast_linear_sum_array<N>;
  o->nvscalevectorarray = fast_scale_array<N>;
  o->nvconstvectorarray = fast_const_array<N>;
  o->nvwrmsnormvectorarray = fast_wrms_norm_array<N>;
  o->nvdotprodlocal = fast_dot<N>;
  o->nvmaxnormlocal = fast_max_norm<N>;
  o->nvminlocal = fast_min<N>;
  o->nvinvtestlocal = fast_inv_test<N>;
  o->nvwsqrsumlocal = fast_wsqr_sum<N>;
  o->nvwsqrsummasklocal = fast_wsqr_sum_mask<N>;
}

template <int... K>
bool install_fixed(sunindextype n, N_Vector_Ops o, std::integer_sequence<int, K...> /*sizes*/) {
  return ((n == 2 * (K + 1) ? (install_vector_ops<2 * (K + 1)>(o), true) : false) || ...);
}

/// Points a serial vector's operations at the kernels above (clones copy the table), with
/// the length fixed at compile time for the even sizes 2..kFixedMax (state vectors are [x; ω]).
void use_fast_vector_ops(N_Vector v) {
  if (!install_fixed(length(v), v->ops, std::make_integer_sequence<int, kFixedMax / 2>{}))
    install_vector_ops<0>(v->ops);
}

// --- Dense output from the Nordsieck array -----------------------------------------------
// CVodeGetDky(t, 0) returns y(t) = Σ_{j=0..q} s^j·zn[j], s = (t − tn)/h, computed as one
// N_VLinearCombination over (zn[q], …, zn[0]) with the coefficients (s^q, …, s, 1), each s^j
// a product of j factors s. Called once into a vector whose linear-combination operation
// notes its arguments, it names CVODE's Nordsieck vectors (allocated once per integrator and
// updated in place). Each output row after that is the same combination made here, bit for
// bit, without GetDky's -O0 argument checks and coefficient loops (a tenth of a 10 kHz
// sweep). dense() compares the two regularly and falls back to CVodeGetDky on any mismatch.
constexpr int kMaxNordsieck = 6;  // BDF order <= 5

struct NordsieckProbe {
  std::array<N_Vector, kMaxNordsieck> zn{};  // zn[j], j = 0..count-1
  int count = 0;
};
thread_local NordsieckProbe* t_probe = nullptr;
std::atomic<long> g_dense_fallbacks{0};  // over every integrator of the process

int probing_linear_combination(int nv, sunrealtype* c, N_Vector* X, N_Vector z) {
  if (t_probe != nullptr && nv >= 1 && nv <= kMaxNordsieck) {
    for (int i = 0; i < nv; ++i) t_probe->zn[static_cast<std::size_t>(nv - 1 - i)] = X[i];
    t_probe->count = nv;
  }
  return fast_linear_combination<0>(nv, c, X, z);
}

// Dense matrix operations CVODE's linear-solver interface uses (column-major M x N).
int fast_mat_zero(SUNMatrix A) {
  double* a = dense(A)->data;
  std::fill(a, a + dense(A)->ldata, 0.0);
  return 0;
}
int fast_mat_copy(SUNMatrix A, SUNMatrix B) {
  const double* a = dense(A)->data;
  std::copy(a, a + dense(A)->ldata, dense(B)->data);
  return 0;
}
int fast_mat_scale_add_i(sunrealtype c, SUNMatrix A) {  // A = c·A + I
  double* a = dense(A)->data;
  const sunindextype m = dense(A)->M;
  const sunindextype n = dense(A)->N;
  for (sunindextype j = 0; j < n; ++j) {
    double* col = a + j * m;
    for (sunindextype i = 0; i < m; ++i) col[i] *= c;
    if (j < m) col[j] += 1.0;
  }
  return 0;
}
void use_fast_matrix_ops(SUNMatrix A);
SUNMatrix fast_mat_clone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(dense(A)->M, dense(A)->N, A->sunctx);
  if (B != nullptr) use_fast_matrix_ops(B);
  return B;
}
void use_fast_matrix_ops(SUNMatrix A) {
  A->ops->zero = fast_mat_zero;
  A->ops->copy = fast_mat_copy;
  A->ops->scaleaddi = fast_mat_scale_add_i;
  A->ops->clone = fast_mat_clone;
}

/// Dense LU with partial pivoting, as SUNLinSol_Dense (SUNDlsMat_denseGETRF: same pivots,
/// same elimination order; the factors overwrite the matrix). CVODE keeps one factorisation
/// for many Newton solves (82 setups against 5300 solves per simulated second in the sweep),
/// so the setup also forms the inverse from the factors, and a solve is one matrix-vector
/// product, free of the serial dependency chain of two triangular substitutions.
struct DenseLu {
  std::vector<sunindextype> pivots;
  std::vector<double> inv_diag;  // 1 / U(k, k)
  std::vector<double> inverse;   // column-major n × n
  std::vector<double> scratch;
  sunindextype last_flag = 0;
};

DenseLu& lu_of(SUNLinearSolver S) { return *static_cast<DenseLu*>(S->content); }

SUNLinearSolver_Type lu_type(SUNLinearSolver /*S*/) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID lu_id(SUNLinearSolver /*S*/) { return SUNLINEARSOLVER_CUSTOM; }
int lu_initialize(SUNLinearSolver S) {
  lu_of(S).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

/// x := A⁻¹ x from the factors in `a` (row interchanges, unit-lower L, then U).
template <int N>
void lu_substitute(const double* __restrict a, const sunindextype* __restrict pivots,
                   const double* __restrict inv_diag, sunindextype size, double* __restrict x) {
  const sunindextype n = N > 0 ? N : size;
  for (sunindextype k = 0; k < n; ++k) {
    if (pivots[k] != k) std::swap(x[k], x[pivots[k]]);
  }
  for (sunindextype k = 0; k < n - 1; ++k) {
    const double* ck = a + k * n;
    const double xk = x[k];
    for (sunindextype i = k + 1; i < n; ++i) x[i] -= ck[i] * xk;
  }
  for (sunindextype k = n - 1; k >= 0; --k) {
    const double* ck = a + k * n;
    x[k] *= inv_diag[k];
    const double xk = x[k];
    for (sunindextype i = 0; i < k; ++i) x[i] -= ck[i] * xk;
  }
}

template <int N>
int lu_setup(SUNLinearSolver S, SUNMatrix A) {
  DenseLu& lu = lu_of(S);
  const sunindextype n = N > 0 ? N : dense(A)->N;
  double* a = dense(A)->data;
  for (sunindextype k = 0; k < n; ++k) {
    double* ck = a + k * n;
    sunindextype p = k;
    for (sunindextype i = k + 1; i < n; ++i) {
      if (std::abs(ck[i]) > std::abs(ck[p])) p = i;
    }
    lu.pivots[static_cast<std::size_t>(k)] = p;
    if (ck[p] == 0.0) {
      lu.last_flag = k + 1;  // recoverable, as SUNLinSol_Dense reports a zero pivot
      return SUNLS_LUFACT_FAIL;
    }
    if (p != k) {
      for (sunindextype j = 0; j < n; ++j) std::swap(a[j * n + k], a[j * n + p]);
    }
    const double inv = 1.0 / ck[k];
    lu.inv_diag[static_cast<std::size_t>(k)] = inv;
    for (sunindextype i = k + 1; i < n; ++i) ck[i] *= inv;
    for (sunindextype j = k + 1; j < n; ++j) {
      double* cj = a + j * n;
      const double akj = cj[k];
      if (akj == 0.0) continue;
      for (sunindextype i = k + 1; i < n; ++i) cj[i] -= akj * ck[i];
    }
  }
  // A⁻¹ = U⁻¹ L⁻¹ P, column by column: each column of the identity through the row
  // interchanges and the two triangular substitutions.
  std::fill(lu.inverse.begin(), lu.inverse.end(), 0.0);
  for (sunindextype j = 0; j < n; ++j) {
    double* col = lu.inverse.data() + j * n;
    col[j] = 1.0;
    lu_substitute<N>(a, lu.pivots.data(), lu.inv_diag.data(), n, col);
  }
  lu.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

template <int N>
int lu_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype /*tol*/) {
  DenseLu& lu = lu_of(S);
  const sunindextype n = N > 0 ? N : dense(A)->N;
  constexpr int M = N > 0 ? N : Eigen::Dynamic;
  Eigen::Map<Eigen::Matrix<double, M, 1>> rhs(lu.scratch.data(), n);
  rhs = CVec<N>(data(b), n);  // x may be b
  const Eigen::Map<const Eigen::Matrix<double, M, M>> inverse(lu.inverse.data(), n, n);
  Vec<N>(data(x), n).noalias() = inverse.lazyProduct(rhs);
  lu.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}
sunindextype lu_last_flag(SUNLinearSolver S) { return lu_of(S).last_flag; }
int lu_space(SUNLinearSolver S, long* lrw, long* liw) {
  *liw = static_cast<long>(lu_of(S).pivots.size()) + 2;
  *lrw = static_cast<long>(lu_of(S).inverse.size() + 2 * lu_of(S).scratch.size());
  return SUNLS_SUCCESS;
}
int lu_free(SUNLinearSolver S) {
  if (S == nullptr) return SUNLS_SUCCESS;
  delete static_cast<DenseLu*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

template <int... K>
bool install_lu_fixed(sunindextype n, SUNLinearSolver_Ops o,
                      std::integer_sequence<int, K...> /*sizes*/) {
  const auto set = [o]<int M>(std::integral_constant<int, M>) {
    o->setup = lu_setup<M>;
    o->solve = lu_solve<M>;
    return true;
  };
  return ((n == 2 * (K + 1) && set(std::integral_constant<int, 2 * (K + 1)>{})) || ...);
}

SUNLinearSolver make_dense_lu(SUNContext ctx, std::size_t n) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (S == nullptr) return nullptr;
  S->ops->gettype = lu_type;
  S->ops->getid = lu_id;
  S->ops->initialize = lu_initialize;
  if (!install_lu_fixed(static_cast<sunindextype>(n), S->ops,
                        std::make_integer_sequence<int, kFixedMax / 2>{})) {
    S->ops->setup = lu_setup<0>;
    S->ops->solve = lu_solve<0>;
  }
  S->ops->lastflag = lu_last_flag;
  S->ops->space = lu_space;
  S->ops->free = lu_free;
  auto* lu = new DenseLu;
  lu->pivots.resize(n);
  lu->inv_diag.resize(n);
  lu->inverse.resize(n * n);
  lu->scratch.resize(n);
  S->content = lu;
  return S;
}

}  // namespace

struct CvodeIntegrator::Impl {
  OdeSystem& sys;
  std::size_t n;
  IntegratorOptions opts;
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> ctx;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y, dky;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> A;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter> LS;
  std::unique_ptr<void, CvodeDeleter> mem;
  std::exception_ptr error;
  std::string message;
  Status status = Status::success;
  std::vector<int> found;
  NordsieckProbe nordsieck;  // CVODE's zn[0..count-1], once named by a probed CVodeGetDky
  bool nordsieck_on = false;
  bool step_known = false;  // tn, h, q of the last step read (reset by every step)
  double tn = 0.0, h = 0.0;
  int q = 0;
  long dense_calls = 0, dense_fallbacks = 0;
  std::vector<double> reference;  // CVodeGetDky's answer for the periodic comparison
  int (*combine)(int, sunrealtype*, N_Vector*, N_Vector) = nullptr;  // the sized kernel
  SolverStats past;  // counters of earlier runs (CVodeReInit resets CVODE's own)
  double t = 0.0;
  double tstop = std::numeric_limits<double>::quiet_NaN();  // the stop time CVODE holds
  bool initialised = false;

  Impl(OdeSystem& s, std::size_t size, const IntegratorOptions& o) : sys(s), n(size), opts(o) {}

  void check(int flag, const char* what) const {
    if (flag < 0)
      throw std::runtime_error(std::string("sim: ") + what + " failed: " + flag_name(flag));
  }

  std::span<double> view(N_Vector v) const { return {N_VGetArrayPointer(v), n}; }

  static int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->sys.rhs(t, self->view(y), self->view(ydot));
      return 0;
    } catch (...) {
      self->error = std::current_exception();
      return -1;
    }
  }
  static int jac_cb(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* data,
                    N_Vector /*t1*/, N_Vector /*t2*/, N_Vector /*t3*/) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->sys.jacobian(t, self->view(y), {SUNDenseMatrix_Data(J), self->n * self->n});
      return 0;
    } catch (...) {
      self->error = std::current_exception();
      return -1;
    }
  }
  static int root_cb(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->sys.roots(t, self->view(y), {g, self->opts.roots});
      return 0;
    } catch (...) {
      self->error = std::current_exception();
      return -1;
    }
  }
#if SUNDIALS_VERSION_MAJOR >= 7
  static void err_cb(int /*line*/, const char* func, const char* /*file*/, const char* msg,
                     SUNErrCode /*code*/, void* data, SUNContext /*ctx*/) {
    auto* self = static_cast<Impl*>(data);
    self->message = std::string(func != nullptr ? func : "") + ": " + (msg != nullptr ? msg : "");
  }
#else
  static void err_cb(int /*code*/, const char* module, const char* function, char* msg,
                     void* data) {
    auto* self = static_cast<Impl*>(data);
    self->message = std::string(module != nullptr ? module : "") +
                    "::" + (function != nullptr ? function : "") + ": " +
                    (msg != nullptr ? msg : "");
  }
#endif

  void accumulate() {
    if (!initialised) return;
    const SolverStats s = current();
    past.steps += s.steps;
    past.rhs_evals += s.rhs_evals;
    past.jac_evals += s.jac_evals;
    past.error_test_fails += s.error_test_fails;
    past.nonlinear_iters += s.nonlinear_iters;
    past.root_evals += s.root_evals;
  }

  [[nodiscard]] SolverStats current() const {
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
    : impl_(std::make_unique<Impl>(sys, size, opts)) {
  auto& d = *impl_;
  SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
  if (SUNContext_Create(SUN_COMM_NULL, &ctx) != 0)
    throw std::runtime_error("sim: SUNContext_Create failed");
#else
  if (SUNContext_Create(nullptr, &ctx) != 0)
    throw std::runtime_error("sim: SUNContext_Create failed");
#endif
  d.ctx.reset(ctx);
#if SUNDIALS_VERSION_MAJOR >= 7
  SUNContext_ClearErrHandlers(ctx);
  SUNContext_PushErrHandler(ctx, &Impl::err_cb, &d);
#endif
  const auto n = static_cast<sunindextype>(size);
  d.y.reset(N_VNew_Serial(n, ctx));
  if (!d.y) throw std::runtime_error("sim: N_VNew_Serial failed");
  if (opts.fast_kernels) use_fast_vector_ops(d.y.get());  // before CVodeInit clones it
  d.dky.reset(N_VClone(d.y.get()));
  if (!d.dky) throw std::runtime_error("sim: N_VClone failed");
  N_VConst(0.0, d.y.get());
  d.mem.reset(CVodeCreate(CV_BDF, ctx));
  if (!d.mem) throw std::runtime_error("sim: CVodeCreate failed");
#if SUNDIALS_VERSION_MAJOR < 7
  d.check(CVodeSetErrHandlerFn(d.mem.get(), &Impl::err_cb, &d), "CVodeSetErrHandlerFn");
#endif
  d.check(CVodeInit(d.mem.get(), &Impl::rhs_cb, 0.0, d.y.get()), "CVodeInit");
  d.check(CVodeSetUserData(d.mem.get(), &d), "CVodeSetUserData");
  d.check(CVodeSStolerances(d.mem.get(), opts.rtol, opts.atol), "CVodeSStolerances");
  d.check(CVodeSetMaxNumSteps(d.mem.get(), opts.max_steps), "CVodeSetMaxNumSteps");
  if (opts.max_step > 0.0) d.check(CVodeSetMaxStep(d.mem.get(), opts.max_step), "CVodeSetMaxStep");
  d.check(CVodeSetStabLimDet(d.mem.get(), opts.stability_limit_detection ? SUNTRUE : SUNFALSE),
          "CVodeSetStabLimDet");
  d.A.reset(SUNDenseMatrix(n, n, ctx));
  if (d.A && opts.fast_kernels) use_fast_matrix_ops(d.A.get());
  d.LS.reset(opts.fast_kernels ? make_dense_lu(ctx, size)
                               : SUNLinSol_Dense(d.y.get(), d.A.get(), ctx));
  if (!d.A || !d.LS) throw std::runtime_error("sim: dense matrix/solver creation failed");
  d.check(CVodeSetLinearSolver(d.mem.get(), d.LS.get(), d.A.get()), "CVodeSetLinearSolver");
  if (opts.lsetup_frequency > 0) {
    d.check(CVodeSetLSetupFrequency(d.mem.get(), opts.lsetup_frequency), "CVodeSetLSetupFrequency");
  }
  d.nordsieck_on = opts.fast_kernels && opts.nordsieck_dense_output;
  if (d.nordsieck_on) {
    d.combine = d.dky->ops->nvlinearcombination;
    d.dky->ops->nvlinearcombination = probing_linear_combination;
    d.reference.resize(size);
  }
  if (opts.analytic_jacobian) d.check(CVodeSetJacFn(d.mem.get(), &Impl::jac_cb), "CVodeSetJacFn");
  if (opts.roots > 0) {
    d.check(CVodeRootInit(d.mem.get(), static_cast<int>(opts.roots), &Impl::root_cb),
            "CVodeRootInit");
    std::vector<int> dir(opts.roots, -1);  // only falls through zero are events
    d.check(CVodeSetRootDirection(d.mem.get(), dir.data()), "CVodeSetRootDirection");
    d.check(CVodeSetNoInactiveRootWarn(d.mem.get()), "CVodeSetNoInactiveRootWarn");
    d.found.assign(opts.roots, 0);
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::reset(double t0, std::span<const double> y0) {
  auto& d = *impl_;
  if (y0.size() != d.n) throw std::invalid_argument("sim: state size mismatch");
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(d.y.get()));
  d.accumulate();
  d.check(CVodeReInit(d.mem.get(), t0, d.y.get()), "CVodeReInit");
  d.tstop = std::numeric_limits<double>::quiet_NaN();  // set it again after a restart
  d.t = t0;
  d.initialised = true;
}

StepOutcome CvodeIntegrator::step(double tstop) {
  auto& d = *impl_;
  if (tstop != d.tstop) {  // CVODE keeps it until it is reached or reset
    d.check(CVodeSetStopTime(d.mem.get(), tstop), "CVodeSetStopTime");
    d.tstop = tstop;
  }
  sunrealtype t = d.t;
  const int flag = CVode(d.mem.get(), tstop, d.y.get(), &t, CV_ONE_STEP);
  d.step_known = false;
  if (d.error) {
    std::exception_ptr e = d.error;
    d.error = nullptr;
    std::rethrow_exception(e);
  }
  d.t = t;
  if (flag == CV_ROOT_RETURN) {
    CVodeGetRootInfo(d.mem.get(), d.found.data());
    return StepOutcome::root;
  }
  if (flag == CV_TSTOP_RETURN) {
    d.tstop = std::numeric_limits<double>::quiet_NaN();  // CVODE has cleared it
    return StepOutcome::stop;
  }
  if (flag >= 0) return StepOutcome::step;
  d.status = status_of(flag);
  d.message = flag_name(flag) + " at t = " + std::to_string(t) +
              (d.message.empty() ? "" : " (" + d.message + ")");
  return StepOutcome::failure;
}

double CvodeIntegrator::time() const noexcept { return impl_->t; }

std::span<const double> CvodeIntegrator::state() const noexcept {
  return {N_VGetArrayPointer(impl_->y.get()), impl_->n};
}

void CvodeIntegrator::dense(double t, int k, std::span<double> out) {
  auto& d = *impl_;
  const double* p = N_VGetArrayPointer(d.dky.get());
  const auto get_dky = [&] {
    NordsieckProbe* const saved = t_probe;
    t_probe = &d.nordsieck;
    const int flag = CVodeGetDky(d.mem.get(), t, k, d.dky.get());
    t_probe = saved;
    d.check(flag, "CVodeGetDky");
  };
  if (k != 0 || !d.nordsieck_on) {
    get_dky();
    std::copy(p, p + d.n, out.begin());
    return;
  }
  if (!d.step_known) {
    d.check(CVodeGetCurrentTime(d.mem.get(), &d.tn), "CVodeGetCurrentTime");
    d.check(CVodeGetLastStep(d.mem.get(), &d.h), "CVodeGetLastStep");
    d.check(CVodeGetLastOrder(d.mem.get(), &d.q), "CVodeGetLastOrder");
    d.step_known = true;
  }
  // GetDky's own range check, with its slack, so that a bad t fails the same way.
  const double fuzz = 100.0 * 2.220446049250313e-16 * (std::abs(d.tn) + std::abs(d.h));
  const bool in_step = (t - (d.tn - d.h - fuzz)) * (t - (d.tn + fuzz)) <= 0.0;
  const bool check = d.dense_calls++ % 256 == 0;
  if (d.q + 1 > d.nordsieck.count || d.q + 1 > kMaxNordsieck || !in_step || check) {
    get_dky();  // names (more of) the Nordsieck vectors; also the reference for the check
    std::copy(p, p + d.n, d.reference.begin());
    if (d.q + 1 > d.nordsieck.count || !in_step) {
      std::copy(p, p + d.n, out.begin());
      return;
    }
  }
  // (zn[q], …, zn[0]) with (s^q, …, s, 1): s^j = ((s·s)·s)… as GetDky multiplies it out.
  std::array<double, kMaxNordsieck> c{};
  std::array<N_Vector, kMaxNordsieck> x{};
  const double s = (t - d.tn) / d.h;
  const auto nq = static_cast<std::size_t>(d.q);
  double power = 1.0;
  for (std::size_t j = 0; j <= nq; ++j) {
    c[nq - j] = power;
    x[nq - j] = d.nordsieck.zn[j];
    power *= s;
  }
  d.combine(d.q + 1, c.data(), x.data(), d.dky.get());
  if (check && !std::equal(p, p + d.n, d.reference.begin())) {
    ++d.dense_fallbacks;
    g_dense_fallbacks.fetch_add(1);
    d.nordsieck_on = false;
    std::copy(d.reference.begin(), d.reference.end(), out.begin());
    return;
  }
  std::copy(p, p + d.n, out.begin());
}

long CvodeIntegrator::dense_fallbacks() const noexcept { return impl_->dense_fallbacks; }

long CvodeIntegrator::total_dense_fallbacks() noexcept { return g_dense_fallbacks.load(); }

std::span<const int> CvodeIntegrator::roots_found() const noexcept { return impl_->found; }

SolverStats CvodeIntegrator::stats() const {
  SolverStats s = impl_->past;
  if (impl_->initialised) {
    const SolverStats c = impl_->current();
    s.steps += c.steps;
    s.rhs_evals += c.rhs_evals;
    s.jac_evals += c.jac_evals;
    s.error_test_fails += c.error_test_fails;
    s.nonlinear_iters += c.nonlinear_iters;
    s.root_evals += c.root_evals;
  }
  return s;
}

double CvodeIntegrator::last_step() const {
  sunrealtype h = 0.0;
  CVodeGetLastStep(impl_->mem.get(), &h);
  return h;
}

int CvodeIntegrator::last_order() const {
  int q = 0;
  CVodeGetLastOrder(impl_->mem.get(), &q);
  return q;
}

Status CvodeIntegrator::status() const noexcept { return impl_->status; }

const std::string& CvodeIntegrator::message() const noexcept { return impl_->message; }

}  // namespace sift::sim::detail
