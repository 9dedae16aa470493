// SPDX-License-Identifier: GPL-2.0-or-later
// State-space eigenanalysis. With v = [θ; θ̇] the free system M θ̈ + C θ̇ + K θ = 0 reads
// v̇ = S v, S = [0 I; −M⁻¹K −M⁻¹C]: the same eigenvalues as the paper's (Aλ + B)ψ = 0 with
// A = [C J; J 0], B = [K 0; 0 −J] (Eq. 6-7), solved as an ordinary eigenproblem.
#include "sift/sim/modes.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "check.hpp"
#include "check_text.hpp"

namespace sift::sim {

using detail::require;
using detail::require_text;

namespace {

Eigen::VectorXcd normalised(const Eigen::VectorXcd& v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  if (std::abs(v(k)) == 0.0) return v;
  return v / v(k);
}

/// Newton refinement of an eigenpair of the quadratic problem (λ²M + λC + K)φ = 0 with the
/// normalisation cᴴφ = 1: the state-space eigensolver leaves an absolute error of about
/// eps·‖S‖ on every λ, large for the low modes; two or three steps bring it to eps·|λ|.
void refine(const LinearModel& m, std::complex<double>& lambda, Eigen::VectorXcd& phi) {
  const auto n = static_cast<Eigen::Index>(m.size());
  const Eigen::MatrixXcd M = m.M.cast<std::complex<double>>();
  const Eigen::MatrixXcd C = m.C.cast<std::complex<double>>();
  const Eigen::MatrixXcd K = m.K.cast<std::complex<double>>();
  const Eigen::VectorXcd c = phi / phi.squaredNorm();
  Eigen::MatrixXcd J(n + 1, n + 1);
  Eigen::VectorXcd r(n + 1);
  for (int it = 0; it < 4; ++it) {
    const Eigen::MatrixXcd Q = lambda * lambda * M + lambda * C + K;
    J.topLeftCorner(n, n) = Q;
    J.topRightCorner(n, 1) = (2.0 * lambda * M + C) * phi;
    J.bottomLeftCorner(1, n) = c.adjoint();
    J(n, n) = 0.0;
    r.head(n) = -(Q * phi);
    r(n) = 1.0 - c.dot(phi);
    const Eigen::VectorXcd d = J.fullPivLu().solve(r);
    if (!d.allFinite()) return;
    phi += d.head(n);
    lambda += d(n);
    if (std::abs(d(n)) <= 1e-15 * std::abs(lambda)) break;
  }
}

}  // namespace

std::vector<Mode> modes(const LinearModel& model, const ModalOptions& opts) {
  const auto n = static_cast<Eigen::Index>(model.size());
  require_text(n > 0, "sim::modes: empty model");
  require(opts.zero_tolerance > 0.0 && opts.zero_tolerance < 1.0, "sim::modes", "zero_tolerance",
          opts.zero_tolerance, "not in (0, 1)");
  // Mass-normalised coordinates (M = L Lᵀ, θ = L⁻ᵀ z) balance the state matrix: the inertias
  // span four decades, and without this the eigenvalues lose several digits.
  const Eigen::LLT<Eigen::MatrixXd> chol(model.M);
  require_text(chol.info() == Eigen::Success, "sim::modes: M is not positive definite");
  const auto L = chol.matrixL();
  const auto scaled = [&](const Eigen::MatrixXd& A) -> Eigen::MatrixXd {
    const Eigen::MatrixXd left = L.solve(A);
    return L.solve(left.transpose()).transpose();
  };
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  S.topRightCorner(n, n).setIdentity();
  S.bottomLeftCorner(n, n) = -scaled(model.K);
  S.bottomRightCorner(n, n) = -scaled(model.C);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(S, true);
  require_text(es.info() == Eigen::Success, "sim::modes: eigensolver did not converge");
  const Eigen::VectorXcd lambda = es.eigenvalues();
  const Eigen::MatrixXcd z = es.eigenvectors().topRows(n);
  const Eigen::MatrixXd U = chol.matrixU();
  const Eigen::MatrixXcd vectors =
      U.cast<std::complex<double>>().triangularView<Eigen::Upper>().solve(z);
  const double scale = std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  const double tol = opts.zero_tolerance * scale;

  std::vector<Mode> out;
  std::vector<Eigen::Index> real_ones;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const auto l = lambda(i);
    if (l.imag() > tol) {
      Mode m;
      std::complex<double> lr = l;
      Eigen::VectorXcd phi = vectors.col(i);
      refine(model, lr, phi);
      m.eigenvalue = lr;
      const auto l_ = lr;
      m.frequency = l_.imag() / (2.0 * std::numbers::pi);
      m.damping_paper = -l_.real() / l_.imag();
      m.damping = -l_.real() / std::abs(l_);
      m.shape = normalised(phi);
      out.push_back(std::move(m));
    } else if (std::abs(l.imag()) <= tol) {
      real_ones.push_back(i);
    }
  }
  std::sort(real_ones.begin(), real_ones.end(), [&](Eigen::Index a, Eigen::Index b) {
    return std::abs(lambda(a)) < std::abs(lambda(b));
  });
  for (std::size_t k = 0; k + 1 < real_ones.size(); k += 2) {
    const double la = lambda(real_ones[k]).real();
    const double lb = lambda(real_ones[k + 1]).real();
    Mode m;
    m.eigenvalue = {la, 0.0};
    m.rigid = std::abs(la) < tol && std::abs(lb) < tol;
    if (!m.rigid) {
      m.damping_paper = std::numeric_limits<double>::infinity();
      m.damping = -(la + lb) / (2.0 * std::sqrt(std::abs(la * lb)));
    }
    m.shape = normalised(vectors.col(real_ones[k]));
    out.push_back(std::move(m));
  }
  std::stable_sort(out.begin(), out.end(), [](const Mode& a, const Mode& b) {
    if (a.frequency != b.frequency) return a.frequency < b.frequency;
    return std::abs(a.eigenvalue) < std::abs(b.eigenvalue);
  });
  return out;
}

