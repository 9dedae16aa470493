// SPDX-License-Identifier: GPL-2.0-or-later
// Dense matrix operations and a dense LU solver compiled with Sift (why: dense_lu.hpp).
#include "dense_lu.hpp"

#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

#include "vector_ops.hpp"

namespace sift::sim::detail {

namespace {

inline SUNMatrixContent_Dense dense(SUNMatrix A) noexcept {
  return static_cast<SUNMatrixContent_Dense>(A->content);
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
SUNMatrix fast_mat_clone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(dense(A)->M, dense(A)->N, A->sunctx);
  if (B != nullptr) use_fast_matrix_ops(B);
  return B;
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
  rhs = Eigen::Map<const Eigen::Matrix<double, M, 1>>(serial_data(b), n);  // x may be b
  const Eigen::Map<const Eigen::Matrix<double, M, M>> inverse(lu.inverse.data(), n, n);
  Eigen::Map<Eigen::Matrix<double, M, 1>>(serial_data(x), n).noalias() = inverse.lazyProduct(rhs);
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

}  // namespace

void use_fast_matrix_ops(SUNMatrix A) {
  A->ops->zero = fast_mat_zero;
  A->ops->copy = fast_mat_copy;
  A->ops->scaleaddi = fast_mat_scale_add_i;
  A->ops->clone = fast_mat_clone;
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

}  // namespace sift::sim::detail
