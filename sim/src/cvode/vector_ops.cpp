// SPDX-License-Identifier: GPL-2.0-or-later
// The serial N_Vector's operations compiled with Sift (why: vector_ops.hpp). Each is the
// operation SUNDIALS' serial vector defines, element by element in the same order.
#include "vector_ops.hpp"

#include <Eigen/Core>
#include <cmath>
#include <utility>

namespace sift::sim::detail {

namespace {

/// Loop length: N when fixed at compile time (N > 0), else the vector's own.
template <int N>
inline sunindextype size(N_Vector v) noexcept {
  if constexpr (N > 0) {
    return N;
  } else {
    return serial_length(v);
  }
}

template <int N>
using Vec = Eigen::Map<Eigen::Matrix<double, (N > 0 ? N : Eigen::Dynamic), 1>>;
template <int N>
using CVec = Eigen::Map<const Eigen::Matrix<double, (N > 0 ? N : Eigen::Dynamic), 1>>;

// Eigen maps with the length fixed at compile time give explicit SIMD code (the compiler's
// auto-vectoriser gives up on these short loops for fear of aliasing). All the operations are
// element-wise, so an output that is also an input (CVODE does that) is fine.
template <int N>
Vec<N> vec(N_Vector v) noexcept {
  return Vec<N>(serial_data(v), size<N>(v));
}
template <int N>
CVec<N> cvec(N_Vector v) noexcept {
  return CVec<N>(serial_data(v), size<N>(v));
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
  const double* xp = serial_data(x);
  const double* wp = serial_data(w);
  const double* ip = serial_data(id);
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
  const double* xp = serial_data(x);
  double* zp = serial_data(z);
  const sunindextype n = size<N>(x);
  for (sunindextype i = 0; i < n; ++i) zp[i] = std::abs(xp[i]) >= c ? 1.0 : 0.0;
}
template <int N>
sunbooleantype fast_inv_test(N_Vector x, N_Vector z) {
  const double* xp = serial_data(x);
  double* zp = serial_data(z);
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

}  // namespace

// The length fixed at compile time for the even sizes 2..kFixedMax.
void use_fast_vector_ops(N_Vector v) {
  if (!install_fixed(serial_length(v), v->ops, std::make_integer_sequence<int, kFixedMax / 2>{}))
    install_vector_ops<0>(v->ops);
}

int general_linear_combination(int nv, sunrealtype* c, N_Vector* X, N_Vector z) {
  return fast_linear_combination<0>(nv, c, X, z);
}

}  // namespace sift::sim::detail
