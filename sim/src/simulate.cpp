// SPDX-License-Identifier: GPL-2.0-or-later
// The time-simulation driver: integrator steps (one at a time; CVODE or ARKODE's ERKStep), dense
// output onto the fixed output grid, clutch events (settle the stick/slip modes, restart) and
// periodic re-basing of the angle reference.
#include "sift/sim/simulate.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "check.hpp"
#include "check_text.hpp"
#include "cvode/erk_integrator.hpp"
#include "cvode/integrator.hpp"
#include "model.hpp"

namespace sift::sim {

using detail::format_value;
using detail::require;
using detail::require_text;

void SolverOptions::validate() const {
  constexpr const char* where = "sim::SolverOptions";
  require(std::isfinite(t_start), where, "t_start", t_start, "is not finite");
  require(t_end > t_start && std::isfinite(t_end), where, "t_end", t_end,
          "must exceed t_start = " + format_value(t_start));
  require(output_rate > 0.0 && std::isfinite(output_rate), where, "output_rate", output_rate,
          "not in (0, inf)");
  require(rtol > 0.0 && rtol < 1.0, where, "rtol", rtol, "not in (0, 1)");
  require(atol > 0.0 && std::isfinite(atol), where, "atol", atol, "not in (0, inf)");
  require(max_step >= 0.0, where, "max_step", max_step, "must be >= 0");
  require(max_steps >= 1, where, "max_steps", max_steps, "must be >= 1");
  require(stick_stabilisation >= 0.0 && std::isfinite(stick_stabilisation), where,
          "stick_stabilisation", stick_stabilisation, "not in [0, inf)");
  require((t_end - t_start) * output_rate < 1e9, where, "(t_end - t_start) * output_rate",
          (t_end - t_start) * output_rate, "must be < 1e9 output samples");
}

namespace {

class System final : public detail::OdeSystem {
 public:
  explicit System(detail::Model& m) : m_(m) {}
  void rhs(double t, std::span<const double> y, std::span<double> ydot) override {
    m_.rhs(t, y, ydot);
  }
  void jacobian(double t, std::span<const double> y, std::span<double> jac) override {
    m_.jacobian(t, y, jac);
  }
  void roots(double t, std::span<const double> y, std::span<double> g) override {
    m_.roots(t, y, g);
  }

