// SPDX-License-Identifier: GPL-2.0-or-later
// Envelope interpolants as piecewise cubics on caller-owned storage (no allocation per call).
// Segment j covers [t_j, t_{j+1}) and is y = v_j + s (b_j + s (c_j + s d_j)), s = x - t_j; the
// first and last segments extend beyond the end knots.
#pragma once

#include <cstddef>
#include <vector>

#include "big_buffer.hpp"
#include "sift/hht/options.hpp"

namespace sift::hht::detail {

class PiecewiseCubic {
 public:
  /// Room for up to `capacity` knots.
  explicit PiecewiseCubic(std::size_t capacity = 0) { reserve(capacity); }
  void reserve(std::size_t capacity);

  /// Builds the interpolant through (t[i], v[i]), i < m, m >= 1, t strictly increasing. The
  /// knot arrays are referenced, not copied: they must outlive the evaluations.
  void build(Spline kind, const double* t, const double* v, std::size_t m);
  /// The polynomial through m <= 3 knots in Newton's divided-difference form, evaluated as GSL's
  /// gsl_poly_dd_init / gsl_poly_dd_eval do (libeemd's envelope for fewer than four knots).
  /// Not a piecewise cubic: evaluate it with operator() (newton() tells).
  void build_newton(const double* t, const double* v, std::size_t m);
  [[nodiscard]] bool newton() const noexcept { return newton_; }
  /// The not-a-knot spline through m >= 4 knots with libeemd 1.4.1's arithmetic (Engeln-Muellges
  /// & Uhlig's system for the c_i, GSL's tridiagonal elimination, its b_i and d_i), evaluated
  /// as libeemd does: a sample on an interior knot belongs to the segment on its left.
  void build_libeemd(const double* t, const double* v, std::size_t m);
  /// p.build_libeemd(pt, pv, pm) and q.build_libeemd(qt, qv, qm) with the two solves
  /// interleaved (bitwise the same).
  static void build_libeemd_pair(PiecewiseCubic& p, const double* pt, const double* pv,
                                 std::size_t pm, PiecewiseCubic& q, const double* qt,
                                 const double* qv, std::size_t qm);
  /// Whether segment j covers (t_j, t_{j+1}] rather than [t_j, t_{j+1}).
  [[nodiscard]] bool right_closed() const noexcept { return right_closed_; }

  /// p.build(kind, pt, pv, pm) and q.build(kind, qt, qv, qm), with the two cubic solves
  /// interleaved (bitwise the same result as two build() calls, faster).
  static void build_pair(Spline kind, PiecewiseCubic& p, const double* pt, const double* pv,
                         std::size_t pm, PiecewiseCubic& q, const double* qt, const double* qv,
                         std::size_t qm);

  [[nodiscard]] std::size_t knots() const noexcept { return m_; }
  /// Number of segments, max(m - 1, 1).
  [[nodiscard]] std::size_t segments() const noexcept { return m_ > 1 ? m_ - 1 : 1; }
  [[nodiscard]] const double* t() const noexcept { return t_; }
  [[nodiscard]] const double* a() const noexcept { return v_; }
  [[nodiscard]] const double* b() const noexcept { return b_.data(); }
  [[nodiscard]] const double* c() const noexcept { return c_.data(); }
  [[nodiscard]] const double* d() const noexcept { return d_.data(); }

  /// Value at x (binary search; for tests and one-off use, not for the sifting loop).
  [[nodiscard]] double operator()(double x) const noexcept;

 private:
  void use_libeemd(const double* t, const double* v, std::size_t m);
  void build_cubic(bool not_a_knot);
  void build_parabola();
  void build_hermite_from_slopes();  // slopes in b_
  void pchip_slopes();
  void akima_slopes();

  const double* t_ = nullptr;
  const double* v_ = nullptr;
  std::size_t m_ = 0;
  bool newton_ = false;
  bool right_closed_ = false;
  BigVector<double> b_, c_, d_;
};

}  // namespace sift::hht::detail
