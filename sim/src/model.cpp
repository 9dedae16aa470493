// SPDX-License-Identifier: GPL-2.0-or-later
#include "model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "check.hpp"
#include "check_text.hpp"

namespace sift::sim::detail {

namespace {

constexpr double kRadToRpm = 60.0 / (2.0 * std::numbers::pi);

/// Orthonormal basis of the null space of a symmetric positive semi-definite matrix.
Eigen::MatrixXd null_space(const Eigen::MatrixXd& L) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(L);
  const double top = std::max(es.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Index r = 0;
  while (r < L.rows() && es.eigenvalues()(r) < 1e-10 * top) ++r;
  return es.eigenvectors().leftCols(r);
}

/// F = −K0 x − C w as column axpys (K0 and C are symmetric: column j = row j), the length
/// fixed at compile time for small networks: this runs at every RHS and every output row.
template <int N>
void linear_forces(const double* __restrict k0, const double* __restrict c0,
                   const double* __restrict x, const double* __restrict w, double* __restrict f,
                   Eigen::Index size) {
  const Eigen::Index n = N > 0 ? N : size;
  for (Eigen::Index i = 0; i < n; ++i) f[i] = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double xj = x[j];
    const double wj = w[j];
    const double* __restrict kj = k0 + j * n;
    const double* __restrict cj = c0 + j * n;
    for (Eigen::Index i = 0; i < n; ++i) f[i] -= kj[i] * xj + cj[i] * wj;
  }
}

template <int... K>
LinearForcesFn pick_linear_forces(Eigen::Index n, std::integer_sequence<int, K...> /*sizes*/) {
  LinearForcesFn fn = &linear_forces<0>;
  static_cast<void>(((n == K + 1 ? (fn = &linear_forces<K + 1>, true) : false) || ...));
  return fn;
}

}  // namespace

Model::Model(const Network& net, const Drive& drive, const SolverOptions& opts)
    : net_(net), drive_(drive), opts_(opts) {
  const double rpm0 = drive.speed.omega(opts.t_start) * kRadToRpm;
  lin_ = assemble(net, {.variant = opts.variant, .rpm = rpm0});
  n_ = lin_.size();
  const auto n = static_cast<Eigen::Index>(n_);
  const NodeRef e = lin_.ref(drive.engine_node);
  ne_ = static_cast<Eigen::Index>(e.dof);
  fe_ = e.factor;
  if (drive.road_mode != RoadLoadMode::none) {
    const NodeRef w = lin_.ref(drive.wheel_node);
    nw_ = static_cast<Eigen::Index>(w.dof);
    fw_ = w.factor;
  }
  ginv_ = lin_.M.diagonal().cwiseInverse();
  C_ = lin_.C;
  K0_ = lin_.K;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t j = 0; j < net.absorbers.size(); ++j) {
    const auto& a = net.absorbers[j];
    const NodeRef base = lin_.ref(a.node);
    AbsorberLink link{static_cast<Eigen::Index>(lin_.absorber_dofs[j]),
                      static_cast<Eigen::Index>(base.dof), base.factor, &a};
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    v(link.dof) += 1.0;
    v(link.base) -= link.factor;
    K0_.noalias() -= a.stiffness_at(rpm0) * v * v.transpose();
    L.noalias() += v * v.transpose();
    abs_.push_back(link);
  }
  for (const auto& s : net.shafts) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    const NodeRef a = lin_.ref(s.from);
    const NodeRef b = lin_.ref(s.to);
    v(static_cast<Eigen::Index>(b.dof)) += s.ratio_to * b.factor;
    v(static_cast<Eigen::Index>(a.dof)) -= s.ratio_from * a.factor;
    if (s.stiffness > 0.0 || s.damping > 0.0) L.noalias() += v * v.transpose();
    shaft_terms_.push_back({b.dof, a.dof, v(static_cast<Eigen::Index>(b.dof)),
                            a.dof == b.dof ? 0.0 : v(static_cast<Eigen::Index>(a.dof))});
    shaft_v_.push_back(std::move(v));
  }
  for (const auto& c : net.clutches) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    const NodeRef from = lin_.ref(c.from);
    const NodeRef to = lin_.ref(c.to);
    b(static_cast<Eigen::Index>(from.dof)) += from.factor;
    b(static_cast<Eigen::Index>(to.dof)) -= to.factor;
    clutch_.push_back(std::move(b));
  }
  null_ = null_space(L);
  const auto nc = static_cast<Eigen::Index>(clutch_.size());
  stuck_.assign(clutch_.size(), 0);
  sign_.assign(clutch_.size(), 1.0);
  P_ = Eigen::MatrixXd::Identity(n, n);
  Q_ = Eigen::MatrixXd::Zero(n, n);
  R_ = Eigen::MatrixXd::Zero(nc, n);
  rho_ = Eigen::VectorXd::Zero(n);
  off_ = Eigen::VectorXd::Zero(n);
  F_ = Eigen::VectorXd::Zero(n);
  a_ = Eigen::VectorXd::Zero(n);
  tmp_ = Eigen::VectorXd::Zero(n);
  T_ = Eigen::VectorXd::Zero(nc);
  Jx_ = Eigen::MatrixXd::Zero(n, n);
  Jw_ = Eigen::MatrixXd::Zero(n, n);
  linear_forces_ = pick_linear_forces(n, std::make_integer_sequence<int, 16>{});
  integer_orders_ = std::all_of(
      drive.torque.harmonics.begin(), drive.torque.harmonics.end(),
      [](const Harmonic& h) { return h.order == std::floor(h.order) && h.order <= 16.0; });
  rebase_useful_ = drive.speed.mode == SpeedMode::state ||
                   drive.road_mode != RoadLoadMode::balance || !clutch_.empty();
}