 private:
  detail::Model& m_;
};

constexpr double kRebaseInterval = 1.0;  // s

/// Asks for transparent huge pages on a large, not yet touched result matrix. A 30 s sweep at
/// 10 kHz fills 67 MB of results; in 4 kB pages their first-touch faults were a fifth of the run
/// time. A hint only: nothing changes if the kernel declines.
void advise_huge_pages(Eigen::MatrixXd& m) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20U;
  const auto begin = reinterpret_cast<std::uintptr_t>(m.data());
  const std::uintptr_t end = begin + static_cast<std::uintptr_t>(m.size()) * sizeof(double);
  const std::uintptr_t first = (begin + huge - 1) & ~(huge - 1);
  const std::uintptr_t last = end & ~(huge - 1);
  if (last > first) {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): madvise takes the address as a pointer
    (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
#else
  (void)m;
#endif
}

/// Integrator::automatic resolved by measurement (docs/performance.md).
Integrator choose_integrator(Integrator asked, std::size_t clutches) {
  if (asked != Integrator::automatic) return asked;
  return clutches > 0 ? Integrator::bdf : Integrator::erk;
}

}  // namespace

SimResult simulate(const Network& net, const Drive& drive, const SolverOptions& opts,
                   const State& initial) {
  opts.validate();
  drive.validate();
  detail::Model model(net, drive, opts);
  const std::size_t n = model.dofs();
  const auto ni = static_cast<Eigen::Index>(n);
  const std::size_t nc = model.clutches();
  const auto nci = static_cast<Eigen::Index>(nc);
  const auto nsh = static_cast<Eigen::Index>(model.shafts());

  SimResult r;
  r.dofs = model.linear().dofs;
  for (const auto& s : net.shafts) r.shafts.push_back(s.name);
  for (const auto& c : net.clutches) r.clutches.push_back(c.name);

  const double t0 = opts.t_start;
  const auto count =
      static_cast<std::size_t>(std::floor((opts.t_end - t0) * opts.output_rate + 1e-9)) + 1;
  const auto rows = static_cast<Eigen::Index>(count);
  const auto t_of = [&](std::size_t k) { return t0 + static_cast<double>(k) / opts.output_rate; };
  const double t_last = t_of(count - 1);
  r.t.reserve(count);
  r.rpm.reserve(count);
  r.theta.resize(rows, ni);
  r.omega.resize(rows, ni);
  r.accel.resize(rows, ni);
  r.twist.resize(rows, nsh);
  r.clutch_torque.resize(rows, nci);
  r.clutch_slip.resize(rows, nci);
  for (Eigen::MatrixXd* m : {&r.theta, &r.omega, &r.accel, &r.twist}) advise_huge_pages(*m);

  std::vector<double> y(2 * n), yk(2 * n);
  model.initial_state(t0, initial, y);

  Eigen::VectorXd theta(ni), accel(ni), torque(nci), tw(nsh);
  // One row into the column-major results: plain strided stores (this runs 10 k times per
  // simulated second at the default rate; Eigen's generic row assignment cost twice as much).
  const auto put = [rows](Eigen::MatrixXd& m, Eigen::Index row, const double* v) {
    double* p = m.data() + row;
    for (Eigen::Index j = 0; j < m.cols(); ++j) p[j * rows] = v[j];
  };
  const auto record = [&](double t, std::span<const double> s) {
    const auto row = static_cast<Eigen::Index>(r.t.size());
    model.absolute_angles(t, s, theta);
    model.evaluate(t, s, accel, torque);
    model.twists(s, tw);
    put(r.theta, row, theta.data());
    put(r.omega, row, s.data() + n);
    put(r.accel, row, accel.data());
    put(r.twist, row, tw.data());
    put(r.clutch_torque, row, torque.data());
    for (std::size_t c = 0; c < nc; ++c) {
      r.clutch_slip(row, static_cast<Eigen::Index>(c)) = model.slip(c, s);
    }
    r.t.push_back(t);
    r.rpm.push_back(model.rpm(t, s));
  };
  record(t0, y);

  System sys(model);
  const detail::IntegratorOptions io{.rtol = opts.rtol,
                                     .atol = opts.atol,
                                     .max_step = opts.max_step,
                                     .max_steps = opts.max_steps,
                                     .analytic_jacobian = opts.analytic_jacobian,
                                     .roots = nc};
  r.integrator = choose_integrator(opts.integrator, nc);
  std::unique_ptr<detail::OdeIntegrator> integrator;
  if (r.integrator == Integrator::erk) {
    integrator = std::make_unique<detail::ErkIntegrator>(sys, 2 * n, io);
  } else {
    integrator = std::make_unique<detail::CvodeIntegrator>(sys, 2 * n, io);
  }
  detail::OdeIntegrator& cv = *integrator;
  cv.reset(t0, y);
  const bool rebasing = model.needs_rebase();
  double next_rebase = rebasing ? t0 + kRebaseInterval : t_last;
  const double span = t_last - t0;
  double next_progress = t0;
  std::size_t k = 1;
  while (k < count) {
    const double tstop = std::min(t_last, next_rebase);
    const detail::StepOutcome out = cv.step(tstop);
    if (out == detail::StepOutcome::failure) {
      r.status = cv.status();
      r.message = cv.message();
      break;
    }
    const double tc = cv.time();
    while (k < count && t_of(k) <= tc) {
      cv.dense(t_of(k), 0, yk);
      record(t_of(k), yk);
      ++k;
    }
    if (out == detail::StepOutcome::root) {
      const auto s = cv.state();
      std::copy(s.begin(), s.end(), y.begin());
      const auto changes = model.settle(tc, y, cv.roots_found());
      r.events.insert(r.events.end(), changes.begin(), changes.end());
      if (rebasing) model.rebase(tc, y);
      cv.reset(tc, y);
      ++r.stats.events;
      ++r.stats.reinits;
    } else if (out == detail::StepOutcome::stop && tc < t_last && tc >= next_rebase) {
      const auto s = cv.state();
      std::copy(s.begin(), s.end(), y.begin());
      model.rebase(tc, y);
      cv.reset(tc, y);
      next_rebase = tc + kRebaseInterval;
      ++r.stats.reinits;
    }
    if (opts.progress && tc >= next_progress) {
      opts.progress(std::min(1.0, (tc - t0) / span));
      next_progress = tc + 0.01 * span;
    }
  }
  if (opts.progress && r.ok()) opts.progress(1.0);
  const SolverStats s = cv.stats();
  r.stats.steps = s.steps;
  r.stats.rhs_evals = s.rhs_evals;
  r.stats.jac_evals = s.jac_evals;
  r.stats.error_test_fails = s.error_test_fails;
  r.stats.nonlinear_iters = s.nonlinear_iters;
  r.stats.root_evals = s.root_evals;
  const auto reached = static_cast<Eigen::Index>(r.t.size());
  r.theta.conservativeResize(reached, ni);
  r.omega.conservativeResize(reached, ni);
  r.accel.conservativeResize(reached, ni);
  r.twist.conservativeResize(reached, nsh);
  r.clutch_torque.conservativeResize(reached, nci);
  r.clutch_slip.conservativeResize(reached, nci);
  r.final_state.theta = r.theta.row(reached - 1).transpose();
  r.final_state.omega = r.omega.row(reached - 1).transpose();
  return r;
}

Channels channels(const SimResult& r) {
  Channels c;
  const auto col = [&](const std::string& name, const auto& values) {
    c.names.push_back(name);
    c.columns.emplace_back(values.begin(), values.end());
  };
  col("time_s", r.t);
  const auto nd = static_cast<Eigen::Index>(r.dofs.size());
  for (Eigen::Index d = 0; d < nd; ++d) {
    const auto& name = r.dofs[static_cast<std::size_t>(d)];
    col("theta_" + name, r.theta.col(d));
    col("omega_" + name, r.omega.col(d));
    col("accel_" + name, r.accel.col(d));
  }
  for (Eigen::Index d = 1; d < nd; ++d) {
    const auto& a = r.dofs[static_cast<std::size_t>(d)];
    const auto& b = r.dofs[static_cast<std::size_t>(d - 1)];
    col("theta_" + a + "-theta_" + b, Eigen::VectorXd(r.theta.col(d) - r.theta.col(d - 1)));
    col("omega_" + a + "-omega_" + b, Eigen::VectorXd(r.omega.col(d) - r.omega.col(d - 1)));
    col("accel_" + a + "-accel_" + b, Eigen::VectorXd(r.accel.col(d) - r.accel.col(d - 1)));
  }
  for (std::size_t s = 0; s < r.shafts.size(); ++s) {
    col("twist_" + r.shafts[s], r.twist.col(static_cast<Eigen::Index>(s)));
  }
  for (std::size_t k = 0; k < r.clutches.size(); ++k) {
    col("torque_" + r.clutches[k], r.clutch_torque.col(static_cast<Eigen::Index>(k)));
    col("slip_" + r.clutches[k], r.clutch_slip.col(static_cast<Eigen::Index>(k)));
  }
  col("rpm", r.rpm);
  return c;
}

void append(SimResult& r, const SimResult& more) {
  require_text(r.dofs == more.dofs && r.shafts == more.shafts && r.clutches == more.clutches,
               "sim::append: results have different channels");
  std::size_t skip = 0;
  if (!r.t.empty() && !more.t.empty() && std::abs(more.t.front() - r.t.back()) < 1e-12) skip = 1;
  const auto add = static_cast<Eigen::Index>(more.t.size() - skip);
  const auto old = static_cast<Eigen::Index>(r.t.size());
  const auto grow = [&](Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    a.conservativeResize(old + add, b.cols());
    a.bottomRows(add) = b.bottomRows(add);
  };
  grow(r.theta, more.theta);
  grow(r.omega, more.omega);
  grow(r.accel, more.accel);
  grow(r.twist, more.twist);
  grow(r.clutch_torque, more.clutch_torque);
  grow(r.clutch_slip, more.clutch_slip);
  r.t.insert(r.t.end(), more.t.begin() + static_cast<std::ptrdiff_t>(skip), more.t.end());
  r.rpm.insert(r.rpm.end(), more.rpm.begin() + static_cast<std::ptrdiff_t>(skip), more.rpm.end());
  r.events.insert(r.events.end(), more.events.begin(), more.events.end());
  r.final_state = more.final_state;
  r.status = more.status;
  r.integrator = more.integrator;
  r.message = more.message;
  r.stats.steps += more.stats.steps;
  r.stats.rhs_evals += more.stats.rhs_evals;
  r.stats.jac_evals += more.stats.jac_evals;
  r.stats.error_test_fails += more.stats.error_test_fails;
  r.stats.nonlinear_iters += more.stats.nonlinear_iters;
  r.stats.root_evals += more.stats.root_evals;
  r.stats.events += more.stats.events;
  r.stats.reinits += more.stats.reinits;
}

}  // namespace sift::sim