Eigen::MatrixXcd inertia_sensitivities(const Network& net, const LinearModel& model,
                                       std::span<const Mode> m, InertiaVariant variant) {
  const auto rows = static_cast<Eigen::Index>(m.size());
  const auto cols = static_cast<Eigen::Index>(net.nodes.size());
  require_text(model.nodes.size() == net.nodes.size(),
               "sim::inertia_sensitivities: model was not assembled from this network");
  Eigen::MatrixXcd out = Eigen::MatrixXcd::Zero(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Mode& mode = m[static_cast<std::size_t>(r)];
    if (mode.rigid) continue;
    const std::complex<double> l = mode.eigenvalue;
    const Eigen::VectorXcd& x = mode.shape;
    // Left eigenvector of the symmetric quadratic problem = x (transposed, not conjugated).
    const std::complex<double> denom =
        x.transpose() *
        ((2.0 * l) * model.M.cast<std::complex<double>>() + model.C.cast<std::complex<double>>()) *
        x;
    for (Eigen::Index j = 0; j < cols; ++j) {
      const Eigen::MatrixXd dM = mass_derivative(net, model, static_cast<std::size_t>(j), variant);
      const std::complex<double> num = x.transpose() * dM.cast<std::complex<double>>() * x;
      out(r, j) = -l * l * num / denom;
    }
  }
  return out;
}

std::vector<std::complex<double>> frf(const LinearModel& model, const std::string& input,
                                      const Coordinate& output, std::span<const double> frequencies,
                                      Response quantity) {
  const auto n = static_cast<Eigen::Index>(model.size());
  const NodeRef in = model.ref(input);
  Eigen::VectorXcd b = Eigen::VectorXcd::Zero(n);
  b(static_cast<Eigen::Index>(in.dof)) = in.factor;
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(n);
  const NodeRef oa = model.ref(output.a);
  c(static_cast<Eigen::Index>(oa.dof)) += oa.factor;
  if (!output.b.empty()) {
    const NodeRef ob = model.ref(output.b);
    c(static_cast<Eigen::Index>(ob.dof)) -= ob.factor;
  }
  std::vector<std::complex<double>> h;
  h.reserve(frequencies.size());
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu(n);
  for (const double f : frequencies) {
    require(f > 0.0 && std::isfinite(f), "sim::frf", "frequency", f, "Hz not in (0, inf)");
    const double w = 2.0 * std::numbers::pi * f;
    const std::complex<double> iw(0.0, w);
    const Eigen::MatrixXcd Z = model.K.cast<std::complex<double>>() -
                               (w * w) * model.M.cast<std::complex<double>>() +
                               iw * model.C.cast<std::complex<double>>();
    lu.compute(Z);
    std::complex<double> v = c.dot(lu.solve(b));  // c is real: dot's conjugation is harmless
    if (quantity == Response::velocity) v *= iw;
    if (quantity == Response::acceleration) v *= iw * iw;
    h.push_back(v);
  }
  return h;
}

TransientFrequencies transient_frequencies(const Network& net, std::span<const double> time,
                                           std::span<const double> rpm, InertiaVariant variant) {
  require(time.size() == rpm.size(), "sim::transient_frequencies", "rpm.size()", rpm.size(),
          "must be time.size() = " + detail::format_value(time.size()));
  TransientFrequencies out;
  out.time.assign(time.begin(), time.end());
  out.rpm.assign(rpm.begin(), rpm.end());
  std::vector<std::vector<double>> rows;
  std::size_t width = 0;
  for (const double r : rpm) {
    const LinearModel m = assemble(net, {.variant = variant, .rpm = r});
    std::vector<double> f;
    for (const auto& mode : modes(m)) {
      if (mode.frequency > 0.0) f.push_back(mode.frequency);
    }
    width = std::max(width, f.size());
    rows.push_back(std::move(f));
  }
  out.frequency = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(rows.size()),
                                            static_cast<Eigen::Index>(width),
                                            std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < rows[i].size(); ++j) {
      out.frequency(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  return out;
}

}  // namespace sift::sim