double Model::reference_omega(double t) const noexcept {
  if (drive_.speed.mode == SpeedMode::state) return omega_base_;
  return drive_.speed.omega(t);
}

double Model::reference_angle(double t) const noexcept {
  if (drive_.speed.mode == SpeedMode::state) return phi_base_ + omega_base_ * (t - phi_base_t_);
  return drive_.speed.angle(t);
}

double Model::reference_alpha(double t) const noexcept {
  if (drive_.speed.mode == SpeedMode::state) return 0.0;
  return drive_.speed.alpha(t);
}

double Model::engine_rpm(double t, const double* w) const noexcept {
  if (drive_.speed.mode == SpeedMode::state) return fe_ * w[ne_] * kRadToRpm;
  return drive_.speed.omega(t) * kRadToRpm;
}

double Model::rpm(double t, std::span<const double> y) const {
  return engine_rpm(t, y.data() + n_);
}

void Model::update_modes() {
  const auto n = static_cast<Eigen::Index>(n_);
  const auto nc = static_cast<Eigen::Index>(clutch_.size());
  any_stuck_ = std::any_of(stuck_.begin(), stuck_.end(), [](char s) { return s != 0; });
  P_.setIdentity();
  Q_.setZero();
  R_.setZero();
  if (!any_stuck_) return;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, nc);
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(nc, nc);
  for (Eigen::Index c = 0; c < nc; ++c) {
    if (stuck_[static_cast<std::size_t>(c)] != 0) B.col(c) = clutch_[static_cast<std::size_t>(c)];
  }
  const Eigen::MatrixXd GB = ginv_.asDiagonal() * B;
  for (Eigen::Index c = 0; c < nc; ++c) {
    if (stuck_[static_cast<std::size_t>(c)] == 0) continue;
    for (Eigen::Index d = 0; d < nc; ++d) {
      if (stuck_[static_cast<std::size_t>(d)] != 0) S(c, d) = B.col(c).dot(GB.col(d));
    }
  }
  R_ = S.fullPivLu().solve(B.transpose());
  P_ -= GB * R_;
  Q_ = opts_.stick_stabilisation * GB * R_;
}

void Model::forces(double t, const double* x, const double* w) {
  double* F = F_.data();
  linear_forces_(K0_.data(), C_.data(), x, w, F, static_cast<Eigen::Index>(n_));
  const double rpm_now = engine_rpm(t, w);
  for (const auto& a : abs_) {
    const double k = a.absorber->stiffness_at(rpm_now);
    const double s = k * (x[a.dof] - a.factor * x[a.base]);
    F[a.dof] -= s;
    F[a.base] += a.factor * s;
  }
  // Engine torque, Eq. 13.
  const auto& tq = drive_.torque;
  double te = tq.mean;
  if (!tq.harmonics.empty()) {
    const bool state = drive_.speed.mode == SpeedMode::state;
    double arg = 0.0;
    if (tq.phase == ExcitationPhase::physical) {
      arg = state ? fe_ * (x[ne_] + rho_(ne_) * reference_angle(t) + off_(ne_))
                  : drive_.speed.angle(t);
    } else {
      arg = (state ? fe_ * w[ne_] : drive_.speed.omega(t)) * t;
    }
    te += harmonic_sum(arg);
  }
  F[ne_] += fe_ * te;
  // Road load, Eq. 14 or balancing.
  if (nw_ >= 0) {
    double tv = 0.0;
    if (drive_.road_mode == RoadLoadMode::eq14) {
      tv = drive_.road.torque(fw_ * w[nw_]);
    } else {
      const double rw = fw_ * rho_(nw_);
      if (rw != 0.0) tv = (tq.mean * fe_ * rho_(ne_) - rho_mass_ * reference_alpha(t)) / rw;
    }
    F[nw_] -= fw_ * tv;
  }
  for (std::size_t c = 0; c < clutch_.size(); ++c) {
    if (stuck_[c] == 0) F_.noalias() -= (sign_[c] * net_.clutches[c].capacity(t)) * clutch_[c];
  }
}

