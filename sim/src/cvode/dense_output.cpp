// SPDX-License-Identifier: GPL-2.0-or-later
// Dense output from CVODE's Nordsieck array (why and how: dense_output.hpp).
#include "dense_output.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "vector_ops.hpp"

namespace sift::sim::detail {

namespace {

thread_local NordsieckOutput::Probe* t_probe = nullptr;
std::atomic<long> g_fallbacks{0};

int probing_linear_combination(int nv, sunrealtype* c, N_Vector* X, N_Vector z) {
  constexpr int kMax = NordsieckOutput::kMaxNordsieck;
  if (t_probe != nullptr && nv >= 1 && nv <= kMax) {
    for (int i = 0; i < nv; ++i) t_probe->zn[static_cast<std::size_t>(nv - 1 - i)] = X[i];
    t_probe->count = nv;
  }
  return general_linear_combination(nv, c, X, z);
}

/// Arms the probe for the lifetime of the object (restored on every exit, throws included).
class ArmedProbe {
 public:
  explicit ArmedProbe(NordsieckOutput::Probe& p) noexcept : saved_(t_probe) { t_probe = &p; }
  ArmedProbe(const ArmedProbe&) = delete;
  ArmedProbe& operator=(const ArmedProbe&) = delete;
  ~ArmedProbe() { t_probe = saved_; }

 private:
  NordsieckOutput::Probe* saved_;
};

}  // namespace

NordsieckOutput::NordsieckOutput(N_Vector dky, std::size_t n)
    : dky_(dky), n_(n), reference_(n), combine_(dky->ops->nvlinearcombination) {
  dky->ops->nvlinearcombination = probing_linear_combination;
}

long NordsieckOutput::total_fallbacks() noexcept { return g_fallbacks.load(); }

void NordsieckOutput::get_dky(double t, DkySource& src) {
  const ArmedProbe armed(probe_);
  src.get_dky(t);
}

void NordsieckOutput::evaluate(double t, DkySource& src, std::span<double> out) {
  const double* p = serial_data(dky_);
  if (!on_) {
    get_dky(t, src);
    std::copy(p, p + n_, out.begin());
    return;
  }
  if (!step_known_) {
    src.last_step(tn_, h_, q_);
    step_known_ = true;
  }
  // GetDky's own range check, with its slack, so that a bad t fails the same way.
  const double fuzz = 100.0 * 2.220446049250313e-16 * (std::abs(tn_) + std::abs(h_));
  const bool in_step = (t - (tn_ - h_ - fuzz)) * (t - (tn_ + fuzz)) <= 0.0;
  const bool check = calls_++ % 256 == 0;
  if (q_ + 1 > probe_.count || q_ + 1 > kMaxNordsieck || !in_step || check) {
    get_dky(t, src);  // names (more of) the Nordsieck vectors; also the reference for the check
    std::copy(p, p + n_, reference_.begin());
    if (q_ + 1 > probe_.count || !in_step) {
      std::copy(p, p + n_, out.begin());
      return;
    }
  }
  // (zn[q], …, zn[0]) with (s^q, …, s, 1): s^j = ((s·s)·s)… as GetDky multiplies it out.
  std::array<double, kMaxNordsieck> c{};
  std::array<N_Vector, kMaxNordsieck> x{};
  const double s = (t - tn_) / h_;
  const auto nq = static_cast<std::size_t>(q_);
  double power = 1.0;
  for (std::size_t j = 0; j <= nq; ++j) {
    c[nq - j] = power;
    x[nq - j] = probe_.zn[j];
    power *= s;
  }
  combine_(q_ + 1, c.data(), x.data(), dky_);
  if (check && !std::equal(p, p + n_, reference_.begin())) {
    ++fallbacks_;
    g_fallbacks.fetch_add(1);
    on_ = false;
    std::copy(reference_.begin(), reference_.end(), out.begin());
    return;
  }
  std::copy(p, p + n_, out.begin());
}

}  // namespace sift::sim::detail