double Model::harmonic_sum(double arg) const noexcept {
  const auto& tq = drive_.torque;
  double sum = 0.0;
  if (integer_orders_) {
    // sin(n·arg) for whole orders from one sin/cos pair: e^{i n arg} = (e^{i arg})^n.
    const double s1 = std::sin(arg);
    const double c1 = std::cos(arg);
    double sn = 0.0;
    double cn = 1.0;
    int at = 0;
    for (const auto& h : tq.harmonics) {
      const int order = static_cast<int>(h.order);
      if (order < at) {
        sn = 0.0;
        cn = 1.0;
        at = 0;
      }
      for (; at < order; ++at) {
        const double s = sn * c1 + cn * s1;
        cn = cn * c1 - sn * s1;
        sn = s;
      }
      sum += h.amplitude * tq.mean * sn;
    }
    return sum;
  }
  for (const auto& h : tq.harmonics) sum += h.amplitude * tq.mean * std::sin(h.order * arg);
  return sum;
}

void Model::free_accel(double t, const double* x, const double* w) {
  forces(t, x, w);
  a_ = ginv_.cwiseProduct(F_);
}

void Model::rhs(double t, std::span<const double> y, std::span<double> ydot) {
  const auto n = static_cast<Eigen::Index>(n_);
  const double* x = y.data();
  const double* w = y.data() + n_;
  free_accel(t, x, w);
  const double wref = reference_omega(t);
  Eigen::Map<Eigen::VectorXd> xd(ydot.data(), n);
  Eigen::Map<Eigen::VectorXd> wd(ydot.data() + n_, n);
  const Eigen::Map<const Eigen::VectorXd> W(w, n);
  xd = W - wref * rho_;
  if (any_stuck_) {
    wd.noalias() = P_ * a_;
    wd.noalias() -= Q_ * W;
  } else {
    wd = a_;
  }
}

void Model::jacobian(double t, std::span<const double> y, std::span<double> jac) {
  const auto n = static_cast<Eigen::Index>(n_);
  const double* x = y.data();
  const double* w = y.data() + n_;
  Eigen::Map<Eigen::MatrixXd> J(jac.data(), 2 * n, 2 * n);
  J.setZero();
  J.topRightCorner(n, n).setIdentity();
  Jx_ = -K0_;
  Jw_ = -C_;
  const bool state = drive_.speed.mode == SpeedMode::state;
  const double rpm_now = engine_rpm(t, w);
  for (const auto& a : abs_) {
    const auto [f, dfdrpm] = a.absorber->tuning.frequency_at(rpm_now);
    const double two_pi = 2.0 * std::numbers::pi;
    const double k = two_pi * two_pi * f * f * a.absorber->inertia;
    Jx_(a.dof, a.dof) -= k;
    Jx_(a.dof, a.base) += k * a.factor;
    Jx_(a.base, a.dof) += k * a.factor;
    Jx_(a.base, a.base) -= k * a.factor * a.factor;
    if (state && dfdrpm != 0.0) {
      // k depends on the engine speed state: d(−k·s)/dω_e.
      const double dk = 2.0 * two_pi * two_pi * f * a.absorber->inertia * dfdrpm * kRadToRpm * fe_;
      const double s = x[a.dof] - a.factor * x[a.base];
      Jw_(a.dof, ne_) -= dk * s;
      Jw_(a.base, ne_) += dk * a.factor * s;
    }
  }
  const auto& tq = drive_.torque;
  if (state && !tq.harmonics.empty()) {
    if (tq.phase == ExcitationPhase::physical) {
      const double arg = fe_ * (x[ne_] + rho_(ne_) * reference_angle(t) + off_(ne_));
      double d = 0.0;
      for (const auto& h : tq.harmonics)
        d += h.amplitude * tq.mean * h.order * std::cos(h.order * arg);
      Jx_(ne_, ne_) += fe_ * fe_ * d;
    } else {
      const double arg = fe_ * w[ne_] * t;
      double d = 0.0;
      for (const auto& h : tq.harmonics) {
        d += h.amplitude * tq.mean * h.order * t * std::cos(h.order * arg);
      }
      Jw_(ne_, ne_) += fe_ * fe_ * d;
    }
  }
  if (nw_ >= 0 && drive_.road_mode == RoadLoadMode::eq14) {
    Jw_(nw_, nw_) -= fw_ * fw_ * drive_.road.dtorque_dspeed(fw_ * w[nw_]);
  }
  Jx_ = ginv_.asDiagonal() * Jx_;
  Jw_ = ginv_.asDiagonal() * Jw_;
  if (any_stuck_) {
    J.bottomLeftCorner(n, n).noalias() = P_ * Jx_;
    J.bottomRightCorner(n, n).noalias() = P_ * Jw_;
    J.bottomRightCorner(n, n) -= Q_;
  } else {
    J.bottomLeftCorner(n, n) = Jx_;
    J.bottomRightCorner(n, n) = Jw_;
  }
}

void Model::evaluate(double t, std::span<const double> y, Eigen::Ref<Eigen::VectorXd> accel,
                     Eigen::Ref<Eigen::VectorXd> clutch_torque) {
  const auto n = static_cast<Eigen::Index>(n_);
  const double* w = y.data() + n_;
  free_accel(t, y.data(), w);
  const Eigen::Map<const Eigen::VectorXd> W(w, n);
  if (any_stuck_) {
    tmp_ = a_ + opts_.stick_stabilisation * W;
    T_.noalias() = R_ * tmp_;
    accel.noalias() = P_ * a_;
    accel.noalias() -= Q_ * W;
  } else {
    T_.setZero();
    accel = a_;
  }
  for (std::size_t c = 0; c < clutch_.size(); ++c) {
    const auto ci = static_cast<Eigen::Index>(c);
    clutch_torque(ci) = stuck_[c] != 0 ? T_(ci) : sign_[c] * net_.clutches[c].capacity(t);
  }
}

double Model::slip(std::size_t c, std::span<const double> y) const {
  const Eigen::Map<const Eigen::VectorXd> W(y.data() + n_, static_cast<Eigen::Index>(n_));
  return clutch_[c].dot(W);
}

void Model::roots(double t, std::span<const double> y, std::span<double> g) {
  if (clutch_.empty()) return;
  const auto nc = static_cast<Eigen::Index>(clutch_.size());
  if (any_stuck_) {
    const auto n = static_cast<Eigen::Index>(n_);
    free_accel(t, y.data(), y.data() + n_);
    const Eigen::Map<const Eigen::VectorXd> W(y.data() + n_, n);
    tmp_ = a_ + opts_.stick_stabilisation * W;
    T_.noalias() = R_ * tmp_;
  }
  for (Eigen::Index c = 0; c < nc; ++c) {
    const auto cu = static_cast<std::size_t>(c);
    g[cu] =
        stuck_[cu] != 0 ? net_.clutches[cu].capacity(t) - std::abs(T_(c)) : sign_[cu] * slip(cu, y);
  }
}

std::vector<ClutchEvent> Model::settle(double t, std::span<double> y, std::span<const int> hit) {
  std::vector<ClutchEvent> changes;
  const auto n = static_cast<Eigen::Index>(n_);
  const auto nc = static_cast<Eigen::Index>(clutch_.size());
  if (nc == 0) return changes;
  Eigen::VectorXd accel(n);
  Eigen::VectorXd torque(nc);
  const double slip_tol = 1e-9 * std::max(1.0, std::abs(reference_omega(t)));
  // Slipping clutches at (or flagged crossing) zero slip try to stick.
  for (std::size_t c = 0; c < clutch_.size(); ++c) {
    const bool crossed = !hit.empty() && hit[c] != 0;
    if (stuck_[c] == 0 && (crossed || std::abs(slip(c, y)) <= slip_tol) &&
        net_.clutches[c].capacity(t) > 0.0) {
      stuck_[c] = 1;
      changes.push_back({t, net_.clutches[c].name, true});
    } else if (stuck_[c] == 0 && crossed) {
      sign_[c] = -sign_[c];  // no capacity to hold: the slip reverses
    }
  }
  // Stuck clutches beyond their capacity slip, one at a time (largest excess first).
  for (Eigen::Index pass = 0; pass <= nc; ++pass) {
    update_modes();
    evaluate(t, y, accel, torque);
    Eigen::Index worst = -1;
    double excess = 0.0;
    for (Eigen::Index c = 0; c < nc; ++c) {
      const auto cu = static_cast<std::size_t>(c);
      if (stuck_[cu] == 0) continue;
      const double e = std::abs(torque(c)) - net_.clutches[cu].capacity(t);
      const bool flagged = !hit.empty() && hit[cu] != 0;
      if (e > excess || (flagged && e >= 0.0 && worst < 0)) {
        excess = e;
        worst = c;
      }
    }
    if (worst < 0) break;
    const auto wu = static_cast<std::size_t>(worst);
    stuck_[wu] = 0;
    sign_[wu] = torque(worst) >= 0.0 ? 1.0 : -1.0;
    // Drop a "stuck" entry just made in this call, else record the release.
    auto it = std::find_if(changes.begin(), changes.end(), [&](const ClutchEvent& ev) {
      return ev.clutch == net_.clutches[wu].name && ev.locked;
    });
    if (it != changes.end()) {
      changes.erase(it);
    } else {
      changes.push_back({t, net_.clutches[wu].name, false});
    }
  }
  // A clutch that just stuck: remove its residual slip with a momentum-conserving impulse.
  if (any_stuck_) {
    Eigen::Map<Eigen::VectorXd> W(y.data() + n_, n);
    const Eigen::VectorXd correction = (Eigen::MatrixXd::Identity(n, n) - P_) * W;
    W -= correction;
  }
  return changes;
}

Eigen::VectorXd Model::fit_rigid(const Eigen::VectorXd& speeds) const {
  // Least squares in the mass metric: ρ = N (NᵀMN)⁻¹ NᵀM s.
  if (null_.cols() == 0) return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n_));
  const Eigen::MatrixXd MN = lin_.M * null_;
  const Eigen::MatrixXd NMN = null_.transpose() * MN;
  return null_ * NMN.ldlt().solve(MN.transpose() * speeds);
}

void Model::absolute_angles(double t, std::span<const double> y,
                            Eigen::Ref<Eigen::VectorXd> theta) const {
  const Eigen::Map<const Eigen::VectorXd> X(y.data(), static_cast<Eigen::Index>(n_));
  theta = X + rho_ * reference_angle(t) + off_;
}

void Model::rebase(double t, std::span<double> y) {
  const auto n = static_cast<Eigen::Index>(n_);
  Eigen::VectorXd theta(n);
  absolute_angles(t, y, theta);
  const Eigen::Map<const Eigen::VectorXd> W(y.data() + n_, n);
  if (drive_.speed.mode == SpeedMode::state) {
    phi_base_t_ = t;
    phi_base_ = fe_ * theta(ne_);
    omega_base_ = fe_ * W(ne_);
  }
  const double wref = reference_omega(t);
  if (wref != 0.0) rho_ = fit_rigid(W / wref);
  rho_mass_ = rho_.dot(lin_.M * rho_);
  const Eigen::VectorXd rest = theta - rho_ * reference_angle(t);
  off_ = fit_rigid(rest);
  Eigen::Map<Eigen::VectorXd>(y.data(), n) = rest - off_;
}

void Model::twists(std::span<const double> y, Eigen::Ref<Eigen::VectorXd> out) const {
  // ρ and o add no twist. Each twist vector has (at most) two entries.
  for (std::size_t s = 0; s < shaft_terms_.size(); ++s) {
    const ShaftTerms& a = shaft_terms_[s];
    out(static_cast<Eigen::Index>(s)) = a.c_to * y[a.to] + a.c_from * y[a.from];
  }
}

void Model::initial_state(double t, const State& initial, std::span<double> y) {
  const auto n = static_cast<Eigen::Index>(n_);
  const auto nc = static_cast<Eigen::Index>(clutch_.size());
  for (std::size_t c = 0; c < clutch_.size(); ++c)
    stuck_[c] = net_.clutches[c].initially_locked ? 1 : 0;
  const double w0 = drive_.speed.omega(t);
  if (drive_.speed.mode == SpeedMode::state) {
    phi_base_t_ = t;
    phi_base_ = 0.0;
    omega_base_ = w0;
  }
  Eigen::Map<Eigen::VectorXd> X(y.data(), n);
  Eigen::Map<Eigen::VectorXd> W(y.data() + n_, n);
  if (initial.theta.size() > 0 || initial.omega.size() > 0) {
    require_text(
        initial.theta.size() == n && initial.omega.size() == n,
        "sim::simulate: initial state needs theta and omega of " + format_value(n_) + " DOFs");
    if (drive_.speed.mode == SpeedMode::state) {
      phi_base_ = fe_ * initial.theta(ne_);
      omega_base_ = fe_ * initial.omega(ne_);
    }
    rho_.setZero();
    off_ = initial.theta;
    X.setZero();
    W = initial.omega;
    for (std::size_t c = 0; c < clutch_.size(); ++c) {
      if (std::abs(slip(c, y)) > 1e-6 * std::max(1.0, std::abs(w0))) stuck_[c] = 0;
      sign_[c] = slip(c, y) >= 0.0 ? 1.0 : -1.0;
    }
    update_modes();
    rebase(t, y);
    settle(t, y, {});
    return;
  }
  // Rigid motion with the locked clutches rigid: null space of L + Σ b bᵀ, normalised so
  // that the engine turns at the initial engine speed.
  Eigen::MatrixXd L = null_ * null_.transpose();
  L = Eigen::MatrixXd::Identity(n, n) - L;  // projector onto the elastic subspace
  for (std::size_t c = 0; c < clutch_.size(); ++c) {
    if (stuck_[c] != 0) L.noalias() += clutch_[c] * clutch_[c].transpose();
  }
  const Eigen::MatrixXd rigid = null_space(L);
  require_text(rigid.cols() >= 1, "sim::simulate: the network has no rigid motion");
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
  e(ne_) = fe_;
  const Eigen::MatrixXd MR = lin_.M * rigid;
  const Eigen::VectorXd coef = (rigid.transpose() * MR).ldlt().solve(rigid.transpose() * e);
  Eigen::VectorXd rho = rigid * coef;
  const double re = fe_ * rho(ne_);
  require_text(re != 0.0, "sim::simulate: the engine node does not turn with the drivetrain");
  rho /= re;
  rho_ = rho;
  rho_mass_ = rho_.dot(lin_.M * rho_);
  off_.setZero();
  W = rho_ * w0;
  for (std::size_t c = 0; c < clutch_.size(); ++c) {
    const double s = slip(c, y);
    sign_[c] = s >= 0.0 ? 1.0 : -1.0;
    if (std::abs(s) > 1e-9 * std::max(1.0, std::abs(w0))) stuck_[c] = 0;
  }
  update_modes();
  // Quasi-static deflection: K_aug x = F − M(rigid accelerations), stuck clutches as stiff
  // links (their own twist is irrelevant: a clutch constrains speed only).
  X.setZero();
  forces(t, y.data(), y.data() + n_);
  Eigen::VectorXd f = F_ + C_ * W;  // the external part only (C W = 0 for rigid motion anyway)
  const double kscale = std::max(K0_.diagonal().maxCoeff(), 1.0) * 1e3;
  Eigen::MatrixXd Kaug = K0_;
  const double rpm0 = engine_rpm(t, y.data() + n_);
  for (const auto& a : abs_) {
    const double k = a.absorber->stiffness_at(rpm0);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    v(a.dof) += 1.0;
    v(a.base) -= a.factor;
    Kaug.noalias() += k * v * v.transpose();
  }
  for (std::size_t c = 0; c < clutch_.size(); ++c) {
    if (stuck_[c] != 0) Kaug.noalias() += kscale * clutch_[c] * clutch_[c].transpose();
  }
  const Eigen::MatrixXd Na = null_space(Kaug);
  if (Na.cols() > 0) {
    const Eigen::MatrixXd MN = lin_.M * Na;
    f -= MN * (Na.transpose() * MN).ldlt().solve(Na.transpose() * f);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Kaug);
  const double top = es.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::VectorXd inv = es.eigenvalues();
  for (Eigen::Index i = 0; i < n; ++i) inv(i) = inv(i) > 1e-10 * top ? 1.0 / inv(i) : 0.0;
  X = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose() * f;
  X -= fit_rigid(X);
  (void)nc;
  settle(t, y, {});
}

}  // namespace sift::sim::detail
